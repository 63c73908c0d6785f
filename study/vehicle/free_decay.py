"""The hull's free motions on flat ground: free decay (bounce and pitch natural frequencies and
damping) and the drop test (the vehicle released level above the ground).

The vehicle settles at standstill on its default solver settings (sprockets braked by the speed
controller at zero target, the track's pretension raised as a run's settling raises it); then
either the hull gets an initial vertical (bounce) or pitch velocity (free decay), or every body is
lifted by the drop height and released at rest (drop). Free decay: frequency from the mean interval
of zero crossings, damping ratio from the logarithmic decrement of successive peaks. Drop: the
hull's vertical speed at impact and at its rebound, the time until it rests, and the bottom run's
shoes that lift off the ground after the first second.
"""
from __future__ import annotations

import math

import numpy as np

from study.config.solver import SolverSettings
from study.config.vehicle import VehicleSpec
from study.terrain.mesh import flat_surface
from study.vehicle.builder import build_vehicle, settle_pretension
from study.vehicle.drive import SpeedController
from study.vehicle.exu import exu
from study.vehicle.probe import Probe
from study.vehicle.solver import phase_settings, solver_type

#: the hull is at rest when its vertical speed stays below this [m/s] (the drop test's criterion)
REST_SPEED_MPS = 0.05


class _Bench:
    """A vehicle settled on flat ground with its controller braking the sprockets, and a recorder of
    time, hull height, pitch, vertical speed and the bottom run's shoes on the ground, per step."""

    def __init__(self, spec: VehicleSpec, settle_s: float, solver: SolverSettings):
        self.sol = solver
        self.model = build_vehicle(spec, flat_surface(-10.0, 10.0, 5.0), x_range_m=(-8.0, 8.0),
                                   friction_regularisation_mps=solver.friction_regularisation_mps,
                                   contact_path=solver.contact, step_size_s=solver.step_size_s)
        self.probe = Probe(self.model)
        self.ctrl = SpeedController(spec.drive, spec.sprocket_pitch_radius_m)
        self.rows: list[tuple] = []
        self.model.mbs.SetPreStepUserFunction(self._pre)
        settle_pretension(self.model, self._solve, settle_s)
        self.settle_s = settle_s
        self.bottom = self._on_ground() > 0   # shoes of the bottom run at rest (2, N)

    def _on_ground(self) -> np.ndarray:
        """Per shoe (2, N): 1 where its centre is within a pad radius (+ 1 mm) of the ground at z = 0."""
        return (self.probe.shoe_positions()[..., 2] < self.probe.pad_radius + 1e-3).astype(int)

    def _pre(self, mbs, t):
        pos, vel, rot, om = self.probe.hull()
        tl, tr = self.ctrl.update(t, float(vel @ rot[:, 0]), 0.0, 0.0, self.probe.sprocket_omegas(rot, om))
        for side, tq in zip(self.model.sides, (tl, tr)):
            mbs.SetLoadParameter(side.sprocket_load, "loadVector", [0.0, tq, 0.0])
            mbs.SetLoadParameter(side.hull_load, "loadVector", [0.0, -tq, 0.0])
        self.rows.append((t, pos[2], self.probe.angles(rot)[1], vel[2]))
        return True

    def _solve(self, t0: float, t1: float) -> None:
        n = int(round((t1 - t0) / self.sol.step_size_s))
        self.model.mbs.SolveDynamic(phase_settings(self.sol, t0, n), solverType=solver_type(self.sol))

    def release(self, q: np.ndarray, v: np.ndarray, duration_s: float) -> np.ndarray:
        """Start from ``q``, ``v`` (ODE2 coordinates and velocities) and run ``duration_s`` [s]; the
        record (K, 4): time since release [s], hull height [m], pitch [rad], hull vertical speed [m/s]."""
        sd = self.model.mbs.systemData
        sd.SetODE2Coordinates(q, configuration=exu.ConfigurationType.Initial)
        sd.SetODE2Coordinates_t(v, configuration=exu.ConfigurationType.Initial)
        self.rows.clear()
        self._solve(self.settle_s, self.settle_s + duration_s)
        data = np.asarray(self.rows)
        data[:, 0] -= self.settle_s
        return data


def free_decay(spec: VehicleSpec, mode: str, *, settle_s: float = 1.5, duration_s: float = 3.0,
               kick: float | None = None, solver: SolverSettings | None = None) -> dict:
    """Run one free decay; ``mode`` 'bounce' (kick: hull vertical velocity [m/s], default 0.3)
    or 'pitch' (kick: pitch rate [rad/s], default 0.1). Returns frequency_hz, damping_ratio,
    time_s (K,), response (K,) [m or rad]."""
    bench = _Bench(spec, settle_s, solver or SolverSettings())
    sd = bench.model.mbs.systemData
    q, v = np.asarray(sd.GetODE2Coordinates()), np.asarray(sd.GetODE2Coordinates_t())
    h = bench.model.hull.ode2
    if mode == "bounce":
        v[h + 2] += 0.3 if kick is None else kick
    elif mode == "pitch":
        v[h + 4] += 0.1 if kick is None else kick  # local y = pitch axis
    else:
        raise ValueError(f"mode must be 'bounce' or 'pitch', not {mode!r}")
    data = bench.release(q, v, duration_s)
    t, y = data[:, 0], data[:, 1 if mode == "bounce" else 2]
    freq, zeta = decay_parameters(t, y)
    return {"mode": mode, "frequency_hz": freq, "damping_ratio": zeta, "time_s": t, "response": y}


def drop_test(spec: VehicleSpec, *, height_m: float = 0.3, settle_s: float = 1.0, duration_s: float = 3.0,
              solver: SolverSettings | None = None) -> dict:
    """Release the settled vehicle level, every body lifted ``height_m`` [m], at rest. Returns the
    hull's vertical ``impact_mps`` (its largest downward speed before it first turns up), its
    ``rebound_mps`` (the largest upward speed of that first rebound) and their ratio ``rebound_ratio``;
    ``rest_s``, the time after which the hull's vertical speed stays below :data:`REST_SPEED_MPS`
    (None if it never does); ``lifted_shoes``, the most bottom-run shoes off the ground at once after
    the first second (of ``bottom_shoes``); and the record ``time_s``, ``hull_z_m``, ``hull_vz_mps``."""
    bench = _Bench(spec, settle_s, solver or SolverSettings())
    sd = bench.model.mbs.systemData
    q, v = np.asarray(sd.GetODE2Coordinates()).copy(), np.zeros(sd.ODE2Size())
    for body in bench.model.bodies:
        q[body.ode2 + 2] += height_m
    lifted = []

    def count(mbs, t):
        if t - bench.settle_s > 1.0:
            lifted.append(int(np.sum(bench.bottom & (bench._on_ground() == 0))))
        return bench._pre(mbs, t)

    bench.model.mbs.SetPreStepUserFunction(count)
    data = bench.release(q, v, duration_s)
    t, vz = data[:, 0], data[:, 3]
    down = int(np.argmin(vz))                       # fastest fall: the first touchdown's impact
    up = down + int(np.argmax(vz[down:] > 0.0)) if np.any(vz[down:] > 0.0) else len(vz) - 1
    turn = up + int(np.argmax(vz[up:] < 0.0)) if np.any(vz[up:] < 0.0) else len(vz)
    impact, rebound = float(-vz[down]), float(np.max(vz[up:turn])) if turn > up else 0.0
    moving = np.flatnonzero(np.abs(vz) >= REST_SPEED_MPS)
    rest = float(t[moving[-1] + 1]) if len(moving) and moving[-1] + 1 < len(t) else (None if len(moving) else 0.0)
    return {"impact_mps": impact, "rebound_mps": rebound, "rebound_ratio": rebound / impact if impact > 0 else float("nan"),
            "rest_s": rest, "lifted_shoes": max(lifted) if lifted else 0, "bottom_shoes": int(bench.bottom.sum()),
            "time_s": t, "hull_z_m": data[:, 1], "hull_vz_mps": vz}


def oscillator_restitution(damping_ratio: float) -> float:
    """Speed ratio of a linear oscillator's rebound to its impact at ``damping_ratio`` < 1 (half a
    damped period): exp(-zeta pi / sqrt(1 - zeta^2))."""
    return math.exp(-damping_ratio * math.pi / math.sqrt(1.0 - damping_ratio ** 2))


def decay_parameters(t: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """Frequency [Hz] from zero crossings of y - mean(tail) and damping ratio from the log decrement
    of the first two positive peaks (NaN when fewer than 3 crossings)."""
    y = y - np.mean(y[len(y) // 2:])
    s = np.signbit(y)
    idx = np.nonzero(s[1:] != s[:-1])[0]
    if len(idx) < 3:
        return float("nan"), float("nan")
    tc = t[idx] - y[idx] * (t[idx + 1] - t[idx]) / (y[idx + 1] - y[idx])
    period = 2.0 * np.mean(np.diff(tc[:6]))
    peaks = [np.max(np.abs(y[a:b])) for a, b in zip(idx[:-1], idx[1:])]
    zeta = float("nan")
    if len(peaks) >= 3 and peaks[2] > 0:
        delta = math.log(peaks[0] / peaks[2])
        zeta = delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)
    return 1.0 / period, zeta
