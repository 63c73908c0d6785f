"""``run-study run STUDY.yaml``: run a study (cached, resumable), write its tables, then fit and report.

Every design point and test point of the study is one simulation, cached in ``OUT/runs/<key>/``:
a second call, after Ctrl-C or a crash, reruns only the runs that did not finish. The tables
``OUT/table.csv`` (training points, design order) and ``OUT/test.csv`` and the provenance
``OUT/study.json`` are written at the end; then ``study.answers.pipeline.after_study(OUT)`` fits the
surrogates and writes the report, unless ``--no-report``.

Runs execute in local worker processes (``--jobs N``, default one per core) or on Dask
(``--dask tcp://HOST:PORT`` for a running scheduler whose workers see OUT at the same path,
``--dask local:N`` for a local cluster of N workers). Exit codes: 0 the study finished (failed
runs included, listed in the summary), 1 runtime failure, 2 bad input, 130 interrupted.

OUT is owned by one study at a time (``OUT/study.lock`` names the owner's pid and host): a second
``run`` on the same OUT exits 2 naming the owner instead of waiting, and a lock left by a process
that is gone is taken over. A folder holding a study of another name is refused unless
``--force``. Fit, thresholds and report are rebuilt from the new tables; those of an earlier
study in the folder are removed, never shown as current.
"""
from __future__ import annotations

import argparse
import signal
import sys
import traceback
from pathlib import Path

from study.shared.errors import EXIT_OK, EXIT_RUNTIME, InputError, Problem


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("study", metavar="STUDY.yaml", help="study file (kind: study)")
    parser.add_argument("--out", metavar="DIR", help="study folder (default: reports/<study name>)")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--jobs", type=int, metavar="N", help="local worker processes (default: one per core)")
    where.add_argument("--dask", metavar="ADDR|local:N",
                       help="run on Dask: a scheduler address (tcp://HOST:PORT) or local:N workers")
    parser.add_argument("--retry-failed", action="store_true", help="rerun the runs whose outcome was failed")
    parser.add_argument("--force", action="store_true",
                        help="rerun every run, ignoring the cache; also takes over a folder holding another study")
    parser.add_argument("--quiet", action="store_true",
                        help="no progress: no bar on a terminal, no line per finished run otherwise")
    parser.add_argument("--no-report", action="store_true", help="write the tables only; no fitting, no report")


def run(args: argparse.Namespace) -> int:
    from study.config.loader import load_study
    from study.execution.executors import parse_dask_address
    from study.execution.folder import FolderLock
    from study.execution.runner import StudyRunError, run_study
    from study.shared.files import check_output_dir

    if args.jobs is not None and args.jobs < 1:
        raise InputError(Problem("--jobs", 0, 0, "jobs", f"must be at least 1 (got {args.jobs})"))
    if args.dask is not None:
        try:
            parse_dask_address(args.dask)
        except ValueError as exc:
            raise InputError(Problem("--dask", 0, 0, "dask", str(exc))) from None
    loaded = load_study(args.study)
    out = Path(args.out) if args.out else Path("reports") / loaded.study.name  # the name is one path part
    check_output_dir(out)
    with FolderLock(out):  # held through the fit and the report too
        previous = signal.signal(signal.SIGTERM, _interrupt)  # a batch system's stop: like Ctrl-C
        try:
            summary = run_study(loaded, out, executor="dask" if args.dask else "processes", jobs=args.jobs,
                                dask_address=args.dask, retry_failed=args.retry_failed, force=args.force,
                                progress=not args.quiet)
        except StudyRunError as exc:
            print(f"run-study run: {exc}", file=sys.stderr)
            return EXIT_RUNTIME
        finally:
            signal.signal(signal.SIGTERM, previous)
        print(f"study {loaded.study.name}: {summary.text()}")
        if args.no_report:
            return EXIT_OK
        return _after_study(out)


def _after_study(study_dir: Path) -> int:
    """Fit the surrogates, find the threshold speeds and build the report (study.answers.pipeline)."""
    from study.answers.pipeline import after_study

    try:
        written = after_study(study_dir)
    except InputError:
        raise
    except Exception:
        traceback.print_exc()
        print(f"run-study run: the study finished (tables in {study_dir}) but fitting or reporting failed",
              file=sys.stderr)
        return EXIT_RUNTIME
    print(f"report: {written['html']} and {written['excel']}")
    return EXIT_OK


def _interrupt(signum, frame):
    raise KeyboardInterrupt
