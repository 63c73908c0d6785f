"""Ride indices y1-y4 against the evaluated duration of one uneven-road run: how long a road run must be.

Usage: python benchmarks/road_duration.py [--speed 30] [--gd 2.56e-4] [--drive 12] [--start 1] [--append]

One run of the road study's base scenario (scenarios/paper/road_base.yaml, speed and Gd(n0) as
given) is driven for ``--drive`` seconds; y1-y4 are evaluated on windows [start, start + T] for
growing T and printed with their deviation from the longest window. The spread of the shorter
windows is the sampling error a study of that run length carries (an RMS over T seconds of a
random road has a relative standard error of roughly 1 / sqrt(2 B T) for a response of bandwidth B).
``--append`` adds the table to benchmarks/RESULTS.md with the date and commit.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from results_log import append_results  # noqa: E402
from study.config.loader import load_run_scenario  # noqa: E402
from study.metrics.indices import ResponseSettings, compute_responses  # noqa: E402

BASE = REPO / "scenarios" / "paper" / "road_base.yaml"
INDICES = ("y1_driver_av_mps2", "y2_driver_awz_mps2", "y3_travel_rms_m", "y4_gunner_av_mps2")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speed", type=float, default=30.0, help="speed [km/h]")
    ap.add_argument("--gd", type=float, default=2.56e-4, help="Gd(n0) [m^3]")
    ap.add_argument("--drive", type=float, default=12.0, help="driving time [s]")
    ap.add_argument("--start", type=float, default=1.0, help="evaluation start after driving starts [s]")
    ap.add_argument("--append", action="store_true", help="append the table to benchmarks/RESULTS.md")
    args = ap.parse_args(argv)
    from study.run.simulate import simulate

    base = load_run_scenario(BASE)
    terrain = base.terrain.model_copy(update={"gd_n0_m3": args.gd})
    scenario = base.model_copy(update={"terrain": terrain, "speed_kmh": args.speed, "duration_s": args.drive,
                                       "distance_m": None})
    result = simulate(scenario, progress=True)
    if result.outcome != "completed":
        print(f"run {result.outcome}: {result.reason}")
        return 1
    t_end = float(result.timeseries["time_s"][-1])
    durations = [d for d in (2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0) if args.start + d <= t_end + 1e-9]
    rows = {d: compute_responses(result.timeseries, ResponseSettings(start_s=args.start, end_s=args.start + d))
            for d in durations}
    ref = rows[durations[-1]]
    lines = [f"road_duration.py --speed {args.speed:g} --gd {args.gd:g} --drive {args.drive:g} --start {args.start:g}: "
             f"RTF {result.summary['real_time_factor']:.3f}",
             "",
             "| evaluated s | " + " | ".join(INDICES) + " |",
             "|---|" + "---|" * len(INDICES)]
    for d in durations:
        cells = [f"{rows[d][k]:.4g} ({100 * (rows[d][k] / ref[k] - 1):+.1f} %)" for k in INDICES]
        lines.append(f"| {d:g} | " + " | ".join(cells) + " |")
    print("\n".join(lines))
    if args.append:
        append_results("road_duration.py", "\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
