"""Speed benchmark of the full vehicle model: flat ground and an ISO 8608 class C road at 30 km/h.

Usage: python benchmarks/vehicle_speed.py [--duration 5] [--settle 0.5] [--threads 1] [--speed 30]

Prints, per case: bodies, coordinates, contact spheres, wall time, real-time factor (simulated
settle + drive time over wall time), driver vertical RMS (unweighted, mean removed), mean speed,
slip, drift; then the peak resident memory (resource.getrusage) and the machine load
(os.getloadavg) before and after.
"""
from __future__ import annotations

import argparse
import os
import resource
import sys
from pathlib import Path

import numpy as np
from ruamel.yaml import YAML

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from study.config.scenario import RunScenario  # noqa: E402
from study.run.simulate import simulate  # noqa: E402

REFERENCE = Path(__file__).resolve().parents[1] / "scenarios" / "vehicles" / "reference.yaml"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=5.0, help="driving time per case [s]")
    ap.add_argument("--settle", type=float, default=0.5, help="settling time per case [s]")
    ap.add_argument("--threads", type=int, default=1, help="solver threads")
    ap.add_argument("--speed", type=float, default=30.0, help="speed [km/h]")
    args = ap.parse_args(argv)
    vehicle = YAML(typ="safe").load(REFERENCE.read_text())
    length = args.speed / 3.6 * args.duration + 40.0
    cases = {"flat": {"type": "flat", "length_m": length},
             "iso8608_C": {"type": "iso8608", "road_class": "C", "length_m": length, "lead_in_m": 5.0}}
    print(f"load average before: {os.getloadavg()}")
    for name, terrain in cases.items():
        sc = RunScenario.model_validate(dict(name=name, vehicle=vehicle, terrain=terrain, speed_kmh=args.speed,
                                             duration_s=args.duration, settle_s=args.settle,
                                             solver={"threads": args.threads}))
        r = simulate(sc, progress=True)
        s, ts = r.summary, r.timeseries
        az = ts.get("driver_az_mps2", np.zeros(1))
        print(f"{name}: outcome {r.outcome} {r.reason}".rstrip())
        print(f"  bodies {s.get('bodies')}, coordinates {s.get('coordinates')}, contacts {s.get('contacts')}")
        print(f"  wall {s['wall_time_s']:.1f} s for {s['simulated_time_s']:.2f} s simulated: "
              f"RTF {s['real_time_factor']:.4f} ({1 / s['real_time_factor']:.1f} wall s per simulated s)")
        if ts:
            print(f"  driver az RMS {np.std(az):.3f} m/s^2, mean speed {np.mean(ts['speed_mps']):.3f} m/s "
                  f"(target {args.speed / 3.6:.3f}), slip {np.mean(ts['track_slip']):.4f}, "
                  f"max drift {np.max(np.abs(ts['hull_lateral_m'])):.4f} m")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"peak memory {peak:.0f} MB; load average after: {os.getloadavg()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
