"""Whether a vehicle can stand, and whether a run's obstacle lies ahead of it, before anything is
simulated: computed from the vehicle file by :mod:`study.vehicle.geometry` (numpy and scipy, no
Exudyn).

- :func:`vehicle_problems`: the track loop must close within the tensioner's travel (the idler
  moved by up to 0.5 m), neighbouring road wheels must not overlap, the vehicle must stand on its
  road wheels (no idler, sprocket or roller reaching below them) and its belly must clear the ground;
- :func:`footprint_m`: the x extent of the vehicle at the start of a run (hull centre of mass at
  x = 0): its track loop with the pads, and its hull;
- :func:`obstacle_problems`: an obstacle must begin ahead of that footprint (one under or behind the
  vehicle at the start would be driven over, or never met, and the run would still say ``crossed``).

Each check returns ``(dotted field, message)`` pairs, as
:func:`study.config.scenario.semantic_problems` does; lengths in metres, hull frame (x forward, z up).
"""
from __future__ import annotations

import functools

import numpy as np

from study.config.vehicle import VehicleSpec

#: Height a wheel's pin circle may reach below the road wheels' [m] before the vehicle stands on it.
STAND_TOLERANCE_M = 1e-3


def vehicle_problems(spec: VehicleSpec) -> list[tuple[str, str]]:
    """Why ``spec`` cannot stand on level ground as the model builds it (empty: it can)."""
    from study.vehicle import geometry

    problems = []
    rw, pad = spec.road_wheels, spec.track.pad_radius_m
    for i, (front, rear) in enumerate(zip(rw.x_m, rw.x_m[1:]), start=1):
        if front - rear < 2 * rw.radius_m:
            problems.append(("road_wheels.radius_m",
                             f"road wheels {i} and {i + 1} overlap: their axles are {front - rear:.4g} m apart, less "
                             f"than a wheel's diameter {2 * rw.radius_m:.4g} m"))
            break
    lowest = rw.z_m - rw.radius_m - pad  # the pin line under the road wheels
    pitch = spec.track.pitch_m
    others = [("sprocket.z_m", "sprocket", spec.sprocket.z_m - spec.sprocket_pitch_radius_m),
              ("idler.z_m", "idler", spec.idler.z_m - geometry.wrap_radius(spec.idler.radius_m, pad, pitch))]
    if spec.support_rollers is not None:
        others.append(("support_rollers.z_m", "support rollers", spec.support_rollers.z_m
                       - geometry.wrap_radius(spec.support_rollers.radius_m, pad, pitch)))
    for field, name, bottom in others:
        if bottom < lowest - STAND_TOLERANCE_M:
            problems.append((field, f"the {name} reaches {lowest - bottom:.4g} m below the road wheels: the "
                                    f"vehicle would stand on it, not on its road wheels"))
    clearance = geometry.ground_clearance_height(spec) + spec.hull.belly_z_m
    if clearance <= 0:
        problems.append(("hull.belly_z_m", f"the belly lies {-clearance:.4g} m below the ground when the road "
                                           f"wheels stand on it (belly_z_m {spec.hull.belly_z_m:g} m, centre of "
                                           f"mass {geometry.ground_clearance_height(spec):.4g} m above the ground)"))
    if not problems:
        try:
            _side_geometry(spec.model_dump_json())
        except ValueError as exc:  # the loop does not close
            problems.append(("track.shoes", str(exc)))
    return problems


def footprint_m(spec: VehicleSpec) -> dict[str, tuple[float, float]]:
    """``{"track": (rear, front), "hull": (rear, front)}``: the x extent [m] of the track loop (its
    pins plus the pad radius) and of the hull (its length) of the vehicle standing with its hull
    centre of mass at x = 0. Raises ValueError when the loop does not close (:func:`vehicle_problems`
    says so first)."""
    pins = _side_geometry(spec.model_dump_json()).pins[:, 0]
    pad, half_hull = spec.track.pad_radius_m, 0.5 * spec.hull.length_m
    return {"track": (float(np.min(pins)) - pad, float(np.max(pins)) + pad), "hull": (-half_hull, half_hull)}


def obstacle_problems(run) -> list[tuple[str, str]]:
    """An obstacle of ``run`` (a resolved :class:`~study.config.scenario.RunScenario`) that begins
    under or behind the vehicle at the start."""
    start_m = getattr(run.terrain, "start_m", None)
    if start_m is None or not isinstance(run.vehicle, VehicleSpec):
        return []
    try:
        extent = footprint_m(run.vehicle)
    except ValueError:
        return []  # the vehicle's own problem, reported at its file
    front = max(extent["track"][1], extent["hull"][1])
    if start_m() <= front:
        return [("terrain.position_m",
                 f"the {run.terrain.type} begins at x = {start_m():g} m, under the vehicle at the start: standing "
                 f"with its centre of mass at x = 0, its track reaches x = {extent['track'][1]:.3f} m and its hull "
                 f"x = {extent['hull'][1]:.3f} m; put the obstacle beyond {front:.3f} m")]
    return []


@functools.lru_cache(maxsize=16)
def _side_geometry(spec_json: str):
    """The design geometry of one side of the vehicle given as JSON (cached: a study resolves the
    same vehicle for every point)."""
    from study.vehicle import geometry

    return geometry.side_geometry(VehicleSpec.model_validate_json(spec_json))
