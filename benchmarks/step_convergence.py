"""Step convergence of the ride indices: the uneven-road base run at several integration steps.

Usage: python benchmarks/step_convergence.py [--steps 3000,6000] [--duration 8] [--jobs 2]
       [--friction-zone V] [--append]

The paper's class C base run (scenarios/paper/road_base.yaml: Gd(n0) 2.56e-4 m^3, isotropic, seed 1),
30 km/h, ``--duration`` s driven, indices y1-y5 from 1 s on (as the road study evaluates them), with
velocity Verlet at h = 1/N s for each N of ``--steps``, physical arm inertia. Prints y1-y5 per step
and their change against the first (the default 1/3000 s) and the real-time factor of each run (runs
``--jobs`` at a time: read the RTF with that in mind). ``--append`` records the table in RESULTS.md.
"""
from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from study.config.loader import load_run_scenario  # noqa: E402
from study.metrics.indices import ResponseSettings, compute_responses  # noqa: E402

from results_log import append_results  # noqa: E402

BASE = Path(__file__).resolve().parents[1] / "scenarios" / "paper" / "road_base.yaml"
KEYS = ("y1_driver_av_mps2", "y2_driver_awz_mps2", "y3_travel_rms_m", "y4_gunner_av_mps2", "y5_shock_peak_mps2")


def run_at(rate_hz: int, duration_s: float, friction_zone_mps: float | None = None) -> dict:
    """y1-y5 and the RTF of the base run at h = 1 / ``rate_hz`` s (``friction_zone_mps``: the friction
    regularisation velocity [m/s], None: the scenario's)."""
    from study.run.simulate import simulate

    base = load_run_scenario(BASE)
    solver = {"step_size_s": 1.0 / rate_hz}
    if friction_zone_mps is not None:
        solver["friction_regularisation_mps"] = friction_zone_mps
    sc = base.model_copy(update={"duration_s": duration_s, "solver": base.solver.model_copy(update=solver)})
    r = simulate(sc)
    out = {"rate_hz": rate_hz, "outcome": r.outcome, "rtf": r.summary["real_time_factor"]}
    if r.outcome == "completed":
        out.update(compute_responses(r.timeseries, ResponseSettings(start_s=1.0)))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", default="3000,6000", help="step rates 1/h [Hz], comma separated; the first is the reference")
    ap.add_argument("--duration", type=float, default=8.0, help="driving time [s]")
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time")
    ap.add_argument("--friction-zone", type=float, default=None,
                    help="friction regularisation velocity [m/s] for every run (default: the scenario's)")
    ap.add_argument("--append", action="store_true", help="record the table in RESULTS.md")
    args = ap.parse_args(argv)
    rates = [int(s) for s in args.steps.split(",")]
    with ProcessPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(run_at, rates, [args.duration] * len(rates), [args.friction_zone] * len(rates)))
    ref = rows[0]
    lines = [f"Class C base run (road_base.yaml), 30 km/h, {args.duration:g} s driven, indices from 1 s, "
             f"{args.jobs} runs at a time"
             + (f", friction regularisation {args.friction_zone:g} m/s" if args.friction_zone is not None else ""), "",
             "| h | outcome | RTF | y1 | y2 | y3 | y4 | y5 |", "|---|---|---|---|---|---|---|---|"]
    for row in rows:
        cells = []
        for k in KEYS:
            if k not in row:
                cells.append("-")
                continue
            change = "" if row is ref or k not in ref else f" ({row[k] / ref[k] - 1:+.1%})"
            cells.append(f"{row[k]:.4g}{change}")
        lines.append(f"| 1/{row['rate_hz']} s | {row['outcome']} | {row['rtf']:.3f} | " + " | ".join(cells) + " |")
    print("\n".join(lines))
    if args.append:
        append_results("step_convergence.py", "\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
