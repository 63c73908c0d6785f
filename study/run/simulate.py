"""One run: scenario -> Exudyn vehicle on its terrain -> settle -> drive -> RunResult.

``simulate`` is a pure function of its (picklable) scenario: it builds its own system, so it is
safe in a worker process. The run is two phases, each with its end condition:

- **settle**: ``settle_s`` at standstill (speed target 0) to static equilibrium, or the stored state
  of a run with the same settling key (:mod:`study.vehicle.settled`);
- **drive**: the settled state is given the target speed (hull, wheels and track in steady motion)
  and driven under the speed controller: a road run for the scenario's driving time, an obstacle
  run until it has crossed or is held (:mod:`study.run.end_rules`: completed only when the whole track is
  past the obstacle and moving, never on the clock alone).

The stop rules are a list of small checks (:mod:`study.run.checks`), the recorded signals one table
of readers (:mod:`study.shared.channels`, conventions there). The timeseries cover the driving phase
only: ``time_s`` starts at 0 when driving starts (``settle_s`` is in the summary). Failures end the
run early with the timeseries truncated there: ``failed`` for divergence, a solver error, pad
penetration beyond the limit or a shoe off the pavement (the model is no longer valid);
``not_passed`` for stuck (hung on an obstacle, no traction), tipped, a hull that hit a trench's far
wall below its edge, bounced or rolled back, or an obstacle not crossed in its time limit; a
not_passed reason ends with where the vehicle is held (:mod:`study.run.crossing`).
"""
from __future__ import annotations

import functools
import logging
import math
import time

import numpy as np

from study import MODEL_VERSION
from study.shared.channels import ChannelTable, Sample
from study.run.crossing import hull_outline_xz
from study.run.results import RunResult
from study.run.checks import CheckState, RunContext, drive_checks, first_stop, settle_checks
from study.run.end_rules import ObstacleWatch

__all__ = ["PAVEMENT_MARGIN_M", "simulate"]

_LOG = logging.getLogger(__name__)

#: pavement meshed beyond each track's outer edge [m]: room for the lateral drift of a run (up to
#: 1.34 m measured on rough roads above 45 km/h with the steering-priority controller)
PAVEMENT_MARGIN_M = 1.5
#: the last part of settling over which the ground reaction is averaged [s]: at rest the track's pads and
#: teeth still vibrate (the M113's ground reaction swings by +-3.5 % from step to step at 4 s while its hull
#: stands still to 0.1 mm), so one instant's figure is a poor measure of the static load
STATIC_WINDOW_S = 0.25


class _Stop(Exception):
    """Raised inside the run to end it with an outcome (never leaves :func:`simulate`)."""

    def __init__(self, outcome: str, reason: str):
        super().__init__(reason)
        self.outcome, self.reason = outcome, reason


def simulate(scenario, progress: bool = False, log=None, settled_dir=None, observer=None) -> RunResult:
    """Simulate one :class:`~study.config.scenario.RunScenario`; never raises.

    ``progress``: show a tqdm bar over simulated time; ``log``: a ``logging.Logger`` or a callable
    taking one message string; None logs to the ``study.run.simulate`` logger. ``settled_dir``: a
    folder of settled states (:mod:`study.vehicle.settled`): the run starts driving from a stored
    state of its key instead of settling, or stores the state it settled to. ``observer``: a
    diagnostic hook called as ``observer(t_drive_s, model)`` at the start of every driving step (the
    state the step starts from; the contact forces of its last evaluation), which must not change the
    model (benchmarks/stop_chatter.py records the bump stops with it).
    """
    wall0 = time.perf_counter()
    run = _Run(scenario, progress, log, settled_dir, observer)
    try:
        run.execute()
    except _Stop as stop:
        run.outcome, run.reason = stop.outcome, stop.reason
    except Exception as exc:  # a solver or model error is a failed run, not a crash of the caller
        run.outcome, run.reason = "failed", f"{type(exc).__name__}: {exc} (t = {run.t_drive:.3f} s)"
    finally:
        run.close()
    result = _result(run, time.perf_counter() - wall0)
    run.say(f"{result.outcome} {result.reason}".rstrip() + f" after {result.summary['wall_time_s']:.1f} wall s")
    return result


class _Run:
    """One run's state: the model, its probe and controller, the phase, the checks, the samples."""

    def __init__(self, scenario, progress: bool, log, settled_dir=None, observer=None):
        self.sc, self.settled_dir, self.progress, self.log = scenario, settled_dir, progress, log
        self.observer = observer
        self.h = float(scenario.solver.step_size_s)
        self.sample_every = max(1, int(math.floor(1.0 / (scenario.sample_rate_hz * self.h) + 1e-9)))  # never below the rate
        self.check_every = max(1, int(round(scenario.solver.check_interval_s / self.h)))
        self.outcome, self.reason = "completed", ""
        self.settle_reused = False
        self.x0 = self.y0 = self.yaw0 = 0.0  # start of driving (world x, y, yaw of the hull), set when driving starts
        self.t_drive = 0.0
        self.rows: list[list[float]] = []
        self.channels = ChannelTable(scenario.vehicle.road_wheels.count)
        self.model = self.probe = self.ctrl = self.terrain = self.ground_mesh = self.ctx = self.drive_torques = None
        self.bar, self.static = _Progress(), None
        self.watch: ObstacleWatch | None = None
        self.ground_samples: list[float] = []   # ground reaction over weight, every step of STATIC_WINDOW_S
        self.phase, self.checks = "settle", []
        self.settings, self.n_steps, self.step, self.stop = None, 0, 0, None
        self.stats = {"max_penetration_m": 0.0, "max_shoe_lateral_offset_m": 0.0, "simulated_time_s": 0.0,
                      "far_wall_track_depth_m": 0.0}

    def say(self, msg: str) -> None:
        log = self.log if self.log is not None else _LOG
        (log.info if hasattr(log, "info") else log)(msg)

    # -- the phases -------------------------------------------------------------------------------------
    def execute(self) -> None:
        self._build()
        for phase in PHASES:
            self.phase = phase.name
            phase.run(self)

    def _build(self) -> None:
        t0 = time.perf_counter()
        self.terrain, self.ground_mesh, self.model = build_model(self.sc)
        from study.vehicle.drive import SpeedController
        from study.vehicle.probe import Probe, set_drive_torques

        spec = self.sc.vehicle
        self.probe = Probe(self.model)
        self.drive_torques = functools.partial(set_drive_torques, self.model)  # (left, right) [N m], every step
        self.ctrl = SpeedController(spec.drive, spec.sprocket_pitch_radius_m)
        self.ctx = RunContext(self.sc, self.terrain, [s.y_m for s in self.model.sides], self.probe.pad_radius,
                              hull_outline_xz(spec.hull), self.stats)
        self.say(f"built {self.model.counts} in {time.perf_counter() - t0:.1f} s")
        if self.progress:
            self.bar.start(round(self.sc.settle_s + float(self.sc.drive_time_s), 3), self.sc.name)

    def solve(self, t_start: float, t_end: float) -> None:
        from study.vehicle.exu import console_to_stderr
        from study.vehicle.solver import phase_settings, solver_type

        n = int(round((t_end - t_start) / self.h))
        if n <= 0:
            return
        self.settings, self.n_steps = phase_settings(self.sc.solver, t_start, n), n
        self.step, self.stop = 0, None
        self.model.mbs.SetPreStepUserFunction(self._pre_step)
        with console_to_stderr():
            ok = self.model.mbs.SolveDynamic(self.settings, solverType=solver_type(self.sc.solver))
        if self.stop is not None:
            raise self.stop
        if not ok:
            raise _Stop("failed", f"solver did not finish ({self.phase}, t = {self.t_drive:.3f} s)")
        self.stats["simulated_time_s"] = t_start + n * self.h

    # -- every step ---------------------------------------------------------------------------------------
    def _pre_step(self, mbs, t: float) -> bool:
        try:
            self._control(float(t) - self.h)  # t is the end of the coming step; the state is at its start
            return True
        except _Stop as stop:
            self.stop = stop
            return False

    def _control(self, ts: float) -> None:
        p = self.probe
        self.t_drive = ts - self.sc.settle_s
        self.stats["simulated_time_s"] = ts
        pos, vel, rot, om = p.hull()
        if not (np.all(np.isfinite(pos)) and np.all(np.isfinite(vel)) and np.all(np.isfinite(om))):
            raise _Stop("failed", f"divergence: non-finite hull state at t = {self.t_drive:.3f} s ({self.phase})")
        roll, pitch, yaw = p.angles(rot)
        speed = float(vel @ rot[:, 0])
        omegas = p.sprocket_omegas(rot, om)
        driving = self.phase == "drive"
        if not driving and ts >= self.sc.settle_s - STATIC_WINDOW_S:
            self.ground_samples.append(p.ground_reaction_over_weight())
        dyaw = math.remainder(yaw - self.yaw0, 2 * math.pi) if driving else 0.0
        lateral = float(pos[1] - self.y0) if driving else 0.0
        tl, tr = self.ctrl.update(ts, speed, dyaw, float(om[2]) if driving else 0.0, omegas, lateral)
        self.drive_torques(tl, tr)
        if driving and self.observer is not None:
            self.observer(self.t_drive, self.model)
        self.step += 1
        # the step about to be computed ends at the state the next call samples (or the phase's last state)
        self.settings.timeIntegration.explicit.computeEndOfStepAccelerations = (
            (driving and self.step % self.sample_every == 0) or self.step >= self.n_steps)
        if self.step % self.check_every == 0:
            stop = first_stop(self.checks, CheckState(self.t_drive, ts, self.phase, pos, rot, roll, pitch, speed,
                                                      p.shoe_positions(), self.x0, self.y0))
            if stop is not None:
                raise _Stop(stop.outcome, stop.reason)
        if driving and (self.step - 1) % self.sample_every == 0:
            self.rows.append(self.channels.read(Sample(self.t_drive, pos, vel, rot, roll, pitch, speed, omegas,
                                                       (tl, tr), self.x0, self.y0, p, self.model)))
        self.bar.advance(ts)

    def close(self) -> None:
        self.bar.close()
        if self.model is not None:
            self.model.mbs.SetPreStepUserFunction(0)


class _Settle:
    """Phase 1: ``settle_s`` at standstill (speed target 0), or the stored state of a run with the same
    settling key; ends at ``settle_s`` with the static figures."""

    name = "settle"

    def run(self, r: _Run) -> None:
        from study.vehicle.exu import exu
        from study.vehicle.settled import SettledStore, settle_key

        sc = r.sc
        r.checks = settle_checks(r.ctx)
        store = key = None
        if r.settled_dir is not None and sc.settle_s > 0:
            store = SettledStore(r.settled_dir)
            key = settle_key(sc, *r.ground_mesh, exu.__version__, MODEL_VERSION)
            if self._reuse(r, store.load(key)):
                r.say(f"settled state {key[:16]} reused (settling skipped)")
                return self._report(r)
        from study.vehicle.builder import settle_pretension
        settle_pretension(r.model, r.solve, sc.settle_s)
        r.static = r.probe.static_state()
        if r.ground_samples:
            r.static["ground_reaction_mean_over_weight"] = float(np.mean(r.ground_samples))
            r.static["ground_reaction_window_s"] = min(STATIC_WINDOW_S, float(sc.settle_s))
        if store is not None:
            c = r.ctrl
            store.save(key, r.model.mbs.systemData.GetODE2Coordinates(),
                       {"integral": c.integral, "torques": list(c.torques), "last_t": c.last_t}, r.static)
        self._report(r)

    @staticmethod
    def _reuse(r: _Run, state: dict | None) -> bool:
        """Start from a stored settled ``state`` (coordinates, controller, static figures), if it fits."""
        from study.vehicle.probe import set_coordinates, set_drive_torques

        if state is None or not set_coordinates(r.model, state["q"]):
            return False
        r.model.set_pretension(1.0)
        for name, value in state["controller"].items():
            setattr(r.ctrl, name, value)
        set_drive_torques(r.model, *r.ctrl.torques)  # the loads the last settling step left applied
        r.static, r.settle_reused = state["static"], True
        r.stats["simulated_time_s"] = float(r.sc.settle_s)
        r.bar.advance(float(r.sc.settle_s))
        return True

    @staticmethod
    def _report(r: _Run) -> None:
        r.say(f"settled at t = {r.sc.settle_s:g} s: wheel loads / weight {r.static['wheel_load_sum_over_weight']:.4f}, "
              f"ground reaction / weight {r.static['ground_reaction_over_weight']:.4f}"
              + (f" (mean of the last {r.static['ground_reaction_window_s']:g} s "
                 f"{r.static['ground_reaction_mean_over_weight']:.4f})" if "ground_reaction_mean_over_weight" in r.static else ""))


class _Drive:
    """Phase 2: the settled state given the target speed, driven under the speed controller. A road run
    ends at the scenario's driving time; an obstacle run when it has crossed or is held
    (:class:`~study.run.end_rules.ObstacleWatch`), at the latest at its time limit (not_passed)."""

    name = "drive"

    def run(self, r: _Run) -> None:
        from study.vehicle.probe import impose_forward_speed

        sc, sol = r.sc, r.sc.solver
        pos, _, rot, _ = r.probe.hull()
        r.x0, r.y0 = float(pos[0]), float(pos[1])
        r.yaw0 = r.probe.angles(rot)[2]
        target = sc.speed_kmh / 3.6
        impose_forward_speed(r.model, target)
        r.ctrl.target_mps = target
        if r.terrain.obstacle is not None:
            r.watch = ObstacleWatch(r.terrain.obstacle, float(sc.drive_time_s), target, sol.stuck_speed_fraction,
                                    sol.rollback_limit_m, sc.vehicle.track.pitch_m, sol.stuck_time_s)
        r.checks = drive_checks(r.ctx, target, r.watch)
        if r.watch is None:
            r.solve(sc.settle_s, sc.settle_s + float(sc.drive_time_s))
            return
        r.solve(sc.settle_s, sc.settle_s + r.watch.limit_s + sol.check_interval_s)
        stop = r.watch.expired()  # the phase ran out: the time limit
        raise _Stop(stop.outcome, stop.reason)


#: the run's phases, in order
PHASES = (_Settle(), _Drive())


class _Progress:
    """A tqdm bar over simulated time once started (``run-study simulate``); silent otherwise."""

    def __init__(self):
        self.bar, self.t = None, 0.0

    def start(self, total_s: float, name: str) -> None:
        from tqdm import tqdm
        self.bar = tqdm(total=total_s, unit="sim s", desc=name)

    def advance(self, ts: float) -> None:
        if self.bar is not None and ts - self.t >= 0.05:
            self.bar.update(round(ts - self.t, 3))
            self.t = ts

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _result(run: _Run, wall: float) -> RunResult:
    """The run's :class:`RunResult`: its timeseries (one array per channel) and its summary."""
    ts = {}
    if run.rows:
        data = np.asarray(run.rows, float)
        ts = {name: data[:, i].copy() for i, name in enumerate(run.channels.names)}
    sc, sol = run.sc, run.sc.solver
    sim = float(run.stats["simulated_time_s"])
    integrated = sim - (float(sc.settle_s) if run.settle_reused else 0.0)
    summary = {
        "model_version": MODEL_VERSION, "outcome": run.outcome, "reason": run.reason,
        "settle_s": float(sc.settle_s), "time_base": "time_s = 0 when driving starts; settling excluded",
        "simulated_time_s": sim, "driving_time_s": max(sim - float(sc.settle_s), 0.0),
        "settle_reused": run.settle_reused,
        # the real-time factor counts only the time integrated by this run (not a reused settle)
        "wall_time_s": wall, "real_time_factor": integrated / wall if wall > 0 else None,
        "solver": sol.model_dump(), "speed_target_mps": sc.speed_kmh / 3.6,
        "sample_rate_hz": 1.0 / (run.sample_every * sol.step_size_s),
        "max_penetration_m": run.stats["max_penetration_m"],
        "max_shoe_lateral_offset_m": run.stats["max_shoe_lateral_offset_m"],
        # deepest point below a trench's far edge at which the track pressed on its wall (0: none)
        "far_wall_track_depth_m": run.stats["far_wall_track_depth_m"],
    }
    if run.watch is not None:
        summary.update(run.watch.summary())
    if run.static is not None:
        summary["static"] = run.static
    if run.model is not None:
        c = run.model.counts
        summary.update(bodies=c["bodies"], coordinates=c["coordinates"],
                       contacts={"spheres": c["contact_spheres"], "static_triangles": c["static_triangles"],
                                 "dynamic_triangles": c["dynamic_triangles"]})
    if ts:
        summary.update(mean_speed_mps=float(np.mean(ts["speed_mps"])), mean_track_slip=float(np.mean(ts["track_slip"])),
                       max_abs_lateral_m=float(np.max(np.abs(ts["hull_lateral_m"]))),
                       distance_m=float(ts["x_m"][-1]))
    return RunResult(run.outcome, run.reason, ts, summary)


def build_model(sc, contact_families=None):
    """The terrain, the ground mesh cropped to the run's reach (points, triangles, friction) and the
    built vehicle of scenario ``sc``; ``contact_families`` the contact families to build (None: all;
    fewer only to measure their cost, :mod:`study.vehicle.contact`)."""
    from study.terrain.build import build_terrain
    from study.vehicle.builder import build_vehicle
    from study.vehicle.contact import ALL_FAMILIES

    spec, sol = sc.vehicle, sc.solver
    terrain = build_terrain(sc.terrain, max_dx_m=0.5 * spec.track.pitch_m,
                            road_width_m=spec.track.gauge_m + spec.track.width_m + 2 * PAVEMENT_MARGIN_M)
    x_hi = min(float(terrain.length_m) + 0.0, sc.speed_kmh / 3.6 * float(sc.drive_time_s) + 20.0)
    x_range = (-10.0, max(x_hi, 15.0))
    ground = terrain.surface.crop(*x_range)
    mesh = ground.mesh()
    foot = np.linspace(-3.0, 3.0, 25)
    start_z = float(np.max(terrain.height(foot[:, None], np.array([[-0.5], [0.5]]).T * spec.track.gauge_m)))
    model = build_vehicle(spec, ground, start_height_m=start_z,
                          friction_regularisation_mps=sol.friction_regularisation_mps,
                          cell_size_m=sol.contact_cell_size_m, x_range_m=x_range,
                          arm_tilt_inertia_scale=sol.arm_tilt_inertia_scale,
                          contact_families=ALL_FAMILIES if contact_families is None else frozenset(contact_families),
                          contact_path=sol.contact, step_size_s=sol.step_size_s)
    return terrain, (mesh.points, mesh.triangles, mesh.friction), model
