"""The report's part on an adaptive design (``adaptive.json`` of study.execution.adaptive_runs).

For a study folder with ``adaptive.json``: a table of the threshold at each level of the other
variable with its band and limiting response, beside the same threshold from a grid study of the
same kind and model version when the report holds one (its ``thresholds.json``); a figure of the
threshold curve with its band and every evaluated point numbered in the order chosen; and a table
of the points in that order with their batch, outcome and responses. Studies without
``adaptive.json`` get nothing here.
"""
from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np

from study.report.figures import Figure, axis_label, slug
from study.report.plotting import LEGEND_WIDTH_IN, legend_beside, new_figure, rc, svg_markup
from study.report.inputs import StudyData
from study.report.study_tables import shown_responses
from study.report.tables import Cell, Table, cell, label_of, quantity_column, short_of, text_column, variable_column

ADAPTIVE_JSON = "adaptive.json"
#: Levels shown when the other variable has none: every LEVEL_STEP-th value of the stored curve.
LEVEL_STEP = 5
#: The stored curve's fields per level besides the variable it runs along.
CURVE_FIELDS = ("threshold", "status", "low", "high", "response")
OUTCOME_MARKERS = {"completed": ("o", "tab:blue"), "not_passed": ("^", "tab:red"), "failed": ("x", "tab:gray")}


@dataclass
class Note:
    """A sentence of the section (rendered as the report's notes are)."""

    text: str
    kind = "note"


def adaptive_items(data: StudyData, studies: list[StudyData]) -> list:
    """The tables, figure and notes of ``data``'s adaptive design; [] when it has none."""
    path = data.directory / ADAPTIVE_JSON
    if not path.is_file():
        return []
    try:
        document = json.loads(path.read_text(encoding="utf-8"))
    except ValueError as exc:
        return [Note(f"{data.name}: {path} is not valid JSON ({exc}): no adaptive design shown.")]
    if "curve" not in document:
        return [order_table(data, document)]
    grid = grid_study(data, studies)
    items = [threshold_table(data, document, grid), curve_figure(data, document, grid), order_table(data, document)]
    if grid is None:
        items.insert(1, Note(f"{data.name}: no grid study of the same type and model version in this report: "
                             "no grid thresholds beside the adaptive ones."))
    return items


def grid_study(data: StudyData, studies: list[StudyData]) -> StudyData | None:
    """A study of the report of the same type and model version, not adaptive, with thresholds."""
    for other in studies:
        if (other is not data and other.study_type == data.study_type and other.thresholds
                and other.meta.get("model_version") == data.meta.get("model_version")
                and (other.meta.get("design") or {}).get("method") != "adaptive"):
            return other
    return None


def levels(document: dict, also: tuple[float, ...] = ()) -> list[dict]:
    """Rows ``{other: value, threshold, status, low, high, response}`` shown in the table: the
    design's levels, or every LEVEL_STEP-th level of the stored curve and those of its levels that
    are in ``also`` (a grid study's levels, so that each grid threshold has its adaptive row)."""
    if document.get("levels"):
        return document["levels"]
    curve = document["curve"]
    other = _other_variable(curve)
    return [{other: value, **{k: curve[k][i] for k in CURVE_FIELDS}}
            for i, value in enumerate(curve[other])
            if i % LEVEL_STEP == 0 or any(_same_level(value, level) for level in also)]


def threshold_table(data: StudyData, document: dict, grid: StudyData | None) -> Table:
    along = document["along"]
    other = _other_variable(document["curve"])
    grid_rows = _grid_thresholds(grid, other) if grid is not None else {}
    rows = levels(document, also=tuple(grid_rows))
    along_col = quantity_column(along)
    cols = [variable_column(data, other), quantity_column(f"threshold_{along}", "Threshold"),
            quantity_column(f"low_{along}", "Band low"), quantity_column(f"high_{along}", "Band high"),
            text_column("status", "Status"), text_column("limiting", "Limiting response")]
    if grid is not None:
        cols.append(quantity_column(f"grid_{along}", f"Grid study {grid.name}"))
    limits = ", ".join(f"{short_of(n)} {v:g}" for n, v in document.get("limits", {}).items())
    table = Table(f"adaptive-thresholds-{slug(data.name)}", "Adaptive thresholds",
                  f"Adaptive design: threshold {label_of(along).lower()}, {data.name}",
                  f"Lowest {label_of(along).lower()} at which a response reaches its limit ({limits}), from the "
                  f"adaptive design's Gaussian processes ({document.get('method', '')}); band: the same for the mean "
                  f"± {document.get('k_sigma', 2):g} posterior standard deviations; a dash: not reached in the range. "
                  f"{len(document.get('points', []))} runs, stopped by {document.get('stop_reason', '?')}."
                  f"{scatter_sentence(document)}",
                  cols, study=data.name)
    for row in rows:
        status = row.get("status") or ""
        cells = [cell(row[other], cols[0]), cell(row.get("threshold"), along_col), cell(row.get("low"), along_col),
                 cell(row.get("high"), along_col), cell(status.replace("_", " ") or None, cols[4]),
                 cell(short_of(row["response"]) if row.get("response") else None, cols[5])]
        if grid is not None:
            cells.append(cell(_nearest(grid_rows, row[other]), along_col))
        table.add_row(cells)
    return table


def scatter_sentence(document: dict) -> str:
    """`` Fitted scatter ...``: each response's fitted noise sd (``noise`` of adaptive.json), the
    scatter of one run about the model's mean: of ``ln y`` (about a relative scatter) or of ``y`` in
    the response's unit; near zero the model passes through every run. "" without ``noise``."""
    parts = []
    for response, noise in (document.get("noise") or {}).items():
        sd = noise.get("sd")
        if sd is None:
            continue
        parts.append(f"{short_of(response)} sd of ln y {sd:.2g} (about {100 * sd:.2g} %)" if noise.get("log")
                     else f"{short_of(response)} sd {sd:.3g} (in its unit)")
    if not parts:
        return ""
    return " Fitted scatter of one run about the mean (the noise term): " + "; ".join(parts) + "."


def order_table(data: StudyData, document: dict) -> Table:
    """Every evaluated point in the order chosen: order, batch, variables, outcome, and the responses: those
    the design located, then the study's others (on a road the driver's absorbed power too)."""
    points = document.get("points", [])
    names = [k for k in (points[0] if points else {}) if k not in ("order", "batch", "outcome", "run_key")]
    responses = list(document.get("limits", {}))
    responses += [r for r in shown_responses(data) if r not in responses]  # on a road, the absorbed power too
    cols = [quantity_column("order", "Order"), quantity_column("batch", "Batch"),
            *(variable_column(data, n) for n in names), text_column("outcome", "Outcome"),
            *(quantity_column(r, short_of(r)) for r in responses)]
    table = Table(f"adaptive-points-{slug(data.name)}", "Adaptive points",
                  f"Adaptive design: the runs in the order chosen, {data.name}",
                  "Batch 0 is the initial design; each later batch was chosen from the runs before it and run in "
                  "parallel. A not_passed run counts as beyond the limit, a failed run as no value.",
                  cols, study=data.name, collapsed=len(points) > 30)
    by_key = {run.run_key: run for run in data.train}
    for p in points:
        run = by_key.get(p.get("run_key"))
        values = run.values if run is not None else {}
        table.add_row([cell(int(p["order"]), cols[0]), cell(int(p["batch"]), cols[1]),
                       *(cell(p[n], c) for n, c in zip(names, cols[2:])),
                       Cell(p.get("outcome"), str(p.get("outcome")), css=f"run-{p.get('outcome')}"),
                       *(cell(values.get(r), c) for r, c in zip(responses, cols[3 + len(names):]))],
                      css="" if p.get("outcome") == "completed" else f"run-{p.get('outcome')}")
    return table


def curve_figure(data: StudyData, document: dict, grid: StudyData | None) -> Figure:
    """The threshold curve and band against the other variable, the points numbered in order."""
    curve, along = document["curve"], document["along"]
    other = _other_variable(curve)
    top = max(p[along] for p in document["points"]) if document.get("points") else None
    top = _range_top(data, along, top)
    x = np.array(curve[other], dtype=float)

    def series(name):
        return np.array([np.nan if v is None else v for v in curve[name]], dtype=float)

    key = f"figure-adaptive-{slug(data.name)}"
    title = f"Adaptive threshold curve, {data.name}"
    with rc(key):
        fig, ax = new_figure(4.2, right_in=LEGEND_WIDTH_IN, top_in=0.4)
        low, high = series("low"), series("high")
        high = np.where(np.isnan(high), top, high)
        ax.fill_between(x, np.where(np.isnan(low), top, low), high, color="tab:blue", alpha=0.2,
                        label="band (mean ± k·std)")
        ax.plot(x, series("threshold"), color="tab:blue", lw=1.8, label="threshold")
        for outcome, (marker, colour) in OUTCOME_MARKERS.items():
            pts = [p for p in document.get("points", []) if p.get("outcome") == outcome]
            if pts:
                ax.scatter([p[other] for p in pts], [p[along] for p in pts], marker=marker, color=colour, s=18,
                           label=f"run ({outcome.replace('_', ' ')})", zorder=3)
        for p in document.get("points", []):
            ax.annotate(str(p["order"]), (p[other], p[along]), fontsize=9, xytext=(2, 2), textcoords="offset points")
        if grid is not None:
            rows = _grid_thresholds(grid, other)
            ax.scatter(list(rows), [v if v is not None else np.nan for v in rows.values()], marker="s",
                       facecolors="none", edgecolors="black", s=30, label=f"grid study {grid.name}", zorder=4)
        ax.set_xlabel(axis_label(other, data=data))
        ax.set_ylabel(axis_label(along, data=data))
        ax.set_title(title, loc="left")
        legend_beside(ax)
        svg = svg_markup(fig, key, title)
    return Figure(key, title, "Threshold of the adaptive design's Gaussian processes (line), its band (shaded; "
                  "not reached in the range is drawn at the range top) and every run, numbered in the order chosen.",
                  svg, data.name)


def _other_variable(curve: dict) -> str:
    """The variable the stored curve runs along (its one key not in CURVE_FIELDS)."""
    return next(k for k in curve if k not in CURVE_FIELDS)


def _range_top(data: StudyData, along: str, fallback: float | None) -> float:
    var = next((v for v in data.meta.get("variables", []) if v.get("name") == along), None)
    return float(var["max"]) if var else float(fallback or 0.0)


def _grid_thresholds(grid: StudyData, other: str) -> dict[float, float | None]:
    """Threshold per level of ``other`` from a grid study's thresholds.json, in the adaptive
    convention (None: not reached in the range; the lowest speed: already reached)."""
    t = grid.thresholds or {}
    out = {}
    for row in t.get("rows", []):
        if not isinstance(row, dict) or row.get(other) is None:
            continue
        if t.get("kind") == "ride":
            speed, status = row.get("ride_limited_speed_kmh"), row.get("status")
        else:
            speed, status = row.get("speed_kmh"), row.get("status")
        if status == "above_studied_range":
            speed = None
        elif status == "below_studied_range":
            speed = _range_min(grid)
        out[float(row[other])] = speed
    return out


def _range_min(data: StudyData) -> float | None:
    var = next((v for v in data.meta.get("variables", []) if v.get("name") == "speed_kmh"), None)
    return var.get("min") if var else None


def _nearest(rows: dict[float, float | None], value: float) -> float | None:
    """The grid threshold at ``value`` when the grid has that level, else None."""
    return next((speed for level, speed in rows.items() if _same_level(level, value)), None)


def _same_level(a: float, b: float) -> bool:
    """Two values of a variable are one level when they agree to a relative 1e-6 (a level written
    out in JSON by two studies)."""
    return abs(a - b) <= 1e-6 * max(abs(a), abs(b), 1e-12)
