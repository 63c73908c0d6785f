"""``run-study simulate SCENARIO --out DIR``: one run of the full model.

Writes ``DIR/timeseries.csv`` (``time_s`` and channels with the unit in the name),
``DIR/summary.json`` (model size, solver settings, wall time, real-time factor, outcome, reason) and
``DIR/scenario.json`` (the run as simulated, which ``run-study report --run DIR`` states).
A run that diverges or gets stuck is written with its outcome and reason: exit code 1 for
``failed``, 0 for ``completed`` and ``not_passed`` (a vehicle that does not pass is a result).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from study.config.loader import load_run_scenario
from study.config.scenario import RunScenario, semantic_problems
from study.shared.errors import EXIT_OK, EXIT_RUNTIME, InputError, Problem
from study.shared.files import check_output_dir, write_json


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", metavar="SCENARIO", help="run scenario YAML (kind: run)")
    parser.add_argument("--out", required=True, metavar="DIR", help="output folder")
    parser.add_argument("--duration-s", type=float, metavar="S",
                        help="override the driving time after settling [s] (positive)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    out = check_output_dir(args.out)
    scenario = load_run_scenario(args.scenario)
    if args.duration_s is not None:
        scenario = with_duration(scenario, args.duration_s)
    from study.run.simulate import simulate  # imports Exudyn: only when a simulation is asked for

    result = simulate(scenario, progress=not args.quiet and sys.stderr.isatty())
    result.write(out)
    write_json(Path(out) / "scenario.json", scenario.model_dump(mode="json"))  # what was run, for report --run
    s = result.summary
    print(f"{scenario.name}: {result.outcome}" + (f" ({result.reason})" if result.reason else ""))
    for key in ("bodies", "coordinates", "simulated_time_s", "wall_time_s", "real_time_factor"):
        if key in s:
            print(f"  {key}: {s[key]}")
    print(f"  written: {Path(args.out) / 'timeseries.csv'}, {Path(args.out) / 'summary.json'}, "
          f"{Path(args.out) / 'scenario.json'}")
    return EXIT_RUNTIME if result.outcome == "failed" else EXIT_OK


def with_duration(scenario: RunScenario, duration_s: float) -> RunScenario:
    """``scenario`` driving ``duration_s`` [s] instead of its own time or distance, checked as the
    file's own value is (finite, within bounds, on the road): a bad value is an InputError at
    ``--duration-s``."""
    data = scenario.model_dump()
    data.update(duration_s=duration_s, distance_m=None)
    try:
        changed = RunScenario.model_validate(data)
    except ValueError as exc:  # pydantic's ValidationError
        messages = "; ".join(err["msg"] for err in exc.errors()) if hasattr(exc, "errors") else str(exc)
        raise InputError(Problem("--duration-s", 0, 0, "duration_s", f"{messages} (got {duration_s})")) from None
    problems = [f"{message}" for _, message in semantic_problems(changed)]
    if problems:
        raise InputError([Problem("--duration-s", 0, 0, "duration_s", message) for message in problems])
    return changed
