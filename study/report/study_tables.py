"""The paper's result tables built from one study folder: Tables 1, 6, 9, 10, 14-17 (their numbers
by kind of study in study.shared.study_kinds) and the test points (threshold speeds:
study.report.threshold_tables). Each builder returns a :class:`~study.report.tables.Table`, or
None when the folder lacks its data (the caller then says so in the report).
"""
from __future__ import annotations

from study.report.inputs import Run, StudyData
from study.report.tables import (
    GENERAL_FORMAT, Cell, Chart, Column, RunMarks, Table, cell, display_unit, label_of, metric_column, quantity_column,
    point_cell, point_column, short_of, text_column, unit_of, variable_column, variable_label,
)
from study.shared.responses import COMFORT_RESPONSE, COMPANION_RESPONSES, SHOCK
from study.surrogates.registry import SURROGATE_NAMES
from study.surrogates.registry import label as model_label, short_label as model_short_label

SPEED = "speed_kmh"

#: ISO 2631-1 Annex C comfort reactions as the standard states them (overlapping ranges), m/s^2.
COMFORT_SCALE = (
    (None, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, None, "extremely uncomfortable"),
)


def comfort_table() -> Table:
    """Table 1: the comfort scale of ISO 2631-1 and the non-overlapping classes used here."""
    from study.metrics.indices import COMFORT_CLASSES

    cols = [quantity_column("from_mps2", "Range from"), quantity_column("to_mps2", "Range to"),
            text_column("reaction", "Reaction"), quantity_column("class_from_mps2", "Class used from"),
            quantity_column("class_to_mps2", "Class used to")]
    table = Table("table-1", "Table 1", "Table 1. Comfort reactions to vibration (ISO 2631-1 Annex C)",
                  "Total weighted RMS acceleration a_v and the likely reaction. The standard's ranges "
                  "overlap; classifying a value needs a rule. This workbench uses the upper-bound rule: "
                  "each class ends at the upper bound of its range in the standard, and a value on a bound "
                  "belongs to the higher class. — marks an open end.", cols)
    uppers = [upper for upper, _ in COMFORT_CLASSES]
    assigned = {label: (low, None if upper == float("inf") else upper)
                for (upper, label), low in zip(COMFORT_CLASSES, [None, *uppers[:-1]])}
    for low, high, reaction in COMFORT_SCALE:
        a_low, a_high = assigned.get(reaction, (None, None))
        table.add_row([cell(low, cols[0]), cell(high, cols[1]), cell(reaction, cols[2]),
                       cell(a_low, cols[3]), cell(a_high, cols[4])])
    return table


def points_table(data: StudyData, runs: list[Run], test: bool = False) -> Table:
    """Table 6 (road training samples), or the training or test points of another study:
    one row per point with the design variables, the responses, the comfort class and the outcome."""
    from study.metrics.indices import comfort_class

    paper = data.kind.paper
    number = paper.points_table if paper and not test else None
    responses = shown_responses(data)
    names = [*data.variables, *responses]
    cols = [point_column(), *(variable_column(data, n) for n in names)]
    comfort = COMFORT_RESPONSE in data.responses
    if comfort:
        cols.append(text_column("driver_comfort", "Driver comfort (Table 1)"))
    cols.append(text_column("outcome", "Outcome"))
    which = "test points" if test else "training points"
    kind = data.kind.label
    if number:
        key, sheet = f"table-{number}", f"Table {number}"
        title = f"Table {number}. Ride indices of the {kind} study {data.name} at the {len(runs)} training samples"
    else:
        key, sheet = ("test-points", "Test points") if test else ("training-points", "Training points")
        title = f"{which.capitalize()} of the {kind + ' ' if kind else ''}study {data.name} ({len(runs)})"
    companions = [r for r in responses if r not in data.responses]
    caption = (f"One row per {which[:-1]}, in design order: the design variables and the responses "
               f"({', '.join(short_of(r) for r in data.responses) or 'none'}) from "
               f"{'test.csv' if test else 'table.csv'}"
               + (f", and beside them {', '.join(f'{short_of(r)}, the {label_of(r).lower()} [{unit_of(r)}]' for r in companions)}"
                  " (the NRMM ride criterion, limit 6 W)" if companions else "") + ".")
    table = Table(key, sheet, title, caption, cols, study=data.name)
    marks = RunMarks(table)
    for run in runs:
        mark, css = marks.of(run)
        cells = [point_cell(run, mark=mark, css=css, comment=run.reason)]
        cells += [cell(run.values.get(n), cols[i + 1]) for i, n in enumerate(names)]
        if comfort:
            av = run.values.get(COMFORT_RESPONSE)
            cells.append(cell(comfort_class(av) if av is not None else None, cols[-2]))
        cells.append(cell(run.outcome, cols[-1], css=css))
        table.add_row(cells, css)
    return table


def shown_responses(data: StudyData) -> list[str]:
    """The responses a table of a study's runs shows: the study's, and on a road the companions
    (the driver's absorbed power) that table.csv has."""
    shown = list(data.responses)
    if data.kind.ride:
        shown += [r for r in COMPANION_RESPONSES if r in data.columns and r not in shown]
    return shown


def grid_table(data: StudyData) -> tuple[Table | None, str]:
    """The y5 grid of an obstacle study, rows = obstacle sizes, columns = speeds: the paper's Table 9
    (trench) or 10 (wall), unnumbered for another obstacle.

    Returns (table, "") or (None, why not)."""
    kind = data.kind
    number = kind.paper.grid_table if kind.paper else None
    sizes = [v for v in data.variables if v != SPEED]
    if not kind.crossing:
        return None, "only obstacle studies have a speed x size grid"
    if SPEED not in data.variables or len(sizes) != 1:
        return None, f"the grid needs the variables {SPEED} and one obstacle size, not {data.variables}"
    if SHOCK not in data.columns:
        return None, f"table.csv has no {SHOCK} column"
    size = sizes[0]
    cells: dict[tuple[float, float], Run] = {}
    for run in data.train:
        s, v = run.values.get(size), run.values.get(SPEED)
        if s is not None and v is not None:
            cells.setdefault((_level(s), _level(v)), run)
    size_levels = sorted({s for s, _ in cells})
    speed_levels = sorted({v for _, v in cells})
    value_col = quantity_column(SHOCK)
    cols = [variable_column(data, size)] + [Column(f"{v:.12g}", format(v, ".1f"), "", value_col.fmt,
                                              value_col.excel_format, level=v) for v in speed_levels]
    obstacle = kind.size_label
    key, sheet, numbered = (f"table-{number}", f"Table {number}", f"Table {number}. ") if number else (
        "shock-grid", "y5 grid", "")
    table = Table(key, sheet,
                  f"{numbered}Peak vertical driver-seat acceleration y5 [m/s²] crossing the "
                  f"{kind.obstacle}: {len(size_levels)} {obstacle}s x {len(speed_levels)} speeds "
                  f"(study {data.name})",
                  f"Largest positive peak of the 30 Hz low-passed vertical acceleration at the driver's "
                  f"seat, full factorial design; rows: {variable_label(data, size).lower()} "
                  f"[{cols[0].unit}], columns: speed [km/h]. — : no value.",
                  cols, group_header="Speed [km/h]", study=data.name,
                  chart=Chart(f"y5 vs speed per {obstacle}", "Speed [km/h]", "y5 [m/s²]", None,
                              list(range(1, len(cols)))))
    marks = RunMarks(table)
    for s in size_levels:
        row = [cell(s, cols[0])]
        for v in speed_levels:
            run = cells.get((s, v))
            if run is None:
                row.append(Cell(None, "—", css="no-run", comment="no run at this point"))
                continue
            where = f" ({variable_label(data, size).lower()} {s:.3g} {cols[0].unit}, speed {v:.1f} km/h)"
            mark, css = marks.of(run, where)
            row.append(cell(run.values.get(SHOCK), value_col, mark=mark, css=css, comment=run.reason))
        table.add_row(row)
    return table, ""


def accuracy_tables(data: StudyData) -> list[Table]:
    """Tables 14 and 15 (road: R^2, relative RMSE per y1..y4), 16 (trench), 17 (wall), or an
    unnumbered accuracy table; then the cross-validation table. Empty without fit.json."""
    if not data.fit:
        return []
    responses = [r for r in data.fit.get("responses", {}) if isinstance(data.fit["responses"][r], dict)]
    formula = rel_rmse_formula(data)
    n_test = len(data.test)
    where = f"on the {n_test} test points (test.csv)" if n_test else "on the test points"
    tables = []
    numbers = data.kind.paper.accuracy_tables if data.kind.paper else ()
    if len(numbers) == 2:  # one table per measure (the paper's road study)
        for number, metric, what in zip(numbers, ("r2", "rel_rmse"), ("R²", "relative RMSE")):
            caption = f"{what} of each surrogate {where}, per response."
            if metric == "rel_rmse":
                caption += f" Relative RMSE = {formula}."
            tables.append(_by_model_table(data, f"table-{number}", f"Table {number}",
                                          f"Table {number}. {what} of the surrogates, {data.name}",
                                          caption, [(r, metric, short_of(r)) for r in responses]))
    else:
        number = numbers[0] if numbers else None
        key, sheet = (f"table-{number}", f"Table {number}") if number else ("surrogate-accuracy", "Surrogate accuracy")
        title = f"{'Table ' + number + '. ' if number else ''}R² and relative RMSE of the surrogates, {data.name}"
        specs = [(r, m, f"{short_of(r)} {w}") for r in responses for m, w in (("r2", "R²"), ("rel_rmse", "rel. RMSE"))]
        tables.append(_by_model_table(data, key, sheet, title,
                                      f"R² and relative RMSE {where}. Relative RMSE = {formula}.", specs))
    tables.append(cross_validation_table(data, responses, formula))
    return tables


#: Coefficients of the quadratic response surface of two variables (1, x1, x2, x1², x1 x2, x2²).
PRSM_COEFFICIENTS = 6


def accuracy_notes(data: StudyData) -> list[str]:
    """Plain warnings about how far the accuracy numbers can be trusted: few test points, a response
    surface with hardly more points than coefficients, negative Q² or R²."""
    if not data.fit:
        return []
    from study.report.fidelity import MIN_TEST_POINTS

    notes = []
    n_test = sum(r.completed for r in data.test)
    if n_test < MIN_TEST_POINTS:
        notes.append(f"{data.name}: R² and relative RMSE are taken on {n_test} test point{'s' if n_test != 1 else ''}: "
                     "a single point moves them a lot, and with fewer than three R² is hardly defined. Read them "
                     f"as a check that the chain works, not as the surrogates' accuracy (the paper used 10-15).")
    n_train = sum(r.completed for r in data.train)
    inputs = len(data.fit.get("inputs") or data.variables)
    if inputs == 2 and n_train <= 2 * PRSM_COEFFICIENTS:
        spare = n_train - PRSM_COEFFICIENTS
        freedom = "under-determined" if spare < 0 else f"{spare} residual degrees of freedom"
        notes.append(f"{data.name}: the quadratic response surface (PRSM) fits {PRSM_COEFFICIENTS} coefficients to "
                     f"{n_train} completed training points ({freedom}); "
                     f"leaving one point out leaves {n_train - 1}, so its leave-one-out Q² says little.")
    bad = []
    for resp, entry in (data.fit.get("responses") or {}).items():
        if not isinstance(entry, dict):
            continue
        for model in _models(data):
            metrics = entry.get(model) or {}
            for key, name in (("q2_loo", "Q² leave-one-out"), ("q2_kfold", "Q² k-fold"), ("r2", "test R²")):
                value = metrics.get(key)
                if isinstance(value, (int, float)) and value < 0:
                    bad.append(f"{model_short_label(model)} {short_of(resp)} {name} {value:.3g}")
    if bad:
        notes.append(f"{data.name}: negative accuracy measures ({'; '.join(bad)}): those models predict the points "
                     "they did not see worse than the points' mean would. Their threshold speeds are shown for "
                     "comparison only.")
    return notes


def rel_rmse_formula(data: StudyData) -> str:
    """The relative-RMSE formula as printed: fit.json's, else the study file's named choice."""
    recorded = (data.fit or {}).get("rel_rmse_formula")
    if isinstance(recorded, dict) and recorded.get("text"):
        return f"{recorded['text']} ({recorded.get('name', 'unnamed')})"
    report = data.meta.get("report")
    name = recorded if isinstance(recorded, str) else (report.get("rel_rmse") if isinstance(report, dict) else None)
    if name:
        from study.surrogates.validation import REL_RMSE_FORMULAS

        return f"{REL_RMSE_FORMULAS.get(name, 'formula not known')} ({name})"
    return "formula not recorded in fit.json"


def _by_model_table(data: StudyData, key: str, sheet: str, title: str, caption: str,
                    specs: list[tuple[str, str, str]]) -> Table:
    """Rows = surrogates, one column per (response, metric, header) in ``specs``."""
    fit = data.fit["responses"]
    models = _models(data)
    cols = [text_column("surrogate", "Surrogate")] + [metric_column(f"{r}_{m}", h) for r, m, h in specs]
    table = Table(key, sheet, title, caption, cols, study=data.name)
    for model in models:
        row = [cell(model_label(model), cols[0])]
        for (resp, metric, _), col in zip(specs, cols[1:]):
            entry = fit[resp]
            value = (entry.get(model) or {}).get(metric)
            css = "best" if entry.get("best") == model else ""
            mark = "*" if entry.get("best_by_test") == model else ""
            row.append(cell(value, col, css=css, mark=mark))
        table.add_row(row)
    criteria = sorted({str(e.get("criterion")) for e in fit.values() if isinstance(e, dict) and e.get("criterion")})
    by = f" ({', '.join(criteria)})" if criteria else ""
    table.footnotes += [("bold", f"the surrogate selected by cross-validation{by} (fit.json 'best')"),
                        ("*", "the lowest RMSE on the test points (fit.json 'best_by_test')"),
                        ("—", "not computed")]
    return table


def cross_validation_table(data: StudyData, responses: list[str], formula: str) -> Table:
    """Every accuracy measure of every surrogate: test R^2, RMSE and relative RMSE, Q^2 (LOO, k-fold)."""
    rmse = Column("rmse", "RMSE (test)", "", GENERAL_FORMAT[0], GENERAL_FORMAT[1])
    cols = [text_column("response", "Response"), text_column("surrogate", "Surrogate"),
            metric_column("r2", "R² (test)"), rmse, text_column("rmse_unit", "RMSE unit"),
            metric_column("rel_rmse", "Relative RMSE (test)"), metric_column("q2_loo", "Q² leave-one-out"),
            metric_column("q2_kfold", "Q² k-fold"), text_column("selected", "Selected")]
    table = Table("surrogate-validation", "Surrogate validation",
                  f"Accuracy of every surrogate, {data.name}",
                  "Held-out measures on the test points and cross-validated Q² on the training points. "
                  "Interpolating models (Kriging, an RBF network with a centre per point) have no training "
                  "error, so only these numbers compare the models. RMSE in the unit the report shows the response in "
                  f"(y3 in mm; fit.json holds it in the unit of the response's name). Relative RMSE = {formula}.",
                  cols, study=data.name)
    for resp in responses:
        entry = data.fit["responses"][resp]
        factor, unit = display_unit(resp)
        for model in _models(data):
            m = entry.get(model) or {}
            flags = [w for w, k in (("cross-validation", "best"), ("test", "best_by_test")) if entry.get(k) == model]
            css = "best" if entry.get("best") == model else ""
            error = m.get("rmse")
            table.add_row([cell(short_of(resp), cols[0]), cell(model_label(model), cols[1]), cell(m.get("r2"), cols[2], css=css),
                           cell(error * factor if isinstance(error, (int, float)) else None, rmse, css=css),
                           cell(unit or "—", cols[4]),
                           *(cell(m.get(k), c, css=css) for k, c in zip(("rel_rmse", "q2_loo", "q2_kfold"), cols[5:8])),
                           cell(", ".join(flags), cols[8])])
    return table


def _models(data: StudyData) -> list[str]:
    """Surrogate names present in fit.json, in the study's order (prsm, kriging, rbfnn)."""
    order = list(data.meta.get("surrogates") or SURROGATE_NAMES)
    found = {m for entry in data.fit["responses"].values() if isinstance(entry, dict)
             for m, metrics in entry.items() if m in SURROGATE_NAMES or (isinstance(metrics, dict) and "r2" in metrics)}
    return [m for m in order if m in found] + sorted(found - set(order))


def _level(value: float) -> float:
    """A design level rounded so that equal levels compare equal."""
    return float(f"{value:.9g}")
