"""Static geometry of one track side: belt path, pin loop closure, body placement (no Exudyn).

Everything is planar in the hull's x-z plane (x forward, z up, origin at the hull CoM) for the
design static position. The pin loop is the convex hull of the "pin circles" of the sprocket,
idler, road wheels and support rollers (if any); it is traversed forward along the bottom run, up
round the front wheel (the idler or the sprocket), backward along the top run and down round the
rear one, so a shoe's local z axis (chord x pin axis) always points into the loop, towards the wheels.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq
from scipy.spatial import ConvexHull

from study.config.vehicle import Hull, VehicleSpec


@dataclass(frozen=True)
class Circle:
    """A wheel's pin circle in the x-z plane: centre (x, z) and radius of the pin line [m]."""

    x: float
    z: float
    r: float


@dataclass
class SideGeometry:
    """One side's design geometry, hull frame, x-z plane [m].

    ``pins``: (N, 2) pin positions in loop order; ``idler_x``: idler axle x after loop closure;
    ``wheels``: road wheel axles (count, 2); ``pivots``: arm pivots (count, 2); ``rollers``: (R, 2), R = 0
    without support rollers;
    ``sprocket``: (2,); ``hub_radius``: sprocket hub rim radius carrying the pads.
    """

    pins: np.ndarray
    idler_x: float
    wheels: np.ndarray
    pivots: np.ndarray
    rollers: np.ndarray
    sprocket: np.ndarray
    hub_radius: float


def wrap_radius(rim_radius: float, pad_radius: float, pitch: float) -> float:
    """Pin-circle radius on a rim: pads at +-p/4 of each chord just touch the rim [m]."""
    return math.sqrt((rim_radius + pad_radius) ** 2 + 3.0 * pitch ** 2 / 16.0)


def hub_radius(spec: VehicleSpec) -> float:
    """Rim radius of the sprocket hub under the pads of shoes seated on the pitch circle [m]."""
    rp, p, t = spec.sprocket_pitch_radius_m, spec.track.pitch_m, spec.track
    return math.sqrt(rp ** 2 - 3.0 * p ** 2 / 16.0) - t.pad_radius_m - spec.sprocket.hub_clearance_m


def ground_clearance_height(spec: VehicleSpec) -> float:
    """Height of the hull CoM above level ground in the design position [m]:
    the bottom run's pads rest on the ground under the road wheels."""
    rw, t = spec.road_wheels, spec.track
    return -(rw.z_m - rw.radius_m - t.pad_radius_m) + t.pad_radius_m


def arm_offset_m(spec: VehicleSpec) -> float:
    """Lateral distance from a road wheel's plane to its swing arm's pivot, inboard [m]: half the horn
    gap, one disc and the arm's crank ``suspension.arm_crank_m``."""
    rw = spec.road_wheels
    return 0.5 * rw.gap_m + rw.disc_width_m + spec.suspension.arm_crank_m


def arm_pivots(spec: VehicleSpec) -> np.ndarray:
    """Arm pivot positions (count, 2): trailing arms, pivot ahead of and above the wheel [m]."""
    s, rw = spec.suspension, spec.road_wheels
    a = math.radians(s.static_arm_angle_deg)
    x = np.asarray(rw.x_m) + s.arm_length_m * math.cos(a)
    return np.column_stack([x, np.full_like(x, rw.z_m + s.arm_length_m * math.sin(a))])


def _circles(spec: VehicleSpec, idler_x: float) -> list[Circle]:
    t, p = spec.track, spec.track.pitch_m
    c = [Circle(spec.sprocket.x_m, spec.sprocket.z_m, spec.sprocket_pitch_radius_m),
         Circle(idler_x, spec.idler.z_m, wrap_radius(spec.idler.radius_m, t.pad_radius_m, p))]
    c += [Circle(x, spec.road_wheels.z_m, spec.road_wheels.radius_m + t.pad_radius_m) for x in spec.road_wheels.x_m]
    ro = spec.support_rollers
    if ro is not None:
        r = wrap_radius(ro.radius_m, t.pad_radius_m, p)
        c += [Circle(x, ro.z_m, r) for x in ro.x_m]
    return c


def belt_path(circles: list[Circle], points_per_circle: int = 1440) -> np.ndarray:
    """Closed convex polyline (M, 2) around the circles, counter-clockwise in (x, z), starting at
    the vertex with the smallest z (ties: the largest x, i.e. under the front road wheel) [m]."""
    phi = np.linspace(0.0, 2.0 * np.pi, points_per_circle, endpoint=False)
    pts = np.concatenate([np.column_stack([c.x + c.r * np.cos(phi), c.z + c.r * np.sin(phi)]) for c in circles])
    hull = ConvexHull(pts)
    poly = pts[hull.vertices]  # counter-clockwise for 2-D input
    start = np.lexsort((-poly[:, 0], np.round(poly[:, 1], 9)))[0]
    return np.roll(poly, -start, axis=0)


def place_pins(path: np.ndarray, pitch: float, count: int) -> tuple[np.ndarray, float]:
    """Walk ``count`` chords of length ``pitch`` along the closed ``path``.

    Returns the pins (count, 2) and the closure residual: the arc length from the last chord's end
    back to the start, signed (positive: the chain is too short for the path) [m].
    """
    closed = np.vstack([path, path[:1]])
    seg = np.diff(closed, axis=0)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(seg[:, 0], seg[:, 1]))])
    total = s[-1]

    def point(arc: float) -> np.ndarray:
        arc = arc % total
        i = min(np.searchsorted(s, arc, side="right") - 1, len(seg) - 1)
        return closed[i] + seg[i] * ((arc - s[i]) / max(s[i + 1] - s[i], 1e-15))

    pins = np.empty((count, 2))
    arc = 0.0
    pins[0] = point(0.0)
    for k in range(1, count + 1):
        p0 = pins[k - 1]
        lo, hi = arc, arc + 1.5 * pitch
        arc = brentq(lambda a: np.linalg.norm(point(a) - p0) - pitch, lo + 1e-9, hi, xtol=1e-10)
        if k < count:
            pins[k] = point(arc)
    return pins, total - arc


def side_geometry(spec: VehicleSpec) -> SideGeometry:
    """Close the pin loop by moving the idler along x (the tensioner) and place every body."""
    t = spec.track

    def residual(x: float) -> float:
        return place_pins(belt_path(_circles(spec, x)), t.pitch_m, t.shoes)[1]

    x0 = spec.idler.x_m
    lo, hi = x0 - 0.5, x0 + 0.5
    if residual(lo) * residual(hi) > 0:
        raise ValueError(f"track of {t.shoes} shoes x {t.pitch_m} m cannot be closed by moving the idler "
                         f"within +-0.5 m of x = {x0} m")
    idler_x = brentq(residual, lo, hi, xtol=1e-7)
    pins, _ = place_pins(belt_path(_circles(spec, idler_x)), t.pitch_m, t.shoes)
    rw, ro = spec.road_wheels, spec.support_rollers
    rollers = np.empty((0, 2)) if ro is None else np.column_stack([ro.x_m, np.full(len(ro.x_m), ro.z_m)])
    return SideGeometry(
        pins=pins, idler_x=idler_x,
        wheels=np.column_stack([rw.x_m, np.full(rw.count, rw.z_m)]),
        pivots=arm_pivots(spec),
        rollers=rollers,
        sprocket=np.array([spec.sprocket.x_m, spec.sprocket.z_m]),
        hub_radius=hub_radius(spec))


def shoe_frames(pins: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Shoe centres (N, 2) at chord midpoints and pitch angles (N,) [rad] about the hull y axis.

    Shoe i spans pin i to pin i+1; its rotation is R_y(angle) with local x along the chord.
    """
    nxt = np.roll(pins, -1, axis=0)
    d = nxt - pins
    return 0.5 * (pins + nxt), np.arctan2(-d[:, 1], d[:, 0])


def vehicle_com_x(spec: VehicleSpec, geo: SideGeometry) -> float:
    """Horizontal position of the whole vehicle's CoM in the hull frame, design position [m]."""
    rw, s = spec.road_wheels, spec.suspension
    centres, _ = shoe_frames(geo.pins)
    m = [spec.hull.mass_kg]
    x = [0.0]
    side = ([(rw.mass_kg, xw) for xw in geo.wheels[:, 0]]
            + [(s.arm_mass_kg, 0.5 * (xw + xp)) for xw, xp in zip(geo.wheels[:, 0], geo.pivots[:, 0])]
            + [(spec.sprocket.mass_kg, geo.sprocket[0]), (spec.idler.mass_kg, geo.idler_x)]
            + [(spec.support_rollers.mass_kg, xr) for xr in geo.rollers[:, 0]]  # none without rollers
            + [(spec.track.mass_kg, xc) for xc in centres[:, 0]])
    for mi, xi in side:
        m.append(2 * mi)
        x.append(xi)
    m, x = np.asarray(m), np.asarray(x)
    return float(np.sum(m * x) / np.sum(m))


def static_trench_width(spec: VehicleSpec, geo: SideGeometry) -> float:
    """Static trench method: min horizontal distance CoM -> sprocket axle, CoM -> idler axle [m]."""
    xc = vehicle_com_x(spec, geo)
    return min(abs(xc - geo.sprocket[0]), abs(geo.idler_x - xc))


def hull_contact_spheres(hull: Hull) -> np.ndarray:
    """Centres of the hull's contact spheres in the hull frame, (N, 3) [m] (radius
    ``hull.contact_sphere_radius_m``): a grid under the belly from the rear (``centre_x_m - length_m / 2``)
    to the glacis foot (rows ``belly_row_spacing_m`` apart), then a sloped row per lateral position up the
    lower glacis to the nose top at the hull front (``centre_x_m + length_m / 2``; spacing
    ``glacis_sphere_spacing_m`` there)."""
    r = hull.contact_sphere_radius_m
    half = 0.5 * hull.width_m - r
    ys = np.linspace(-half, half, max(2, int(round(2 * half / hull.contact_sphere_spacing_m)) + 1))
    x_rear, x_glacis = hull.centre_x_m - 0.5 * hull.length_m + r, hull.glacis_bottom_x_m
    row_spacing = hull.belly_row_spacing_m or hull.contact_sphere_spacing_m
    xs = np.linspace(x_rear, x_glacis, max(2, int(round((x_glacis - x_rear) / row_spacing)) + 1))
    start = np.array([x_glacis, hull.belly_z_m + r])
    end = np.array([hull.centre_x_m + 0.5 * hull.length_m - r, hull.nose_top_z_m])
    glacis_spacing = hull.glacis_sphere_spacing_m or hull.contact_sphere_spacing_m
    count = max(2, int(round(np.linalg.norm(end - start) / glacis_spacing)) + 1)
    section = [(x, hull.belly_z_m + r) for x in xs] + [tuple(p) for p in np.linspace(start, end, count)[1:]]
    return np.array([[x, y, z] for x, z in section for y in ys])


@dataclass(frozen=True)
class Crank:
    """The idler's crank in the hull's x-z plane [m]: ``pivot`` (2,), the unit vector ``along`` (2,)
    from the pivot to the idler axle, ``length_m``; ``tension_torque_nm_per_n`` the moment of the
    track's pull on the idler about the pivot per newton of track tension [N m/N], about the hull y
    axis (the tensioner's preload moment has the opposite sign)."""

    pivot: np.ndarray
    along: np.ndarray
    length_m: float
    tension_torque_nm_per_n: float


def idler_pull_per_tension(spec: VehicleSpec, geo: SideGeometry) -> np.ndarray:
    """The track's force on the idler per newton of tension in both runs leaving it (2,) [-]: the chain
    pulls the wrapped pins toward the pin before the wrap and the pin after it."""
    t = spec.track
    r_wrap = wrap_radius(spec.idler.radius_m, t.pad_radius_m, t.pitch_m)
    centre = np.array([geo.idler_x, spec.idler.z_m])
    n = len(geo.pins)
    on = np.abs(np.linalg.norm(geo.pins - centre, axis=1) - r_wrap) < 1e-6
    if not on.any() or on.all():
        raise ValueError("the track does not wrap the idler")
    starts = [i for i in range(n) if on[i] and not on[i - 1]]
    ends = [i for i in range(n) if on[i] and not on[(i + 1) % n]]
    if len(starts) != 1 or len(ends) != 1:
        raise ValueError("the track wraps the idler in more than one run")
    first, last = starts[0], ends[0]
    arrive = (geo.pins[first] - geo.pins[first - 1]) / t.pitch_m
    leave = (geo.pins[(last + 1) % n] - geo.pins[last]) / t.pitch_m
    return leave - arrive


def idler_crank(spec: VehicleSpec, geo: SideGeometry) -> Crank:
    """The idler's crank at the design position (see :class:`study.config.vehicle.Idler`)."""
    idl = spec.idler
    a = math.radians(idl.crank_angle_deg)
    inboard = -1.0 if geo.idler_x > geo.sprocket[0] else 1.0   # toward the sprocket along x
    along = np.array([-inboard * math.cos(a), math.sin(a)])
    axle = np.array([geo.idler_x, idl.z_m])
    pivot = axle - idl.crank_length_m * along
    r = axle - pivot
    pull = idler_pull_per_tension(spec, geo)
    return Crank(pivot, along, idl.crank_length_m, float(r[1] * pull[0] - r[0] * pull[1]))


def track_tension_held_n(spec: VehicleSpec, geo: SideGeometry, cylinder_force_n: float) -> float:
    """The track tension [N] a tensioner cylinder force [N] holds at the design position. On a crank, in
    its moment balance about the pivot: the cylinder acts at the idler axle normal to the crank (moment
    force x crank length), the idler's and the crank's weights hang outboard of the pivot (g m l cos a,
    the crank's mass at half its length) and turn it the same way; the track's pull turns it back
    (:attr:`Crank.tension_torque_nm_per_n` per newton). On a carrier, along x: the cylinder force over
    the x component of the track's pull per newton of tension."""
    if spec.idler.mount == "carrier":
        away = math.copysign(1.0, geo.idler_x - geo.sprocket[0])
        pull = idler_pull_per_tension(spec, geo)[0] * -away   # the track pulls the idler toward the sprocket
        if not pull > 0.0:
            raise ValueError("the track's pull does not stroke the idler carrier against its tensioner")
        return cylinder_force_n / pull
    crank = idler_crank(spec, geo)
    if not crank.tension_torque_nm_per_n * (-math.copysign(1.0, crank.along[0])) > 0.0:
        raise ValueError("the track's pull does not stroke the idler crank against its tensioner: "
                         "check idler.crank_angle_deg")
    idl = spec.idler
    lever = crank.length_m * abs(crank.along[0])
    weight = 9.81 * lever * (idl.mass_kg + 0.5 * idl.crank_mass_kg)
    return (cylinder_force_n * crank.length_m + weight) / abs(crank.tension_torque_nm_per_n)


def static_track_tension_n(spec: VehicleSpec, geo: SideGeometry) -> float:
    """The static track tension [N] the tensioner's preload holds at the design position
    (:func:`track_tension_held_n` of ``idler.tensioner_preload_n``)."""
    return track_tension_held_n(spec, geo, spec.idler.tensioner_preload_n)
