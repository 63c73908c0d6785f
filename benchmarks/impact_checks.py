"""The obstacle checks of the impact work in one table: the five wall cases, the obstacle moved by
half a shoe pitch, the 6 km/h limits, and the 2.7 m trench and 0.9 m wall at 6 km/h (the sizes the
paper gives hull peaks for).

Usage: python benchmarks/impact_checks.py [--jobs 2] [--only wall_cases,half_pitch,limits_6kmh,paper_peaks_6kmh] [--append]

Every case is the reference vehicle, obstacle face 7 m ahead (half-pitch cases 7.0668 m), 17 m to
drive, velocity Verlet at the scenario's default step. Prints per case the outcome and reason, where
the vehicle ended (hull CoM x), y5 of the driver seat (30 Hz low pass), the hull CoM vertical
acceleration peak and the road-wheel load peak; then the half-pitch changes of y5 (the [impacts]
limit: 10 %). Runs ``--jobs`` at a time (read wall times with that in mind).
"""
from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from ruamel.yaml import YAML

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from results_log import append_results  # noqa: E402

REFERENCE = Path(__file__).resolve().parents[1] / "scenarios" / "vehicles" / "reference.yaml"
HALF_PITCH_M = 0.0668

#: group -> (label, terrain, speed km/h)
CASES = {
    "wall_cases": [(f"wall {h} m, {v} km/h", {"type": "wall", "height_m": h}, v)
                   for h, v in ((0.4, 28.8), (0.6, 28.8), (0.7, 21.6), (0.8, 14.4), (1.6, 28.8))],
    "half_pitch": [(f"{name}, face at {7.0 + dx:g} m", dict(terrain, position_m=7.0 + dx), v)
                   for name, terrain, v in (("wall 0.8 m, 14.4 km/h", {"type": "wall", "height_m": 0.8}, 14.4),
                                            ("trench 2.5 m, 28.8 km/h", {"type": "trench", "width_m": 2.5}, 28.8))
                   for dx in (0.0, HALF_PITCH_M)],
    "limits_6kmh": [(f"{kind} {size} m, 6 km/h", {"type": kind, key: size}, 6.0)
                    for kind, key, sizes in (("trench", "width_m", (2.75, 2.78)), ("wall", "height_m", (0.95, 1.0)))
                    for size in sizes],
    # the sizes the paper gives hull peaks for (about 20 and 19.5 m/s^2 at 6 km/h)
    "paper_peaks_6kmh": [("trench 2.7 m, 6 km/h", {"type": "trench", "width_m": 2.7}, 6.0),
                         ("wall 0.9 m, 6 km/h", {"type": "wall", "height_m": 0.9}, 6.0)],
}


def run_case(case) -> dict:
    """One case: outcome, reason and the figures of the module docstring."""
    import numpy as np

    from study.config.scenario import RunScenario
    from study.metrics.indices import ResponseSettings, compute_responses
    from study.run.simulate import simulate

    label, terrain, speed = case
    vehicle = YAML(typ="safe").load(REFERENCE.read_text())
    sc = RunScenario.model_validate(dict(name="impact_check", vehicle=vehicle, speed_kmh=speed, distance_m=17.0,
                                         settle_s=1.0, terrain={"position_m": 7.0, "length_m": 40.0, **terrain}))
    r = simulate(sc)
    out = {"label": label, "outcome": r.outcome, "reason": r.reason, "wall_s": r.summary.get("wall_time_s")}
    if r.timeseries:
        resp = compute_responses(r.timeseries, ResponseSettings(start_s=0.0))
        out.update(x_end_m=float(r.timeseries["x_m"][-1]), y5=resp["y5_shock_peak_mps2"],
                   hull_peak=resp["hull_com_peak_az_mps2"], wheel_kn=resp["wheel_load_peak_n"] / 1e3,
                   crossed=r.summary.get("crossed"))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time")
    ap.add_argument("--only", default=",".join(CASES), help="groups to run, comma separated")
    ap.add_argument("--append", action="store_true", help="record the table in RESULTS.md")
    args = ap.parse_args(argv)
    from study import MODEL_VERSION

    cases = [c for g in args.only.split(",") for c in CASES[g]]
    with ProcessPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(run_case, cases))
    lines = [f"Model {MODEL_VERSION}, {args.jobs} runs at a time", "",
             "| case | outcome | ends at x [m] | y5 driver [m/s^2] | hull CoM peak [m/s^2] | wheel load peak [kN] | wall s |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        figures = (f"{r['x_end_m']:.2f} | {r['y5']:.1f} | {r['hull_peak']:.1f} | {r['wheel_kn']:.0f}"
                   if "y5" in r else "- | - | - | -")
        outcome = r["outcome"] + (f": {r['reason']}" if r["reason"] else "")
        lines.append(f"| {r['label']} | {outcome} | {figures} | {r['wall_s']:.0f} |")
    by_label = {r["label"]: r for r in rows}
    for name in ("wall 0.8 m, 14.4 km/h", "trench 2.5 m, 28.8 km/h"):
        a, b = by_label.get(f"{name}, face at 7 m"), by_label.get(f"{name}, face at {7.0 + HALF_PITCH_M:g} m")
        if a and b and "y5" in a and "y5" in b:
            lines.append(f"\n{name}: y5 {a['y5']:.1f} -> {b['y5']:.1f} with the obstacle half a pitch further "
                         f"({b['y5'] / a['y5'] - 1:+.1%})")
    print("\n".join(lines))
    if args.append:
        append_results("impact_checks.py", "\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
