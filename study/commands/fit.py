"""``run-study fit``: fit the three surrogates to columns of a study table and report their accuracy.

    run-study fit TABLE.csv --inputs speed_kmh,gd_n0_m3 --outputs y1_driver_av_mps2,y3_travel_rms_m
                  [--test TEST.csv] [--json] [--rel-rmse rmse_over_mean|mean_relative]
                  [--predict POINTS.csv --model prsm|kriging|rbfnn|best --out PRED.csv]
                  [--fit-json FIT.json]

Rows whose ``outcome`` column (when there is one) is not ``completed`` are left out, and the
number left out is said on stderr. Bad input raises :class:`study.shared.errors.InputError` naming file,
line, column and field (exit code 2).
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import sys

import numpy as np

from study.shared.errors import InputError, Problem
from study.shared.files import check_output_file, write_text
from study.surrogates.document import fit_document, fit_summary
from study.surrogates.registry import SURROGATE_NAMES
from study.surrogates.selection import default_estimators, fit_all, min_training_points
from study.surrogates.validation import REL_RMSE_FORMULAS
from study.shared.tables import COMPLETED, read_table



def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``fit`` subcommand's arguments to ``parser``."""
    parser.add_argument("table", help="study table (CSV with a header row)")
    parser.add_argument("--inputs", required=True, help="comma-separated input columns, e.g. speed_kmh,gd_n0_m3")
    parser.add_argument("--outputs", required=True, help="comma-separated response columns; one set of models each")
    parser.add_argument("--test", help="held-out test table (same columns) for R^2 and RMSE")
    parser.add_argument("--json", action="store_true",
                        help="print {output: {model: metrics, 'best': name}} as JSON "
                             "(null: not available or undefined)")
    parser.add_argument("--rel-rmse", choices=sorted(REL_RMSE_FORMULAS), default="rmse_over_mean",
                        help="relative-RMSE formula: " + "; ".join(f"{k} = {v}" for k, v in REL_RMSE_FORMULAS.items()))
    parser.add_argument("--predict", help="CSV of points (input columns) to predict at")
    parser.add_argument("--model", choices=(*SURROGATE_NAMES, "best"), help="model used with --predict (default: best)")
    parser.add_argument("--out", help="where --predict writes its CSV")
    parser.add_argument("--fit-json", metavar="FIT.json",
                        help="write fit.json for the report: metrics and a 41 x 41 surface per model (two inputs)")
    parser.add_argument("--seed", type=int, default=0, help="seed of every random choice (default 0)")
    parser.add_argument("--kfold", type=int, default=5, help="folds of the k-fold Q^2 (default 5)")
    parser.add_argument("--kriging-restarts", type=int, default=10,
                        help="random restarts of the Kriging likelihood optimiser (default 10)")


def run(args: argparse.Namespace) -> int:
    """Fit, print the accuracy table (or JSON) and optionally write predictions. Returns 0."""
    inputs = _names(args.inputs, "--inputs")
    outputs = _names(args.outputs, "--outputs")
    if set(inputs) & set(outputs):
        raise InputError(f"columns both input and output: {sorted(set(inputs) & set(outputs))}")
    if (args.predict is None) != (args.out is None):
        raise InputError("--predict and --out go together")
    if args.kfold < 2:
        raise InputError(f"--kfold must be at least 2, not {args.kfold}")
    if args.fit_json and len(inputs) != 2:
        raise InputError(f"--fit-json draws surfaces over two inputs; --inputs names {len(inputs)}")
    if args.out:
        check_output_file(args.out, "--out")
    if args.fit_json:
        check_output_file(args.fit_json, "--fit-json")

    train = _read_completed(args.table, inputs + outputs)
    needed = min_training_points(len(inputs), args.kfold)
    if len(train) < needed:
        raise InputError(Problem(args.table, 0, 0, "", f"too few rows: {len(train)} usable, fitting {len(inputs)} "
                                                       f"input(s) with {args.kfold}-fold checks needs {needed}"))
    test = _read_completed(args.test, inputs + outputs) if args.test else None
    X, X_test = train[:, :len(inputs)], None if test is None else test[:, :len(inputs)]

    results = {}
    for j, output in enumerate(outputs, start=len(inputs)):
        y = train[:, j]
        if np.ptp(y) == 0.0:
            raise InputError(Problem(args.table, 0, 0, output,
                                     f"constant response ({y[0]!r} in every row): nothing to fit"))
        try:
            results[output] = fit_all(X, y, X_test, None if test is None else test[:, j], seed=args.seed,
                                      estimators=default_estimators(args.seed, args.kriging_restarts),
                                      kfold=args.kfold, rel_rmse_formula=args.rel_rmse)
        except ValueError as error:
            raise InputError(Problem(args.table, 0, 0, output, str(error))) from error

    if args.json:
        print(json.dumps({name: fit_summary(r) for name, r in results.items()}, indent=2, allow_nan=False))
    else:
        print(accuracy_table(results, args.rel_rmse, len(train), 0 if test is None else len(test), args.kfold))
    if args.predict:
        _write_predictions(args, inputs, results)
    if args.fit_json:
        bounds = list(zip(X.min(axis=0), X.max(axis=0)))
        document = fit_document(results, inputs, args.rel_rmse, bounds)
        write_text(args.fit_json, json.dumps(document, indent=1, allow_nan=False))
        print(f"fit: wrote {args.fit_json}", file=sys.stderr)
    return 0


def _read_completed(path: str, columns: list[str]) -> np.ndarray:
    table, excluded = read_table(path, columns)
    if excluded:
        print(f"fit: excluded {excluded} row(s) of {path} whose outcome is not '{COMPLETED}'", file=sys.stderr)
    return table


def accuracy_table(results: dict, rel_rmse_formula: str, n_train: int, n_test: int, kfold: int) -> str:
    """The accuracy of every model for every output, as aligned text."""
    lines = [f"{n_train} training rows, {n_test} test rows; "
             f"relative RMSE ({rel_rmse_formula}) = {REL_RMSE_FORMULAS[rel_rmse_formula]}"]
    heading = (f"  {'model':<8} {'R2 test':>9} {'relRMSE test':>12} {'RMSE test':>11} {'Q2 LOO':>9} "
               f"{f'Q2 {kfold}-fold':>10}")
    for output, result in results.items():
        lines += ["", output, heading]
        for name in SURROGATE_NAMES:
            m = result[name]
            lines.append(f"  {name:<8} {_fmt(m['r2']):>9} {_fmt(m['rel_rmse']):>12} {_fmt(m['rmse']):>11} "
                         f"{_fmt(m['q2_loo']):>9} {_fmt(m['q2_kfold']):>10}")
        lines.append(f"  best by {result['criterion']}: {result['best']}; "
                     f"best by test RMSE: {result['best_by_test'] or '- (no test set)'}")
    return "\n".join(lines)


def _write_predictions(args, inputs: list[str], results: dict) -> None:
    points = read_table(args.predict, inputs, keep_failed=True)[0]
    columns, used = [points[:, i] for i in range(len(inputs))], {}
    for output, result in results.items():
        name = result["best"] if args.model in (None, "best") else args.model
        mean, std = result["models"][name].predict(points, return_std=True)
        columns += [mean, std]
        used[output] = name
    with open(args.out, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(inputs + [c for o in results for c in (o, f"{o}_std")])
        for row in zip(*columns):
            writer.writerow(["" if math.isnan(v) else f"{v:.9g}" for v in row])
    print(f"fit: wrote {len(points)} prediction(s) to {args.out} with "
          + ", ".join(f"{o}: {n}" for o, n in used.items()), file=sys.stderr)


def _names(text: str, option: str) -> list[str]:
    names = [n.strip() for n in text.split(",")]
    if not all(names):
        raise InputError(f"{option}: empty column name in {text!r}")
    if len(set(names)) != len(names):
        raise InputError(f"{option}: a column is named twice in {text!r}")
    return names


def _fmt(value) -> str:
    if value is None:
        return "-"
    return "nan" if math.isnan(value) else f"{value:.4f}"
