"""Wall time of the paper's studies: measured per-run real-time factor x simulated time of each design.

Usage: python benchmarks/study_time.py [--probe-s 1.0] [--cores 2] [--append]

For each paper study (scenarios/paper/*.yaml) one representative design point (the middle of the
design space) is simulated for ``--probe-s`` seconds of driving; its real-time factor (simulated /
wall time, build and settling included) times the study's total simulated time gives the study's
wall time on ``--cores`` parallel processes (assuming they do not slow each other: the measured
study wall time in RESULTS.md is the check). The total simulated time is the driving of every
training and test point plus one settling per study: the runs of a paper study share their settled
state (study/vehicle/settled.py; one key per study, as the flat lead-ins are meshed alike).
Prints the figures and the machine load; ``--append`` adds them to benchmarks/RESULTS.md with the
date and commit.
"""
from __future__ import annotations

import argparse
import os
import resource
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from results_log import append_results  # noqa: E402
from study.config.loader import load_study  # noqa: E402
from study.design.points import make_design, make_test_points  # noqa: E402

STUDIES = ("uneven_road", "trench", "wall")


def study_plan(path: Path) -> tuple[object, list[dict], float]:
    """The loaded study, its points (training + test) and their total simulated time [s]."""
    loaded = load_study(path)
    training = make_design(loaded.study)
    points = training + make_test_points(loaded.study, training)
    scenarios = [loaded.scenario_for(point) for point in points]
    total = max(s.settle_s for s in scenarios) + sum(s.drive_time_s for s in scenarios)
    return loaded, points, total


def probe_rtf(loaded, probe_s: float) -> tuple[float, str]:
    """Real-time factor of the design's centre point driven for ``probe_s`` seconds."""
    from study.run.simulate import simulate

    centre = {v.name: 0.5 * (v.min + v.max) for v in loaded.study.variables}
    scenario = loaded.scenario_for(centre).model_copy(update={"duration_s": probe_s, "distance_m": None})
    result = simulate(scenario)
    return result.summary["real_time_factor"], result.outcome


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--probe-s", type=float, default=1.0, help="driving time of each probe run [s]")
    ap.add_argument("--cores", type=int, default=2, help="parallel processes of a study run")
    ap.add_argument("--append", action="store_true", help="append the figures to benchmarks/RESULTS.md")
    args = ap.parse_args(argv)
    lines = [f"load average before: {os.getloadavg()}"]
    total_wall = 0.0
    for name in STUDIES:
        loaded, points, sim_s = study_plan(REPO / "scenarios" / "paper" / f"{name}.yaml")
        rtf, outcome = probe_rtf(loaded, args.probe_s)
        wall_h = sim_s / rtf / args.cores / 3600.0
        total_wall += wall_h
        lines.append(f"{name}: {len(points)} runs, {sim_s:.0f} s simulated; probe RTF {rtf:.3f} ({outcome}); "
                     f"estimated wall time on {args.cores} cores {wall_h:.2f} h")
    lines.append(f"all three paper studies: estimated {total_wall:.2f} h on {args.cores} cores")
    lines.append(f"peak memory {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB; "
                 f"load average after: {os.getloadavg()}")
    print("\n".join(lines))
    if args.append:
        append_results("study_time.py", "\n".join(f"- {line}" for line in lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
