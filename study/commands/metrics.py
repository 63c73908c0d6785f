"""``run-study metrics FILE.csv``: every ride and shock index of one accelerometer file.

The file is a plain comma-separated table (no quoted commas) with a header row naming the
columns; the time column in s (uniformly sampled, >= 250 Hz), three acceleration columns in
m/s^2 (x, y on the seat with Wd, z with Wk; gravity excluded). Other columns are ignored.
Bad input raises :class:`study.shared.errors.InputError`, each problem naming the CSV line (the header
is line 1), the character column and the column name.
"""
from __future__ import annotations

import argparse
import difflib
import json
import math
from dataclasses import dataclass

import numpy as np

from study.shared.channels import SEATS
from study.shared.tables import read_csv_rows
from study.shared.errors import EXIT_OK, InputError, Problem
from study.metrics.indices import (comfort_class, evaluation_window, first_irregular_step,
                                   sample_rate_hz, seat_indices)
from study.metrics.weighting import check_sample_rate

CREST_FACTOR_LIMIT = 9.0
#: Largest seat acceleration accepted [m/s^2] (about 1000 g, far beyond any seat or shock record;
#: a larger value is a unit or file error, and squares of 1e300 overflow to infinity).
MAX_ACCELERATION_MPS2 = 1e4
#: Largest time value accepted [s] (115 days; larger times lose the sample spacing to round-off).
MAX_TIME_S = 1e7


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``metrics`` command's arguments to ``parser``."""
    parser.add_argument("file", help="accelerometer CSV with a header row")
    parser.add_argument("--json", action="store_true",
                        help="print a JSON object instead of a table")
    parser.add_argument("--time-col", default="time_s", help="time column, s (default: time_s)")
    parser.add_argument("--seat", choices=SEATS,
                        help="read the seat's columns of a simulated timeseries.csv (<seat>_ax_mps2, "
                             "<seat>_ay_mps2, <seat>_az_mps2); default: ax_mps2, ay_mps2, az_mps2")
    parser.add_argument("--ax-col", help="x acceleration column, m/s^2 (overrides --seat)")
    parser.add_argument("--ay-col", help="y acceleration column, m/s^2 (overrides --seat)")
    parser.add_argument("--az-col", help="z (vertical) acceleration column, m/s^2 (overrides --seat)")
    parser.add_argument("--start-s", type=float, default=0.0,
                        help="start of the evaluation window in the file's time, s (default 0); "
                             "earlier samples only warm the filters up")


def run(args: argparse.Namespace) -> int:
    """Compute and print the indices of ``args.file``; 0 on success, InputError on bad input."""
    path = args.file
    prefix = f"{args.seat}_" if args.seat else ""
    ax, ay, az = (given or f"{prefix}{axis}_mps2" for given, axis in
                  ((args.ax_col, "ax"), (args.ay_col, "ay"), (args.az_col, "az")))
    names = [args.time_col, ax, ay, az]
    table = _read_columns(path, names)
    columns = table.columns
    time = columns[args.time_col]
    fs = _sample_rate(table, args.time_col)
    try:
        window = evaluation_window(time, args.start_s)
    except ValueError as error:
        raise InputError(Problem(path, 0, 0, "--start-s", str(error))) from None
    seat = seat_indices(columns[ax], columns[ay], columns[az], fs, window)
    report = {
        "file": str(path),
        "sample_rate_hz": fs,
        "duration_s": float(time[-1] - time[0]),
        "start_s": args.start_s,
        "awx_mps2": seat.awx_mps2,
        "awy_mps2": seat.awy_mps2,
        "awz_mps2": seat.awz_mps2,
        "av_mps2": seat.av_mps2,
        "comfort_class": comfort_class(seat.av_mps2),
        "absorbed_power_w": seat.absorbed_power_w,
        "crest_factor": seat.crest_factor,
        "vdv_mps175": seat.vdv_mps175,
        "shock_peak_mps2": seat.shock_peak_mps2,
    }
    print(json.dumps(report, indent=2) if args.json else _table(report))
    return EXIT_OK


def _table(report: dict) -> str:
    crest_note = "(> 9: judge by VDV)" if report["crest_factor"] > CREST_FACTOR_LIMIT else ""
    rows = [
        ("weighted RMS x (Wd)", f"{report['awx_mps2']:.4f}", "m/s^2"),
        ("weighted RMS y (Wd)", f"{report['awy_mps2']:.4f}", "m/s^2"),
        ("weighted RMS z (Wk)", f"{report['awz_mps2']:.4f}", "m/s^2"),
        ("total value a_v (comfort, k = 1)", f"{report['av_mps2']:.4f}", "m/s^2"),
        ("absorbed power, vertical", f"{report['absorbed_power_w']:.4f}", "W"),
        ("crest factor z", f"{report['crest_factor']:.2f}", crest_note),
        ("vibration dose value z", f"{report['vdv_mps175']:.4f}", "m/s^1.75"),
        ("shock peak z (30 Hz low pass)", f"{report['shock_peak_mps2']:.4f}", "m/s^2"),
    ]
    head = (f"{report['file']}: {report['sample_rate_hz']:g} Hz, {report['duration_s']:g} s, "
            f"evaluated from {report['start_s']:g} s")
    width = max(len(name) for name, _, _ in rows)
    lines = [f"  {name:<{width}}  {value:>10}  {unit}".rstrip() for name, value, unit in rows]
    comfort = f"  comfort (ISO 2631-1 Annex C, upper-bound rule): {report['comfort_class']}"
    return "\n".join([head, *lines, comfort])


@dataclass
class _CsvTable:
    """The named columns of a CSV file as float arrays (shape (n,)), with what is needed to
    point at a cell: each data row's line number and fields."""

    path: str
    header: list[str]
    rows: list[tuple[int, list[str]]]
    columns: dict[str, np.ndarray]

    def where(self, name: str, row: int) -> tuple[int, int]:
        """Line and character column (1-based) of column ``name`` in data row ``row``."""
        line, fields = self.rows[row]
        return line, 1 + sum(len(f) + 1 for f in fields[:self.header.index(name)])


def _read_columns(path: str, names: list[str]) -> _CsvTable:
    """Read the named columns; raise InputError naming every bad column's first bad cell."""
    header, records = read_csv_rows(path, missing="cannot read the file: no such file")
    wanted = list(dict.fromkeys(names))
    missing = [name for name in wanted if name not in header]
    if missing:
        raise InputError([Problem(str(path), 1, 1, name, _missing_column_message(name, header))
                          for name in missing])
    rows = [(number, fields) for number, fields, _ in records]
    table = _CsvTable(str(path), header, rows, {})
    problems = []
    for name in wanted:
        index = header.index(name)
        values = np.empty(len(rows))
        limit = MAX_TIME_S if name == names[0] else MAX_ACCELERATION_MPS2
        for i, (_, fields) in enumerate(rows):
            problem = _parse_cell(fields, index, values, i, limit)
            if problem:
                problems.append(Problem(str(path), *table.where(name, i), name, problem))
                break
        table.columns[name] = values
    if problems:
        raise InputError(problems)
    if len(rows) < 2:
        raise InputError(Problem(str(path), 0, 0, names[0], "needs at least two data rows"))
    return table


def _parse_cell(fields: list[str], index: int, values: np.ndarray, i: int, limit: float) -> str:
    """Store ``float(fields[index])`` in ``values[i]``; return what is wrong (not a number, not
    finite, larger in magnitude than ``limit``), or ''."""
    if index >= len(fields):
        return f"the row has {len(fields)} fields, too few for this column"
    try:
        values[i] = float(fields[index])
    except ValueError:
        return f"not a number: {fields[index].strip()!r}"
    if math.isnan(values[i]):
        return "NaN sample"
    if math.isinf(values[i]):
        return "infinite sample"
    if abs(values[i]) > limit:
        return f"{fields[index].strip()} is beyond the +-{limit:g} this column may hold"
    return ""


def _missing_column_message(name: str, header: list[str]) -> str:
    close = difflib.get_close_matches(name, header, n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return f"no such column in the header (columns: {', '.join(header)}){hint}"


def _sample_rate(table: _CsvTable, time_col: str) -> float:
    time = table.columns[time_col]
    irregular = first_irregular_step(time)
    if irregular is not None:
        step = time[irregular] - time[irregular - 1]
        mean_step = (time[-1] - time[0]) / (len(time) - 1)
        raise InputError(Problem(table.path, *table.where(time_col, irregular), time_col,
                                 f"time is not uniformly sampled: step {step:g} s here, "
                                 f"mean step {mean_step:g} s"))
    fs = sample_rate_hz(time)
    try:
        check_sample_rate(fs)
    except ValueError as error:
        raise InputError(Problem(table.path, 0, 0, time_col, str(error))) from None
    return fs
