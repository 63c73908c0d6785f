"""When an obstacle run ends, and with what outcome: the vehicle crossed, or where and why it did not.

Pure geometry and bookkeeping, no Exudyn: :mod:`study.run.simulate` feeds :class:`ObstacleWatch` the
state at every check (hull CoM distance driven, forward speed, the shoes' world positions) and
raises the stop it returns. Road and flat runs have no obstacle and end on their nominal driving
time, as before.

The rules (issue [impacts]):

- **crossed**: the rear of the track (the rearmost shoe's centre, less half a pitch) is past the
  obstacle's last edge (a trench's far edge, a wall's face, a bump's far foot; edge roundings
  included). Once the nominal driving time (``distance_m / speed``) is over, a run that has crossed
  and still moves (speed at least the stuck fraction of the target) ends ``completed``. A run that
  crossed early drives on to the nominal time, so the signal window is the one the scenario names.
- **bounced back / rolled back**: the hull CoM is more than ``rollback_limit_m`` behind the
  farthest point it reached; *bounced* when it reversed at more than :data:`BOUNCE_SPEED_MPS`,
  *rolled* otherwise. The run ends ``not_passed`` at once.
- **time limit**: the run has not crossed at twice its nominal driving time plus the stuck time:
  ``not_passed``, naming the limit and how far the rear of the track is from the obstacle's end.

The stuck, tipped and far-wall rules stay where they are (:mod:`study.run.simulate`); they apply to
every run.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from study.terrain.obstacles import ObstacleInfo

#: a hull that moved back at more than this speed [m/s] has bounced (an impact), slower it rolled back
BOUNCE_SPEED_MPS = 0.5


@dataclass(frozen=True)
class Stop:
    """An end of the run decided by the watch: ``outcome`` completed | not_passed, ``reason`` text."""

    outcome: str
    reason: str


def obstacle_end_x_m(obstacle: ObstacleInfo) -> float:
    """World x [m] the whole track must pass: the obstacle's last face or foot plus its edge rounding."""
    return float(obstacle.end_m + obstacle.size.get("edge_radius_m", 0.0))


def rear_of_track_x_m(shoes_m: np.ndarray, pitch_m: float) -> float:
    """World x [m] of the rear end of the track: the rearmost shoe centre less half a pitch.

    ``shoes_m`` (..., 3) shoe centres (pin line) in world coordinates [m].
    """
    shoes = np.asarray(shoes_m, float).reshape(-1, 3)
    return float(np.min(shoes[:, 0])) - 0.5 * pitch_m


def time_limit_s(nominal_s: float, stuck_time_s: float) -> float:
    """Driving time [s] after which an obstacle run that has not crossed ends: 2 x nominal + stuck time."""
    return 2.0 * nominal_s + stuck_time_s


class ObstacleWatch:
    """Follows one obstacle run and says when it ends (see the module docstring).

    ``obstacle`` the road's obstacle; ``nominal_s`` the scenario's driving time [s]; ``target_mps`` the
    speed target [m/s]; ``moving_fraction`` the stuck fraction of the solver settings [-];
    ``rollback_limit_m`` [m]; ``pitch_m`` the shoe pitch [m]; ``stuck_time_s`` [s].
    """

    def __init__(self, obstacle: ObstacleInfo, nominal_s: float, target_mps: float, moving_fraction: float,
                 rollback_limit_m: float, pitch_m: float, stuck_time_s: float):
        self.obstacle = obstacle
        self.end_x_m = obstacle_end_x_m(obstacle)
        self.nominal_s = float(nominal_s)
        self.limit_s = time_limit_s(nominal_s, stuck_time_s)
        self.moving_mps = moving_fraction * target_mps
        self.rollback_limit_m = rollback_limit_m
        self.pitch_m = pitch_m
        self.x_max_m = -np.inf
        self.x_at_max_world_m = 0.0
        self.min_speed_after_max_mps = np.inf
        self.crossed = False
        self.past_m = -np.inf  # rear of the track minus the obstacle's end, at the last check [m]
        self.t_crossed_s: float | None = None
        self.front_x_world_m = float(obstacle.position_m)

    def update(self, t_s: float, x_m: float, x_world_m: float, speed_mps: float, shoes_m: np.ndarray,
               front_x_world_m: float) -> Stop | None:
        """One check: ``t_s`` driving time [s], ``x_m`` hull CoM distance driven [m], ``x_world_m`` its
        world x [m], ``speed_mps`` forward speed, ``shoes_m`` (..., 3) shoe centres, ``front_x_world_m``
        the front of the track [m]. Returns the run's end, or None to go on."""
        self.past_m = rear_of_track_x_m(shoes_m, self.pitch_m) - self.end_x_m
        self.front_x_world_m = float(front_x_world_m)
        if self.past_m > 0.0 and not self.crossed:
            self.crossed, self.t_crossed_s = True, float(t_s)
        if x_m > self.x_max_m:
            self.x_max_m, self.x_at_max_world_m = x_m, x_world_m
            self.min_speed_after_max_mps = np.inf
        else:
            self.min_speed_after_max_mps = min(self.min_speed_after_max_mps, speed_mps)
        back = self.x_max_m - x_m
        if back > self.rollback_limit_m:
            how = "bounced" if self.min_speed_after_max_mps < -BOUNCE_SPEED_MPS else "rolled"
            return Stop("not_passed", f"{how} back {back:.2f} m from the farthest point reached "
                                      f"(x = {self.x_max_m:.2f} m) at t = {t_s:.3f} s, reversing at up to "
                                      f"{-self.min_speed_after_max_mps:.2f} m/s; {self._where(front_x_world_m)}")
        if t_s >= self.nominal_s and self.crossed and speed_mps >= self.moving_mps:
            return Stop("completed", "")
        if t_s >= self.limit_s:
            return self.expired()
        return None

    def expired(self) -> Stop:
        """The end at the time limit (the drive phase ran out without another end): not_passed."""
        state = "crossed but not moving" if self.crossed else "not across"
        return Stop("not_passed", f"time limit {self.limit_s:.2f} s (2 x nominal {self.nominal_s:.2f} s + stuck "
                                  f"time) reached, {state}: {self._where(self.front_x_world_m)}")

    def _where(self, front_x_world_m: float) -> str:
        ob = self.obstacle
        if self.past_m > 0.0:
            return f"rear of the track {self.past_m:.2f} m past the {ob.kind}'s end (x = {self.end_x_m:.2f} m)"
        gap = ob.position_m - front_x_world_m
        front = (f"front of the track {gap:.2f} m before the {ob.kind} (x = {ob.position_m:.2f} m)" if gap > 0
                 else f"front of the track {-gap:.2f} m beyond the {ob.kind}'s start (x = {ob.position_m:.2f} m)")
        return f"{front}, rear {-self.past_m:.2f} m short of its end (x = {self.end_x_m:.2f} m)"

    def summary(self) -> dict:
        """``crossed``, ``past_obstacle_m`` (rear of the track beyond the obstacle's end, negative: short
        of it) and ``obstacle_time_limit_s`` for the run summary."""
        return {"crossed": self.crossed, "past_obstacle_m": float(self.past_m) if np.isfinite(self.past_m) else None,
                "crossed_at_s": self.t_crossed_s, "obstacle_time_limit_s": self.limit_s}
