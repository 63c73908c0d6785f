"""The report's tables as plain data, rendered alike to HTML, Excel and CSV.

A :class:`Table` has columns (label, unit, number format) and rows of :class:`Cell` (the value
written to Excel and CSV, the text shown in HTML, a footnote mark and a CSS class). A run whose
outcome is not ``completed`` is marked wherever it appears: its row or cell gets the class
``run-failed`` or ``run-not_passed`` and a footnote mark whose footnote gives the reason.

Quantity names carry their unit (``speed_kmh``, ``y5_shock_peak_mps2``); :func:`quantity_column`
turns one into a column with a label, unit and formats.
"""
from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from study.report.inputs import Run, StudyData
from study.shared.responses import RESPONSES

MISSING_TEXT = "—"

#: Labels of the quantities the workbench knows (the responses' from study.shared.responses); others get
#: their name without the unit suffix.
LABELS = {
    "speed_kmh": "Speed",
    "gd_n0_m3": "Roughness Gd(n0)",
    "width_m": "Trench width",
    "height_m": "Wall height",
    **{r.name: r.label for r in RESPONSES},
    "wall_time_s": "Wall time",
}
SHORT_LABELS = {r.name: r.short for r in RESPONSES}
#: Unit suffixes of quantity names, longest first, with the unit as printed.
UNIT_SUFFIXES = (
    ("_mps175", "m/s^1.75"), ("_mps2", "m/s²"), ("_kmh", "km/h"), ("_mps", "m/s"), ("_m3", "m³"),
    ("_hz", "Hz"), ("_kg", "kg"), ("_deg", "°"), ("_rad", "rad"), ("_nm", "N m"), ("_pa", "Pa"),
    ("_w", "W"), ("_s", "s"), ("_n", "N"), ("_m", "m"),
)
#: Quantities shown in another unit than their name's (the responses' ``shown_in``, study.shared.responses):
#: name -> (factor, unit, key of the shown column, the name with the shown unit for suffix). The
#: suspension travel y3 (metres in the tables of runs) reads best in millimetres.
DISPLAY_UNITS = {r.name: (*r.shown_in, f"{r.name.rsplit('_', 1)[0]}_{r.shown_in[1]}") for r in RESPONSES if r.shown_in}
#: Python format spec and Excel number format per unit.
FORMATS = {
    "km/h": (".1f", "0.0"), "mm": (".1f", "0.0"), "kg": (",.0f", "#,##0"), "°": (".1f", "0.0"),
    "m³": (".3e", "0.000E+00"), "m/s²": (".3f", "0.000"), "m": (".3f", "0.000"),
    "W": (".2f", "0.00"), "s": (".1f", "0.0"), "Hz": (".2f", "0.00"), "%": (".1f", "0.0"),
}
GENERAL_FORMAT = (".4g", "General")
METRIC_FORMAT = (".4f", "0.0000")
OUTCOME_NOTES = {"failed": "failed", "not_passed": "did not pass the obstacle"}


@dataclass
class Column:
    """One column: ``key`` (CSV header), ``label`` and ``unit`` (printed header), formats; in a
    grid, ``level`` is the exact value of the second variable the column holds; ``scale``
    multiplies every value put in the column (a quantity shown in another unit, e.g. m -> mm)."""

    key: str
    label: str
    unit: str = ""
    fmt: str = GENERAL_FORMAT[0]
    excel_format: str = GENERAL_FORMAT[1]
    html: bool = True
    level: float | None = None
    scale: float = 1.0

    @property
    def header(self) -> str:
        """Printed header with the unit in brackets."""
        return f"{self.label} [{self.unit}]" if self.unit else self.label


@dataclass
class Cell:
    """One cell: ``value`` for Excel and CSV, ``text`` for HTML, an optional footnote ``mark``,
    CSS class and Excel comment."""

    value: Any
    text: str
    mark: str = ""
    css: str = ""
    comment: str = ""


@dataclass
class Chart:
    """A native Excel chart of a table: x from column ``x_column`` (None: from the header of a
    grid, one series per row), y from ``y_columns``."""

    title: str
    x_title: str
    y_title: str
    x_column: int | None
    y_columns: list[int]
    x_log: bool = False


@dataclass
class Table:
    """A report table. ``key`` is the HTML id and CSV name, ``sheet`` the Excel sheet name.

    A grid (``group_header`` set) has row labels in column 0 and one value column per level of
    the second variable; the group header spans the value columns. ``collapsed`` tables (long
    listings) start folded in HTML. ``warnings`` (a smoke test's) go with the table wherever it is
    written on its own: its Excel sheet and its CSV.
    """

    key: str
    sheet: str
    title: str
    caption: str
    columns: list[Column]
    rows: list[list[Cell]] = field(default_factory=list)
    row_css: list[str] = field(default_factory=list)
    footnotes: list[tuple[str, str]] = field(default_factory=list)
    group_header: str = ""
    chart: Chart | None = None
    study: str = ""
    collapsed: bool = False
    warnings: list[str] = field(default_factory=list)

    kind = "table"

    def add_row(self, cells: list[Cell], css: str = "") -> None:
        """Append a row (one cell per column)."""
        if len(cells) != len(self.columns):
            raise ValueError(f"{self.key}: row of {len(cells)} cells, {len(self.columns)} columns")
        self.rows.append(cells)
        self.row_css.append(css)

    @property
    def html_columns(self) -> list[int]:
        """Indices of the columns shown in HTML."""
        return [i for i, c in enumerate(self.columns) if c.html]


def unit_of(name: str) -> str:
    """The unit a quantity name ends with (``speed_kmh`` -> ``km/h``), "" when none."""
    return next((unit for suffix, unit in UNIT_SUFFIXES if name.endswith(suffix)), "")


def label_of(name: str) -> str:
    """Printed label of a quantity (without unit)."""
    if name in LABELS:
        return LABELS[name]
    suffix = next((s for s, _ in UNIT_SUFFIXES if name.endswith(s)), "")
    return (name[: -len(suffix)] if suffix else name).replace("_", " ")


def variable_label(data: StudyData, name: str) -> str:
    """Printed label of a quantity of a study: the obstacle size as its kind names it (``height_m`` of
    a half-round study: ``Half-round height``), any other quantity as :func:`label_of`."""
    kind = data.kind
    return kind.size_label.capitalize() if kind.size_label and name == kind.size else label_of(name)


def variable_column(data: StudyData, name: str) -> Column:
    """A column for a quantity of a study, labelled by :func:`variable_label`."""
    return quantity_column(name, variable_label(data, name))


def short_of(name: str) -> str:
    """Short label of a response (``y1``), else its label."""
    return SHORT_LABELS.get(name, label_of(name))


def display_unit(name: str) -> tuple[float, str]:
    """(factor, unit) in which a quantity is shown: ``y3_travel_rms_m`` -> (1000, "mm"), else (1, its unit)."""
    factor, unit, _ = DISPLAY_UNITS.get(name, (1.0, unit_of(name), name))
    return factor, unit


def quantity_column(name: str, label: str | None = None) -> Column:
    """A column for a quantity name, with unit and formats from its suffix (or its display unit)."""
    factor, unit, key = DISPLAY_UNITS.get(name, (1.0, unit_of(name), name))
    fmt, excel = FORMATS.get(unit, GENERAL_FORMAT)
    return Column(key, label or label_of(name), unit, fmt, excel, scale=factor)


def point_column() -> Column:
    """The column of a run's point number (a whole number in Excel and CSV)."""
    return Column("point", "Point", "", "", "0")


def point_cell(run: Run, **kw) -> Cell:
    """A run's point: its number as a whole number (its text when it is not one)."""
    return Cell(int(run.point) if run.point.isdigit() else run.point, run.point, **kw)


def text_column(key: str, label: str, html: bool = True) -> Column:
    """A column of text."""
    return Column(key, label, "", "", "@", html)


def metric_column(key: str, label: str) -> Column:
    """A column of a dimensionless accuracy measure (R^2, relative RMSE, Q^2)."""
    return Column(key, label, "", *METRIC_FORMAT)


def cell(value: Any, column: Column, **kw) -> Cell:
    """A cell of ``value`` formatted for ``column``; None shows as a dash."""
    if value is None:
        return Cell(None, MISSING_TEXT, **kw)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        value = value * column.scale if column.scale != 1.0 else value
        if column.fmt:
            return Cell(value, format(value, column.fmt), **kw)
    return Cell(value, str(value), **kw)


class RunMarks:
    """Footnote marks for the runs of one table that did not complete: a, b, c, ..."""

    def __init__(self, table: Table):
        self.table = table
        self._by_run: dict[int, str] = {}

    def of(self, run: Run, where: str = "") -> tuple[str, str]:
        """(mark, CSS class) of ``run``: ("", "") when it completed; adds its footnote once."""
        if run.completed:
            return "", ""
        if id(run) not in self._by_run:
            mark = footnote_mark(len(self.table.footnotes))
            self._by_run[id(run)] = mark
            what = OUTCOME_NOTES.get(run.outcome, run.outcome)
            reason = f": {run.reason}" if run.reason else " (no reason recorded)"
            self.table.footnotes.append((mark, f"point {run.point}{where} {what}{reason}"))
        return self._by_run[id(run)], f"run-{run.outcome}"


def footnote_mark(index: int) -> str:
    """Mark number ``index`` (0-based): a..z, then aa, ab, ..."""
    letters = "abcdefghijklmnopqrstuvwxyz"
    return letters[index] if index < 26 else footnote_mark(index // 26 - 1) + letters[index % 26]


def write_csv(table: Table, path: Path) -> Path:
    """Write ``table`` as CSV: column keys, raw values, then each footnote as a ``# `` line."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow([c.key for c in table.columns])
        for row in table.rows:
            writer.writerow(["" if c.value is None else c.value for c in row])
        for mark, text in table.footnotes:
            f.write(f"# {mark}: {text}\n")
        for text in table.warnings:
            f.write(f"# warning: {text}\n")
    return path
