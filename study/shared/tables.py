"""The one reader of CSV tables (a header row, then data rows), with file:line:col problems.

- :func:`read_csv_rows`: the header and the data rows with their line numbers, for every CSV the
  workbench reads (study tables, measured accelerations, a metrics input); a missing file, a file
  that is not UTF-8 text, NUL bytes or no header row is an InputError naming the file;
- :func:`read_table`: named columns of a study table as floats, rows whose ``outcome`` is not
  ``completed`` left out (``run-study fit``, the pipeline's fit);
- :func:`read_timeseries`: a run's ``timeseries.csv`` (written by :class:`study.run.results.RunResult`).
"""
from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from study.shared.errors import InputError, Problem

COMPLETED = "completed"
#: Largest magnitude of a table value [in its unit]: the surrogates square and multiply the inputs
#: and outputs (response surface terms, Kriging distances), and 1e300 squared is infinite.
MAX_ABS_VALUE = 1e12


def read_csv_rows(path, missing: str = "file not found") -> tuple[list[str], list[tuple[int, list[str], str]]]:
    """The header cells (stripped) and the non-blank data rows of a CSV file: (line number, cells,
    the line's text) each, line numbers 1-based. ``missing`` is the message for a missing file.

    Raises InputError naming the file: missing, unreadable, not UTF-8 text, NUL bytes, no header row.
    """
    file, name = Path(path), str(path)
    if not file.is_file():
        raise InputError(Problem(name, 0, 0, "", missing))
    try:
        text = file.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(Problem(name, 0, 0, "", f"not a UTF-8 text (CSV) file ({exc.reason})")) from None
    except OSError as exc:
        raise InputError(Problem(name, 0, 0, "", f"cannot read the file: {exc.strerror or exc}")) from None
    if "\x00" in text:
        raise InputError(Problem(name, 0, 0, "", "not a text (CSV) file: it holds NUL bytes"))
    lines = text.splitlines()
    reader = csv.reader(io.StringIO(text, newline=""))
    records = [(reader.line_num, row) for row in reader]
    records = [(n, row) for n, row in records if any(c.strip() for c in row)]
    if not records:
        raise InputError(Problem(name, 1, 0, "", "empty file: a header row is needed"))
    if records[0][0] != 1:
        raise InputError(Problem(name, 1, 0, "", "the first line must be the header row (it is blank)"))
    header = [h.strip() for h in records[0][1]]
    return header, [(n, row, lines[n - 1] if n - 1 < len(lines) else "") for n, row in records[1:]]


def read_table(path: str, columns: list[str], keep_failed: bool = False) -> tuple[np.ndarray, int]:
    """Read ``columns`` of a CSV file as floats ``(n_rows, len(columns))``, leaving out rows whose
    ``outcome`` is not ``completed`` (unless ``keep_failed``); returns the array and how many were
    left out. Missing file or column, a non-number, an empty cell or NaN raise ``InputError``."""
    header, records = read_csv_rows(path)
    for name in columns:
        if name not in header:
            raise InputError(Problem(path, 1, 0, name, f"column missing; the header has {header}"))
    positions = [header.index(name) for name in columns]
    outcome_at = header.index("outcome") if "outcome" in header and not keep_failed else None
    rows, excluded = [], 0
    for line_number, cells, line in records:
        if outcome_at is not None and _cell(cells, outcome_at).strip() != COMPLETED:
            excluded += 1
            continue
        rows.append([_number(path, line_number, line, cells, at, name) for at, name in zip(positions, columns)])
    return np.array(rows, dtype=float).reshape(len(rows), len(columns)), excluded


def read_timeseries(path) -> dict[str, np.ndarray]:
    """The channels of a run's ``timeseries.csv``: name -> values (n,). Raises OSError or ValueError
    (a row of another width than the header)."""
    with open(path, encoding="utf-8") as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.size and data.shape[1] != len(names):
        raise ValueError(f"{path}: {data.shape[1]} columns, the header has {len(names)}")
    return {n: data[:, i].copy() for i, n in enumerate(names)}


def _cell(cells: list[str], at: int) -> str:
    return cells[at] if at < len(cells) else ""


def _number(path: str, line_number: int, line: str, cells: list[str], at: int, name: str) -> float:
    text = _cell(cells, at).strip()
    try:
        value = float(text)
    except ValueError:
        value = None
    if value is None or not math.isfinite(value):
        what = "empty cell" if not text else f"not a finite number: {text[:40]!r}"
        raise InputError(Problem(path, line_number, _char_column(line, cells, at), name, what))
    if abs(value) > MAX_ABS_VALUE:
        raise InputError(Problem(path, line_number, _char_column(line, cells, at), name,
                                 f"{text} is beyond the +-{MAX_ABS_VALUE:g} a surrogate can fit (rescale the column)"))
    return value


def _char_column(line: str, cells: list[str], at: int) -> int:
    """1-based character column of cell ``at`` in an unquoted line; 0 (unknown) if quoted."""
    if '"' in line:
        return 0
    return 1 + sum(len(c) + 1 for c in cells[:at])
