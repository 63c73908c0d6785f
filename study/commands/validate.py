"""``run-study validate FILE...``: check scenario files, report every problem with file:line:col."""
from __future__ import annotations

import argparse
import sys

from study.config.loader import validate_file
from study.shared.errors import EXIT_BAD_INPUT, EXIT_OK, InputError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="+", metavar="FILE", help="run, study or vehicle YAML files")


def run(args: argparse.Namespace) -> int:
    status = EXIT_OK
    for path in args.files:
        try:
            kind = validate_file(path)
        except InputError as exc:
            status = EXIT_BAD_INPUT
            for problem in exc.problems:
                print(problem, file=sys.stderr)
        else:
            print(f"{path}: ok ({kind} file)")
    return status
