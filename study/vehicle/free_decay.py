"""Bounce and pitch natural frequencies of the hull from free decay on flat ground.

The vehicle settles at standstill (sprockets braked by the speed controller at zero target), the
hull gets an initial vertical (bounce) or pitch velocity, and the decaying hull height or pitch is
recorded; frequency from the mean interval of zero crossings, damping ratio from the logarithmic
decrement of successive peaks.
"""
from __future__ import annotations

import math

import numpy as np

from study.config.vehicle import VehicleSpec
from study.terrain.mesh import flat_surface
from study.vehicle.builder import build_vehicle
from study.vehicle.drive import SpeedController
from study.vehicle.exu import exu
from study.vehicle.probe import Probe


def free_decay(spec: VehicleSpec, mode: str, *, settle_s: float = 1.5, duration_s: float = 3.0,
               kick: float | None = None, step_s: float = 5e-4) -> dict:
    """Run one free decay; ``mode`` 'bounce' (kick: hull vertical velocity [m/s], default 0.3)
    or 'pitch' (kick: pitch rate [rad/s], default 0.1). Returns frequency_hz, damping_ratio,
    time_s (K,), response (K,) [m or rad]."""
    model = build_vehicle(spec, flat_surface(-10.0, 10.0, 5.0), x_range_m=(-8.0, 8.0))
    probe = Probe(model)
    ctrl = SpeedController(spec.drive, spec.sprocket_pitch_radius_m)
    rows = []

    def pre(mbs, t):
        pos, vel, rot, om = probe.hull()
        tl, tr = ctrl.update(t, float(vel @ rot[:, 0]), 0.0, 0.0, probe.sprocket_omegas(rot, om))
        for side, tq in zip(model.sides, (tl, tr)):
            mbs.SetLoadParameter(side.sprocket_load, "loadVector", [0.0, tq, 0.0])
            mbs.SetLoadParameter(side.hull_load, "loadVector", [0.0, -tq, 0.0])
        rows.append((t, pos[2], probe.angles(rot)[1]))
        return True

    model.mbs.SetPreStepUserFunction(pre)
    _solve(model, 0.0, settle_s, step_s)
    q = np.asarray(model.mbs.systemData.GetODE2Coordinates())
    v = np.asarray(model.mbs.systemData.GetODE2Coordinates_t())
    h = model.hull.ode2
    if mode == "bounce":
        v[h + 2] += 0.3 if kick is None else kick
    elif mode == "pitch":
        v[h + 4] += 0.1 if kick is None else kick  # local y = pitch axis
    else:
        raise ValueError(f"mode must be 'bounce' or 'pitch', not {mode!r}")
    model.mbs.systemData.SetODE2Coordinates(q, configuration=exu.ConfigurationType.Initial)
    model.mbs.systemData.SetODE2Coordinates_t(v, configuration=exu.ConfigurationType.Initial)
    rows.clear()
    _solve(model, settle_s, settle_s + duration_s, step_s)
    data = np.asarray(rows)
    t, y = data[:, 0] - settle_s, data[:, 1 if mode == "bounce" else 2]
    freq, zeta = decay_parameters(t, y)
    return {"mode": mode, "frequency_hz": freq, "damping_ratio": zeta, "time_s": t, "response": y}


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


def _solve(model, t0: float, t1: float, h: float) -> None:
    s = exu.SimulationSettings()
    n = int(round((t1 - t0) / h))
    s.timeIntegration.startTime = t0
    s.timeIntegration.endTime = t0 + n * h
    s.timeIntegration.numberOfSteps = n
    s.timeIntegration.verboseMode = 0
    s.timeIntegration.explicit.computeMassMatrixInversePerBody = True
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    s.solution.file.write = False
    model.mbs.SolveDynamic(s, solverType=exu.DynamicSolverType.RK44)
