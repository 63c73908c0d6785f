"""Nose landing: the reference vehicle over a 2.0 m trench at walking pace, where its nose dips and the
front idler lands on the far pavement.

Usage: python benchmarks/nose_landing.py [--width 2.0] [--speed 7.2] [--contact vehicle|general] [--vehicle FILE]
       [--append]

A 2.0 m trench (0.68 m inside the static capability) at 7.2 km/h, near edge 7 m ahead. The front wheels
hang over the gap and the nose dips slowly until the idler comes down on the far side. Prints the
run's outcome, y5 (the driver's 30 Hz shock peak) against its 25 m/s^2 limit, the peak hull vertical
acceleration, the lowest wheel load, and the idler's landing: its vertical speed before and after
(the left idler's axle, ``idler_vz_left_mps``, :func:`idler_landing`) and their ratio, the idler's
restitution. ``--append`` records the figures in RESULTS.md.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from ruamel.yaml import YAML

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from study.config.scenario import RunScenario  # noqa: E402
from study.metrics.indices import compute_responses  # noqa: E402
from study.run.simulate import simulate  # noqa: E402

from results_log import append_results  # noqa: E402

REFERENCE = Path(__file__).resolve().parents[1] / "scenarios" / "vehicles" / "reference.yaml"


def idler_landing(t: np.ndarray, vz: np.ndarray) -> dict:
    """The idler's landing in its vertical speed ``vz`` (n,) [m/s] at times ``t`` (n,) [s]: the largest
    upward acceleration; its onset, the last sample within 0.2 s before where the acceleration is below
    a tenth of that peak; the impact speed, the fastest fall from 0.05 s before the onset to the peak;
    the compression ends where vz first turns up through zero, and the rebound is the largest upward
    speed over as long again (a spring-damper unloads in about the time it loaded: the vehicle's own
    levelling, seconds long, comes after). Returns time, impact and rebound speeds, their ratio."""
    az = np.gradient(vz, t)
    peak = int(np.argmax(az))
    before = np.flatnonzero((t >= t[peak] - 0.2) & (t <= t[peak]) & (az < 0.1 * az[peak]))
    onset = int(before[-1]) if len(before) else peak
    window = (t >= t[onset] - 0.05) & (t <= t[peak])
    impact = float(-np.min(vz[window]))
    up = np.flatnonzero((np.arange(len(t)) > peak) & (vz > 0.0))
    turn = int(up[0]) if len(up) else len(t) - 1
    unload = (t >= t[turn]) & (t <= t[turn] + (t[turn] - t[onset]))
    rebound = float(np.max(vz[unload])) if np.any(unload) else 0.0
    return {"time_s": float(t[peak]), "impact_mps": impact, "rebound_mps": rebound,
            "restitution": rebound / impact if impact > 0 else float("nan")}


def run(width_m: float, speed_kmh: float, contact: str, vehicle_file: Path = REFERENCE) -> tuple:
    vehicle = YAML(typ="safe").load(vehicle_file.read_text())
    sc = RunScenario.model_validate({
        "vehicle": vehicle, "speed_kmh": speed_kmh, "distance_m": 17.0, "settle_s": 1.0,
        "terrain": {"type": "trench", "width_m": width_m, "depth_m": 2.0, "position_m": 7.0, "length_m": 40.0},
        "solver": {"contact": contact}})
    return sc, simulate(sc)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--width", type=float, default=2.0, help="trench width [m]")
    ap.add_argument("--speed", type=float, default=7.2, help="speed [km/h]")
    ap.add_argument("--contact", default="vehicle", choices=("vehicle", "general"), help="contact path")
    ap.add_argument("--vehicle", type=Path, default=REFERENCE, help="vehicle file (default: the reference vehicle)")
    ap.add_argument("--append", action="store_true", help="append the figures to RESULTS.md")
    args = ap.parse_args(argv)
    sc, r = run(args.width, args.speed, args.contact, args.vehicle)
    ts = r.timeseries
    lines = [f"- {args.width:g} m trench at {args.speed:g} km/h, contact path {args.contact}: {r.outcome} {r.reason}".rstrip()]
    if ts:
        y = compute_responses(ts)
        loads = np.array([ts[n] for n in ts if n.startswith("load_wheel")])
        land = idler_landing(ts["time_s"], ts["idler_vz_left_mps"])
        lines += [f"- y5 (driver, 30 Hz) {y['y5_shock_peak_mps2']:.1f} m/s^2 (limit 25); peak hull vertical "
                  f"acceleration {np.max(np.abs(ts['hull_az_mps2'])):.1f} m/s^2; lowest wheel load {loads.min() / 1e3:.2f} kN",
                  f"- idler landing at t = {land['time_s']:.2f} s: {land['impact_mps']:.2f} m/s down, "
                  f"{land['rebound_mps']:.2f} m/s up at separation: restitution {land['restitution']:.2f} (aim <= 0.4)",
                  f"- real-time factor {r.summary['real_time_factor']:.3f}"]
    print("\n".join(lines))
    if args.append:
        append_results("nose_landing.py", "\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
