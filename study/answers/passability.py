"""Geometric trench and wall passability of a vehicle (the paper's Tables 7 and 8), no Exudyn.

Formulas (each a named entry of a registry, so a better-sourced one can replace it):

- ``static_method`` [paper]: the widest trench is the smaller horizontal distance from the
  vehicle's centre of mass to the sprocket axle and to the idler axle, B = min(l_s, l_i).
- ``kuhner`` [derived stand-in]: Kuhner's empirical formula is cited by the paper (2.76 m for its
  vehicle) but its form is lost. In its place the workbench uses the static method measured to the
  track's outer ends instead of the axles, B = min(l_s + r_s, l_i + r_i) - r_w, with r_s, r_i the
  pin-line radii at the sprocket and idler and r_w the road-wheel radius (the last wheel must still
  roll onto the far edge). Labelled as a stand-in wherever it is shown.
- ``wall_stage1`` [derived]: the first stage, the front wheel of the track (the idler, or the
  sprocket of a front-drive vehicle) climbing the wall edge by the track's friction. The edge
  touches the track on the front wheel's wrap at an angle theta above its axle (height
  H = h_i + R_i sin theta, horizontally l_c = l_i + R_i cos theta ahead of the CoM; h_i, R_i, l_i
  that wheel's axle height, the track's outer radius over it and its axle's distance ahead of the
  CoM) and,
  with the track sliding down the edge, pushes on it with N (-cos theta - mu sin theta,
  mu cos theta - sin theta). Quasi-static, the vehicle a rigid body pivoting on its rearmost road
  wheel (l_r behind the CoM) whose traction is at most mu times its load, the front is lifted while
  mu (mu cos theta - sin theta) l_c >= (cos theta + mu sin theta) (l_r - mu H);
  H1 is the H of the largest theta that meets it. Conservative: the vehicle's momentum and the
  suspension's give are left out (the paper: "depends on the amount of slippage of the track ...
  the calculation is rather complicated"; its value for its vehicle, about 0.9 m, is stated, not
  its formula).
- ``wall_stage1_bound`` [derived]: the height above which the edge cannot lift the track at all,
  whatever the traction, theta = atan(mu): H1max = h_i + R_i sin(atan(mu)). A crossing at speed can
  exceed H1 by its momentum; H1max only by what momentum and the pads' give add (benchmarks/RESULTS.md:
  with model 0.2.0 a 0.975 m wall passed against H1max 0.967 m).
- ``wall_stage2`` [reconstructed, standards.md 5]: at trim angle a, with the hull resting on the
  wall edge, H2 = (l - (h_g + r) tan a) sin a + r (1 - cos a); l the horizontal distance CoM to
  sprocket axle, h_g the CoM height above the sprocket axle, r the sprocket radius; the rear wheel
  of the track: for a vehicle with a rear idler, the idler axle and its pin-circle radius.

The climbable wall is the smaller of the two stages' heights; simulations check both (see
:func:`verify_limit`).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Callable

import numpy as np
from scipy.optimize import brentq

from study.config.vehicle import VehicleSpec
from study.vehicle.geometry import ground_clearance_height, shoe_frames, side_geometry, vehicle_com_x, wrap_radius

#: Trim angle of the wall's second stage [deg] (the paper's 30 deg).
WALL_TRIM_ANGLE_DEG = 30.0

FORMULA_TEXT = {
    "static_method": "B = min(l_s, l_i): CoM to sprocket axle, CoM to idler axle (horizontal) [paper]",
    "kuhner": "B = min(l_s + r_s, l_i + r_i) - r_w (stand-in for Kuhner's lost empirical formula) [derived]",
    "wall_stage1": "H1 = h_i + R_i sin(theta), theta the largest angle with mu (mu cos theta - sin theta) l_c >= "
                   "(cos theta + mu sin theta) (l_r - mu H1): the edge's friction lifts the front, the rearmost "
                   "road wheel's traction holds it, quasi-static; i the front wheel (idler or sprocket) [derived]",
    "wall_stage1_bound": "H1max = h_i + R_i sin(atan(mu)): above it the edge cannot lift the track at all [derived]",
    "wall_stage2": "H2 = (l - (h_g + r) tan a) sin a + r (1 - cos a), a = 30 deg; l, h_g, r of the rear wheel "
                   "(sprocket or idler) [reconstructed]",
}


@dataclass(frozen=True)
class VehicleDimensions:
    """The dimensions the formulas use, in the design static position on level ground [m]; ``front_wheel``
    names the wheel at the front of the track, ``"idler"`` or ``"sprocket"`` (the other is at the rear)."""

    com_to_sprocket_m: float
    com_to_idler_m: float
    com_to_rear_wheel_m: float
    com_height_m: float
    idler_axle_height_m: float
    sprocket_axle_height_m: float
    sprocket_pitch_radius_m: float
    idler_outer_radius_m: float
    road_wheel_radius_m: float
    track_pitch_m: float
    ground_friction: float
    total_mass_kg: float
    front_wheel: str
    sprocket_outer_radius_m: float
    idler_pin_radius_m: float

    def front(self) -> tuple[float, float, float]:
        """The front wheel of the track: (its axle ahead of the CoM, its axle height, the track's outer radius
        over it) [m]."""
        if self.front_wheel == "sprocket":
            return self.com_to_sprocket_m, self.sprocket_axle_height_m, self.sprocket_outer_radius_m
        return self.com_to_idler_m, self.idler_axle_height_m, self.idler_outer_radius_m

    def rear(self) -> tuple[float, float, float]:
        """The rear wheel of the track: (its axle behind the CoM, its axle height, its pin-circle radius) [m]."""
        if self.front_wheel == "sprocket":
            return self.com_to_idler_m, self.idler_axle_height_m, self.idler_pin_radius_m
        return self.com_to_sprocket_m, self.sprocket_axle_height_m, self.sprocket_pitch_radius_m


def vehicle_dimensions(spec: VehicleSpec, ground_friction: float = 0.9) -> VehicleDimensions:
    """The formulas' inputs from a vehicle file (loop closed as the model builds it)."""
    geo = side_geometry(spec)
    xc = vehicle_com_x(spec, geo)
    zc = _vehicle_com_z(spec, geo)
    hull_height = ground_clearance_height(spec)  # hull-frame origin above the ground
    t = spec.track
    return VehicleDimensions(
        com_to_sprocket_m=abs(xc - geo.sprocket[0]),
        com_to_idler_m=abs(geo.idler_x - xc),
        com_to_rear_wheel_m=abs(xc - float(np.min(geo.wheels[:, 0]))),
        com_height_m=hull_height + zc,
        idler_axle_height_m=hull_height + spec.idler.z_m,
        sprocket_axle_height_m=hull_height + spec.sprocket.z_m,
        sprocket_pitch_radius_m=spec.sprocket_pitch_radius_m,
        idler_outer_radius_m=spec.idler.radius_m + 2.0 * t.pad_radius_m,
        road_wheel_radius_m=spec.road_wheels.radius_m,
        track_pitch_m=t.pitch_m,
        ground_friction=ground_friction,
        total_mass_kg=spec.total_mass_kg,
        front_wheel="sprocket" if spec.sprocket_in_front else "idler",
        sprocket_outer_radius_m=spec.sprocket_pitch_radius_m + t.pad_radius_m,
        idler_pin_radius_m=wrap_radius(spec.idler.radius_m, t.pad_radius_m, t.pitch_m),
    )


def static_method_m(d: VehicleDimensions) -> float:
    """Widest trench by the static method [m]."""
    return min(d.com_to_sprocket_m, d.com_to_idler_m)


def kuhner_m(d: VehicleDimensions) -> float:
    """Widest trench by the derived stand-in for Kuhner's formula [m] (see the module docstring)."""
    return min(d.com_to_sprocket_m + d.sprocket_pitch_radius_m,
               d.com_to_idler_m + d.idler_outer_radius_m) - d.road_wheel_radius_m


def wall_stage1_m(d: VehicleDimensions) -> float:
    """Highest wall the first stage climbs quasi-statically [m] (derived, see the module docstring)."""
    mu = d.ground_friction
    com_to_front, axle_height, r = d.front()

    def lift_margin(theta):  # >= 0 while the edge's push lifts the front on the rear wheel's traction
        height = axle_height + r * math.sin(theta)
        reach = com_to_front + r * math.cos(theta)
        up, back = mu * math.cos(theta) - math.sin(theta), math.cos(theta) + mu * math.sin(theta)
        return mu * up * reach - back * (d.com_to_rear_wheel_m - mu * height)

    bound = math.atan(mu)  # no lift above it; below atan(mu) - pi/2 the edge would pull the track forward
    if lift_margin(bound) >= 0.0:
        theta = bound
    else:
        theta = brentq(lift_margin, bound - 0.5 * math.pi + 1e-9, bound, xtol=1e-12)
    return axle_height + r * math.sin(theta)


def wall_stage1_bound_m(d: VehicleDimensions) -> float:
    """Height above which the wall edge cannot lift the track at all [m] (derived)."""
    _, axle_height, r = d.front()
    return axle_height + r * math.sin(math.atan(d.ground_friction))


def wall_stage2_m(d: VehicleDimensions, trim_angle_deg: float = WALL_TRIM_ANGLE_DEG) -> float:
    """Highest wall of the second stage at the given trim angle [m] (reconstructed; the rear wheel of the
    track, sprocket or idler)."""
    a = math.radians(trim_angle_deg)
    com_to_rear, axle_height, r = d.rear()
    h_g = d.com_height_m - axle_height
    return (com_to_rear - (h_g + r) * math.tan(a)) * math.sin(a) + r * (1.0 - math.cos(a))


TRENCH_FORMULAS: dict[str, Callable[[VehicleDimensions], float]] = {
    "static_method": static_method_m, "kuhner": kuhner_m}
WALL_FORMULAS: dict[str, Callable[[VehicleDimensions], float]] = {
    "wall_stage1": wall_stage1_m, "wall_stage1_bound": wall_stage1_bound_m, "wall_stage2": wall_stage2_m}


def passability(spec: VehicleSpec, ground_friction: float = 0.9) -> dict:
    """Tables 7/8 as data: the vehicle's dimensions, every formula's value, the formulas' texts."""
    d = vehicle_dimensions(spec, ground_friction)
    trench = {f"{name}_m": f(d) for name, f in TRENCH_FORMULAS.items()}
    wall = {f"{name.removeprefix('wall_')}_m": f(d) for name, f in WALL_FORMULAS.items()}  # stage1_m, ...
    return {"vehicle": {"name": spec.name, **asdict(d)},
            "trench": {**trench, "simulated_limit_m": None},
            "wall": {**wall, "simulated_limit_m": None},
            "formulas": dict(FORMULA_TEXT)}


def verify_limit(passes: Callable[[float], bool], low_m: float, high_m: float, tolerance_m: float = 0.05,
                 log=print, max_expansions: int = 2) -> dict:
    """Bracket the largest passable obstacle size by bisection on simulations.

    ``passes(size_m)`` runs one crossing and says whether it completed. ``low_m`` must pass and
    ``high_m`` must fail (both are simulated first, so a wrong bracket is reported, not assumed);
    a passing ``high_m`` moves the bracket up by its width, at most ``max_expansions`` times (the
    formulas are only a guide: with the nose of model 0.2.0 the reference vehicle crossed 2.95 m against
    a static 2.68 m, benchmarks/RESULTS.md).
    Returns ``{"passed_m", "failed_m", "runs": [(size, passed)], "status"}``: the limit lies
    between passed_m and failed_m, which differ by at most ``tolerance_m``.
    """
    runs = []

    def run(size):
        ok = bool(passes(size))
        runs.append((round(size, 6), ok))
        log(f"  {size:.3f} m: {'passes' if ok else 'does not pass'}")
        return ok

    if not run(low_m):
        return {"passed_m": None, "failed_m": low_m, "runs": runs, "status": "lower bracket does not pass"}
    lo, hi = low_m, high_m
    for _ in range(max_expansions + 1):
        if not run(hi):
            break
        lo, hi = hi, hi + (high_m - low_m)
    else:
        return {"passed_m": lo, "failed_m": None, "runs": runs, "status": "upper bracket passes"}
    while hi - lo > tolerance_m:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if run(mid) else (lo, mid)
    return {"passed_m": lo, "failed_m": hi, "runs": runs, "status": "bracketed"}


def _vehicle_com_z(spec: VehicleSpec, geo) -> float:
    """Height of the whole vehicle's CoM in the hull frame, design position [m]."""
    rw, s = spec.road_wheels, spec.suspension
    centres, _ = shoe_frames(geo.pins)
    parts = ([(spec.hull.mass_kg / 2.0, 0.0)]
             + [(rw.mass_kg, z) for z in geo.wheels[:, 1]]
             + [(s.arm_mass_kg, 0.5 * (zw + zp)) for zw, zp in zip(geo.wheels[:, 1], geo.pivots[:, 1])]
             + [(spec.sprocket.mass_kg, geo.sprocket[1]), (spec.idler.mass_kg, spec.idler.z_m)]
             + [(spec.support_rollers.mass_kg, z) for z in geo.rollers[:, 1]]  # none without rollers
             + [(spec.track.mass_kg, z) for z in centres[:, 1]])
    m = np.array([p[0] for p in parts])
    z = np.array([p[1] for p in parts])
    return float(np.sum(m * z) / np.sum(m))
