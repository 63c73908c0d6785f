"""``run-study report RESULTS_DIR [RESULTS_DIR ...] [--out DIR]``: rebuild the HTML and Excel report;
``run-study report --run RUN_DIR [--out DIR]``: the report of one run.

From the files of study folders alone (study.json, table.csv, test.csv and, when present, fit.json,
thresholds.json, passability.json, verification.json, assumptions.json, runs/*/summary.json); no
simulation is rerun. One folder: ``report.html``, ``report.xlsx`` and ``tables/*.csv`` are written
into it. Several folders: one combined report with all their tables, written to ``--out``
(default: ``combined_report`` in the folders' common parent). The HTML is self-contained (inline
CSS and SVG) and works offline.

``--run RUN_DIR``: one run folder (``run-study simulate --out DIR`` or a study's ``runs/<key>/``):
``run_report.html`` with its seat and hull acceleration time histories, the ISO 2631-1 weighted
PSD of the driver's seat, the road-wheel loads and the driver's absorbed power, from its
``timeseries.csv``; written into the run folder unless ``--out``.
"""
from __future__ import annotations

import argparse
import os
from pathlib import Path

from study.shared.errors import EXIT_OK
from study.shared.files import check_output_dir


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("results", nargs="*", metavar="RESULTS_DIR", help="study folder(s) written by run-study run")
    parser.add_argument("--run", metavar="RUN_DIR",
                        help="instead: the report of one run folder (its timeseries.csv): run_report.html")
    parser.add_argument("--out", metavar="DIR",
                        help="output folder (default: the study folder; for several, <common parent>/combined_report)")


def default_out(dirs: list[Path]) -> Path:
    """Where the report goes without --out."""
    if len(dirs) == 1:
        return dirs[0]
    return Path(os.path.commonpath([d.resolve() for d in dirs])) / "combined_report"


def run(args: argparse.Namespace) -> int:
    from study.shared.errors import InputError, Problem
    from study.report.build import build_report, build_run_report

    if args.run:
        if args.results:
            raise InputError(Problem("--run", 0, 0, "run", "give either study folders or --run RUN_DIR, not both"))
        print(f"run report: {build_run_report(Path(args.run), Path(args.out) if args.out else None)}")
        return EXIT_OK
    if not args.results:
        raise InputError(Problem("RESULTS_DIR", 0, 0, "results", "give at least one study folder (or --run RUN_DIR)"))
    dirs = [Path(d) for d in args.results]
    out = Path(args.out) if args.out else default_out(dirs)
    if args.out or out.exists() or len(dirs) > 1:  # a missing single study folder: build_report says so
        check_output_dir(out)
    written = build_report(dirs, out)
    print(f"report: {written['html']}")
    print(f"workbook: {written['excel']}")
    print(f"tables: {written['tables']}/")
    return EXIT_OK
