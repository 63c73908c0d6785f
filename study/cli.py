"""``run-study``: the workbench's command line.

Exit codes: 0 success, 1 runtime failure, 2 bad input (every problem printed as
``file:line:col: field: message``). Each subcommand lives in ``study.commands.<name>`` with
``add_arguments(parser)`` and ``run(args) -> int``; its input is validated before any work.
"""
from __future__ import annotations

import argparse
import importlib
import sys

from study import __version__
from study.shared.errors import EXIT_BAD_INPUT, EXIT_RUNTIME, InputError

SUBCOMMANDS = {
    "validate": "check scenario files (run, study, vehicle) and report every problem with file:line:col",
    "schema": "print the JSON Schema of each scenario file kind (for editor autocompletion)",
    "simulate": "run one scenario with the full Exudyn model; writes timeseries.csv and summary.json",
    "run": "run a study (design of experiments, cached and resumable), then fit and report",
    "fit": "fit the surrogates (response surface, Kriging, RBF network) to a study table",
    "report": "rebuild the HTML and Excel report of a study folder without rerunning simulations",
    "metrics": "ride and shock indices (ISO 2631-1, absorbed power, 30 Hz shock peak) of an accelerometer CSV",
    "terrain": "write the road profile, pavement nodes and triangles of a scenario's terrain",
    "passability": "geometric trench and wall passability of a vehicle, optionally verified by simulation",
    "compare": "compare the indices of a measured accelerometer file with the matching simulation",
}


def _command_module(name: str):
    try:
        return importlib.import_module(f"study.commands.{name}")
    except ModuleNotFoundError as exc:
        if exc.name == f"study.commands.{name}":
            return None
        raise


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="run-study",
        description="Open tracked-vehicle ride and obstacle study workbench. "
                    "Units: SI throughout (m, s, kg, N); speeds in km/h where the key says _kmh.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, help_text in SUBCOMMANDS.items():
        module = _command_module(name)
        p = sub.add_parser(name, help=help_text, description=(module.__doc__ if module else help_text))
        if module is not None:
            module.add_arguments(p)
        else:
            p.add_argument("rest", nargs=argparse.REMAINDER)
        p.set_defaults(_module=module, _name=name)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return EXIT_BAD_INPUT
    if args._module is None:
        print(f"run-study {args._name}: not implemented yet", file=sys.stderr)
        return EXIT_RUNTIME
    try:
        return int(args._module.run(args) or 0)
    except InputError as exc:
        for problem in exc.problems:
            print(problem, file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted; finished work is kept", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
