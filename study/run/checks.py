"""The stop rules of a run, as a list of small checks (no Exudyn).

Every ``solver.check_interval_s`` the run (:mod:`study.run.simulate`) builds a :class:`CheckState` and
asks each check in turn; the first that returns a :class:`~study.run.end_rules.Stop` ends the run. Checks
also keep the measurements they make (penetration, lateral shoe offset, far-wall depth) in the
run's ``stats``. The order is the order of precedence:

1. :class:`Diverged` (failed): a non-finite shoe state;
2. :class:`OffPavement` (failed): a shoe's outer edge beyond the meshed pavement;
3. :class:`Penetration` (failed): pad penetration beyond ``solver.penetration_limit_m``;
4. :class:`ShoeOffset` (measurement only): shoes' lateral offset from their track centreline;
5. :class:`Tipped` (not_passed): roll or pitch beyond ``solver.tip_limit_deg``;
6. driving only: :class:`FarWall` (not_passed: hull into a trench's far wall below its edge),
   :class:`Crossing` (obstacle runs: crossed, bounced/rolled back, time limit; :mod:`study.run.end_rules`),
   :class:`Stuck` (not_passed: below the stuck speed for ``solver.stuck_time_s``).

A not_passed reason ends with where the vehicle is held (:func:`study.run.crossing.stop_diagnosis`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from study.run.crossing import far_wall_strike, far_wall_track_depth, stop_diagnosis
from study.run.end_rules import ObstacleWatch, Stop


@dataclass
class CheckState:
    """What the checks see: driving time ``t_s`` [s] (negative while settling) and ``t_abs_s`` on the
    settle + drive clock [s], ``phase`` settle |
    drive, hull CoM ``pos`` (3,) [m] and ``rot`` (3, 3), ``roll``/``pitch`` [rad], forward ``speed``
    [m/s], ``shoes`` (2, N, 3) shoe centres, world [m]; ``x0``/``y0`` the start of driving [m]."""

    t_s: float
    t_abs_s: float
    phase: str
    pos: np.ndarray
    rot: np.ndarray
    roll: float
    pitch: float
    speed: float
    shoes: np.ndarray
    x0: float
    y0: float


class RunContext:
    """What the checks need of the run: ``scenario``, ``terrain``, the model's ``side_y_m`` (2,) track
    centrelines [m], ``pad_radius_m``, the hull's lower ``hull_outline`` (K, 2) and the ``stats`` dict."""

    def __init__(self, scenario, terrain, side_y_m, pad_radius_m: float, hull_outline: np.ndarray, stats: dict):
        self.sc, self.sol, self.terrain = scenario, scenario.solver, terrain
        self.side_y_m = np.asarray(side_y_m, float)
        self.pad_radius_m = pad_radius_m
        self.hull_outline = hull_outline
        self.stats = stats

    def held(self, s: CheckState) -> str:
        """'; ' and where the vehicle is held against the obstacle, or ''."""
        text = stop_diagnosis(self.terrain.faces, self.terrain.obstacle, s.shoes, self.pad_radius_m, s.pos, s.rot,
                              self.hull_outline)
        return f"; {text}" if text else ""


class Diverged:
    def __init__(self, ctx: RunContext):
        self.ctx = ctx

    def __call__(self, s: CheckState) -> Stop | None:
        if not np.all(np.isfinite(s.shoes)):
            return Stop("failed", f"divergence: non-finite shoe state at t = {s.t_s:.3f} s ({s.phase})")
        return None


class OffPavement:
    def __init__(self, ctx: RunContext):
        self.ctx = ctx

    def __call__(self, s: CheckState) -> Stop | None:
        half_road = 0.5 * self.ctx.terrain.road_width_m
        edge = float(np.max(np.abs(s.shoes[..., 1]))) + 0.5 * self.ctx.sc.vehicle.track.width_m
        if edge > half_road:
            return Stop("failed", f"left the pavement: a shoe's outer edge at |y| = {edge:.2f} m, the mesh ends at "
                                  f"{half_road:.2f} m (hull drift {s.pos[1] - s.y0:+.2f} m) at t = {s.t_s:.3f} s")
        return None


class Penetration:
    """Pad penetration into the ground: the lowest ground within two pad radii ahead/behind (a pad
    pressed on a wall edge is not "in" the wall)."""

    def __init__(self, ctx: RunContext):
        self.ctx = ctx

    def __call__(self, s: CheckState) -> Stop | None:
        ctx, r = self.ctx, self.ctx.pad_radius_m
        dx = 2.0 * r
        ground = np.minimum.reduce([ctx.terrain.height(s.shoes[..., 0] + d, s.shoes[..., 1]) for d in (-dx, 0.0, dx)])
        depth = float(np.max(ground + r - s.shoes[..., 2]))
        ctx.stats["max_penetration_m"] = max(ctx.stats["max_penetration_m"], depth)
        if depth > ctx.sol.penetration_limit_m:
            return Stop("failed", f"penetration {depth * 1000:.0f} mm beyond the limit at t = {s.t_s:.3f} s")
        return None


class ShoeOffset:
    def __init__(self, ctx: RunContext):
        self.ctx = ctx

    def __call__(self, s: CheckState) -> Stop | None:
        local = (s.shoes - s.pos) @ s.rot  # hull frame
        offset = float(np.max(np.abs(local[..., 1] - self.ctx.side_y_m[:, None])))
        self.ctx.stats["max_shoe_lateral_offset_m"] = max(self.ctx.stats["max_shoe_lateral_offset_m"], offset)
        return None


class Tipped:
    def __init__(self, ctx: RunContext):
        self.ctx = ctx

    def __call__(self, s: CheckState) -> Stop | None:
        limit = math.radians(self.ctx.sol.tip_limit_deg)
        if abs(s.roll) > limit or abs(s.pitch) > limit:
            return Stop("not_passed", f"tipped: roll {math.degrees(s.roll):.0f} deg, pitch {math.degrees(s.pitch):.0f} "
                                      f"deg at t = {s.t_s:.3f} s" + self.ctx.held(s))
        return None


class FarWall:
    """A hull that hits a trench's far wall below its edge (:func:`study.run.crossing.far_wall_strike`)."""

    def __init__(self, ctx: RunContext):
        self.ctx = ctx

    def __call__(self, s: CheckState) -> Stop | None:
        ctx = self.ctx
        ctx.stats["far_wall_track_depth_m"] = max(ctx.stats["far_wall_track_depth_m"], far_wall_track_depth(
            ctx.terrain.faces, s.shoes, ctx.pad_radius_m))
        strike = far_wall_strike(ctx.terrain.faces, s.pos, s.rot, ctx.hull_outline)
        if strike is None:
            return None
        face, depth, part = strike
        return Stop("not_passed", f"{part} fell into the trench and hit the far wall: hull {depth:.2f} m below its "
                                  f"edge (x = {face.x_m:.2f} m) at t = {s.t_s:.3f} s, x = {s.pos[0] - s.x0:.2f} m"
                                  + ctx.held(s))


class Crossing:
    """Obstacle runs: the :class:`~study.run.end_rules.ObstacleWatch` decides completed, bounced/rolled back, time limit."""

    def __init__(self, ctx: RunContext, watch: ObstacleWatch):
        self.ctx, self.watch = ctx, watch

    def __call__(self, s: CheckState) -> Stop | None:
        front = float(np.max(s.shoes[..., 0])) + 0.5 * self.ctx.sc.vehicle.track.pitch_m
        end = self.watch.update(s.t_s, float(s.pos[0] - s.x0), float(s.pos[0]), s.speed, s.shoes, front)
        if end is None or end.outcome == "completed":
            return end
        return Stop(end.outcome, end.reason + self.ctx.held(s))


class Stuck:
    """Below ``stuck_speed_fraction`` of the target for ``stuck_time_s``: hung on an obstacle, no traction."""

    def __init__(self, ctx: RunContext, target_mps: float):
        self.ctx, self.target = ctx, target_mps
        self.slow_since: float | None = None

    def __call__(self, s: CheckState) -> Stop | None:
        sol = self.ctx.sol
        if s.speed >= sol.stuck_speed_fraction * self.target:
            self.slow_since = None
            return None
        now = s.t_abs_s
        self.slow_since = now if self.slow_since is None else self.slow_since
        if now - self.slow_since >= sol.stuck_time_s:
            return Stop("not_passed", f"stuck: speed below {sol.stuck_speed_fraction:.0%} of the target for "
                                      f"{sol.stuck_time_s:g} s at t = {s.t_s:.3f} s, x = {s.pos[0] - s.x0:.2f} m"
                                      + self.ctx.held(s))
        return None


def settle_checks(ctx: RunContext) -> list:
    """The checks of the settling phase."""
    return [Diverged(ctx), OffPavement(ctx), Penetration(ctx), ShoeOffset(ctx), Tipped(ctx)]


def drive_checks(ctx: RunContext, target_mps: float, watch: ObstacleWatch | None) -> list:
    """The checks of the driving phase: the settling ones, then far wall, crossing (obstacle runs) and stuck."""
    crossing = [Crossing(ctx, watch)] if watch is not None else []
    return settle_checks(ctx) + [FarWall(ctx)] + crossing + [Stuck(ctx, target_mps)]


def first_stop(checks: list, state: CheckState) -> Stop | None:
    """The first check's stop, in order, or None."""
    for check in checks:
        stop = check(state)
        if stop is not None:
            return stop
    return None
