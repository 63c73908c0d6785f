"""Threshold-speed tables: the selected surrogate's speeds with their bands and range status, and
every surrogate's speeds side by side (thresholds.json ``rows`` and ``by_model``).

A speed cell always holds a number when one is known: within the range the crossing, above it the
top of the studied range (shown "≥ 40.0"), below it the lowest studied speed (shown "< 15.0"); its
status column says which. The band (low, high) has its own columns in CSV and Excel and is shown
in brackets in HTML.
"""
from __future__ import annotations

from study.report.inputs import StudyData
from study.report.roughness import class_label
from study.report.tables import (
    Cell, Chart, Column, Table, cell, display_unit, label_of, quantity_column, short_of, text_column, variable_column,
    variable_label,
)
from study.shared.responses import SHOCK
from study.surrogates.registry import label as model_label, short_label as model_short_label

SPEED = "speed_kmh"
WITHIN, ABOVE, BELOW = "within_range", "above_studied_range", "below_studied_range"
RIDE_LIMITED = "ride-limited"


def threshold_table(data: StudyData) -> Table | None:
    """Threshold speeds of the selected surrogates: per roughness each index and the ride-limited
    speed (road), or per obstacle size the rated speed (an obstacle study). None without thresholds.json."""
    t = data.thresholds
    if not t:
        return None
    return _ride_table(data, t) if t.get("kind") == "ride" else _obstacle_table(data, t)


def speed_range(data: StudyData) -> tuple[float | None, float | None]:
    """(min, max) of the studied speed [km/h] from study.json, None where unknown."""
    var = next((v for v in data.meta.get("variables") or [] if v.get("name") == SPEED), {})
    return var.get("min"), var.get("max")


def ride_limits(data: StudyData) -> dict[str, float]:
    """The limit of each index and companion: study.json ``thresholds``, else the ``limit``
    thresholds.json records."""
    recorded = {name: entry["limit"] for r in (data.thresholds or {}).get("rows", []) if isinstance(r, dict)
                for group in ("limits", "companions") for name, entry in (r.get(group) or {}).items()
                if isinstance(entry, dict) and isinstance(entry.get("limit"), (int, float))}
    return {**recorded, **(data.meta.get("thresholds") or {})}


def companions_of(rows: list[dict]) -> list[str]:
    """The companion responses (the 6 W absorbed power) that thresholds.json rows have speeds of."""
    return list(dict.fromkeys(k for r in rows if isinstance(r, dict) for k in (r.get("companions") or {})))


def companion_entries(rows: list[dict], name: str) -> list[dict]:
    """The threshold entry of companion ``name`` in each row ({} where a row has none)."""
    return [((r.get("companions") or {}).get(name) or {}) if isinstance(r, dict) else {} for r in rows]


def limit_text(name: str, limit: float) -> str:
    """A limit in the unit its quantity is shown in: ``y3 120 mm``."""
    factor, unit = display_unit(name)
    return f"{short_of(name)} {limit * factor:g} {unit}".rstrip()


def ride_status(row: dict) -> str:
    """The ride-limited speed's status of a thresholds.json row (recorded, else inferred)."""
    if row.get("status"):
        return row["status"]
    if row.get("ride_limited_speed_kmh") is None:
        return BELOW
    return WITHIN if row.get("limiting_index") else ABOVE


def ride_entry(row: dict) -> dict:
    """A thresholds.json road row's ride-limited speed as a threshold entry."""
    return {"speed_kmh": row.get("ride_limited_speed_kmh"), "status": ride_status(row),
            "speed_low_kmh": row.get("speed_low_kmh"), "speed_high_kmh": row.get("speed_high_kmh")}


def speed_value(entry: dict, smin: float | None) -> float | None:
    """The number a threshold entry stands for: its crossing, the range top (above) or the lowest
    studied speed (below)."""
    status = entry.get("status") or (WITHIN if entry.get("speed_kmh") is not None else "")
    return smin if status == BELOW else entry.get("speed_kmh")


def speed_text(entry: dict, smin: float | None, band: bool = True) -> str:
    """How a threshold entry reads: ``33.0 (31.2–34.6)``, ``≥ 40.0``, ``< 15.0`` or a dash."""
    status = entry.get("status") or (WITHIN if entry.get("speed_kmh") is not None else "")
    speed = speed_value(entry, smin)
    if speed is None:
        return {ABOVE: "above range", BELOW: "below range"}.get(status, "—")
    if status == ABOVE:
        return f"≥ {speed:.1f}"
    if status == BELOW:
        return f"< {speed:.1f}"
    low, high = entry.get("speed_low_kmh"), entry.get("speed_high_kmh")
    return f"{speed:.1f}" + (f" ({low:.1f}–{high:.1f})" if band and low is not None and high is not None else "")


def speed_cells(entry: dict, smin: float | None, band: bool = True) -> list[Cell]:
    """Cells of one threshold entry: speed (value and text), status, band low, band high."""
    status = entry.get("status") or (WITHIN if entry.get("speed_kmh") is not None else "")
    value = speed_value(entry, smin)
    css, comment = "", ""
    if status == ABOVE:
        css, comment = "out-of-range", "limit not reached in the studied speed range (value: the range top)"
    elif status == BELOW:
        css, comment = "out-of-range", "limit already exceeded at the lowest studied speed (value: that speed)"
    low, high = entry.get("speed_low_kmh"), entry.get("speed_high_kmh")
    return [Cell(value, speed_text(entry, smin, band), css=css, comment=comment),
            Cell(status.replace("_", " ") or None, status.replace("_", " ") or "—"),
            Cell(low, "—" if low is None else f"{low:.1f}"), Cell(high, "—" if high is None else f"{high:.1f}")]


def _speed_columns(key: str, label: str) -> list[Column]:
    """Speed (shown), status, band low and high (CSV and Excel only)."""
    speed = quantity_column(f"{key}_kmh", label)
    low, high = quantity_column(f"{key}_low_kmh", f"{label}, band low"), quantity_column(
        f"{key}_high_kmh", f"{label}, band high")
    low.html = high.html = False
    return [speed, text_column(f"{key}_status", f"{label} status", html=False), low, high]


def _roughness_columns(name: str) -> list[Column]:
    return [quantity_column(name), text_column("iso8608_class", "ISO 8608 class")]


def _ride_table(data: StudyData, t: dict) -> Table:
    rough = t.get("roughness_name") or "gd_n0_m3"
    rows = [r for r in t.get("rows", []) if isinstance(r, dict)]
    indices = list(dict.fromkeys(k for r in rows for k in (r.get("limits") or {})))
    cols = _roughness_columns(rough)
    for name in indices:
        cols += _speed_columns(f"{name}_speed", f"{short_of(name)} speed")
    cols += _speed_columns("ride_limited_speed", "Ride-limited speed")
    cols += [text_column("limiting_index", "Limiting index"), text_column("surrogate", "Surrogate of the limiting index")]
    limits = ride_limits(data)
    companions = companions_of(rows)
    for name in companions:
        cols += _speed_columns(f"{name}_speed", f"{short_of(name)} {limit_text(name, limits[name]).split(' ', 1)[1]} "
                                                "speed" if name in limits else f"{short_of(name)} speed")
    stated = ", ".join(limit_text(n, limits[n]) for n in indices if n in limits)
    beside = ", ".join(f"{label_of(n).lower()} reaches {limit_text(n, limits[n]).split(' ', 1)[1]}" if n in limits
                       else f"{label_of(n).lower()} reaches its limit" for n in companions)
    smin, smax = speed_range(data)
    table = Table("threshold-speeds", "Threshold speeds", f"Threshold speeds on the road, {data.name}",
                  "Per road roughness, the lowest speed at which each ride index reaches its limit "
                  f"({stated or 'limits not recorded'}), from the surrogate selected for it, and the ride-limited "
                  "speed (the lowest of them)"
                  + (f"; beside them, not part of the ride-limited speed, the speed at which the {beside} (the "
                     "NRMM ride criterion), from its own selected surrogate and band the same way" if companions else "")
                  + ". In brackets: the uncertainty band where one was computed (its ends "
                  "are columns of their own in CSV and Excel). ≥: limit not reached up to the top of the studied "
                  f"speed range{f' ({smax:g} km/h)' if smax is not None else ''}, which is then the value; <: "
                  "limit already exceeded at the lowest studied speed, which is then the value; the status "
                  "columns (CSV, Excel) say which.", cols, study=data.name,
                  chart=Chart("Threshold speed vs roughness", label_of(rough) + f" [{cols[0].unit}]",
                              "Speed [km/h]", 0, [i for i, c in enumerate(cols) if c.key.endswith("speed_kmh")],
                              x_log=True))
    for r in rows:
        cells = [cell(r.get(rough), cols[0]), cell(class_label(r.get(rough)), cols[1])]
        for name in indices:
            cells += speed_cells((r.get("limits") or {}).get(name) or {}, smin)
        cells += speed_cells(ride_entry(r), smin)
        limiting = r.get("limiting_index")
        cells += [cell(short_of(limiting) if limiting else None, cols[len(cells)]),
                  cell(model_label(selected_model(data, limiting))
                       if limiting else None, cols[len(cells) + 1])]
        for name in companions:
            cells += speed_cells((r.get("companions") or {}).get(name) or {}, smin)
        table.add_row(cells)
    return table


def selected_model(data: StudyData, response: str | None) -> str | None:
    """The surrogate selected for ``response`` (fit.json ``best``), None when unknown."""
    entry = ((data.fit or {}).get("responses") or {}).get(response) if response else None
    return entry.get("best") if isinstance(entry, dict) else None


def _obstacle_table(data: StudyData, t: dict) -> Table:
    size = t.get("size_name") or next((v for v in data.variables if v != SPEED), "size_m")
    cols = [variable_column(data, size), *_speed_columns("speed", "Rated speed"),
            text_column("surrogate", "Surrogate")]
    limit = t.get("limit_mps2", (data.meta.get("thresholds") or {}).get(SHOCK))
    obstacle = data.kind.size_label or "size"
    smin, smax = speed_range(data)
    model = selected_model(data, SHOCK)
    table = Table("threshold-speeds", "Threshold speeds", f"Obstacle-crossing rated speeds, {data.name}",
                  f"Per {obstacle}, the speed at which the driver-seat shock peak y5 reaches "
                  f"{'its limit' if limit is None else f'{limit:g} m/s²'}, from the selected surrogate. "
                  "In brackets: the uncertainty band where one was computed (own columns in CSV and Excel). "
                  "≥: limit not reached up to the top of the studied speed range, which is then the value; <: "
                  "already exceeded at the lowest studied speed, which is then the value.",
                  cols, study=data.name,
                  chart=Chart(f"Rated speed vs {obstacle}", f"{variable_label(data, size)} [{cols[0].unit}]",
                              "Rated speed [km/h]", 0, [1]))
    for r in (r for r in t.get("rows", []) if isinstance(r, dict)):
        table.add_row([cell(r.get(size), cols[0]), *speed_cells(r, smin),
                       cell(model_label(model) if model else None, cols[-1])])
    return table


def by_model_table(data: StudyData) -> Table | None:
    """Every surrogate's threshold speeds beside the selected one (thresholds.json ``by_model``):
    one row per roughness and index (and the ride-limited speed), or per obstacle size; the spread
    is the largest minus the smallest of the surrogates' speeds. None without ``by_model``."""
    t = data.thresholds or {}
    by_model = {m: rows for m, rows in (t.get("by_model") or {}).items() if isinstance(rows, list)}
    if not by_model:
        return None
    models = list(by_model)
    smin, _ = speed_range(data)
    ride = t.get("kind") == "ride"
    x = (t.get("roughness_name") or "gd_n0_m3") if ride else (t.get("size_name") or "size_m")
    cols = ([*_roughness_columns(x), text_column("index", "Index")] if ride else [variable_column(data, x)])
    cols += [text_column("selected", "Selected surrogate"), quantity_column("selected_speed_kmh", "Selected")]
    for m in models:
        cols += [quantity_column(f"{m}_speed_kmh", model_short_label(m)),
                 text_column(f"{m}_status", f"{model_short_label(m)} status", html=False)]
    cols.append(quantity_column("spread_kmh", "Spread of the surrogates"))
    title = (f"Threshold speeds of every surrogate, {data.name}" if ride
             else f"Rated speeds of every surrogate, {data.name}")
    table = Table("threshold-speeds-by-surrogate", "Thresholds by surrogate", title,
                  "The selected surrogate's speed (as in the threshold table, without its band) beside the speed "
                  "each of the three surrogates gives on its own; the spread (largest minus smallest, counting "
                  "≥ and < values at the range end) shows how much the answer depends on the choice of model. "
                  "Bold: the selected model."
                  + (" The rows of P: the 6 W absorbed-power speed, beside the ride indices, not part of the "
                     "ride-limited speed." if ride and companions_of(t.get("rows", [])) else ""), cols, study=data.name)
    for i, row in enumerate(r for r in t.get("rows", []) if isinstance(r, dict)):
        entries = [(name, (row.get("limits") or {}).get(name) or {}) for name in (row.get("limits") or {})] if ride \
            else [(SHOCK, row)]
        if ride:
            entries.append((RIDE_LIMITED, ride_entry(row)))
            entries += [(name, entry) for name, entry in (row.get("companions") or {}).items()]
        for name, entry in entries:
            selected = selected_model(data, name) if name != RIDE_LIMITED else selected_model(data, row.get("limiting_index"))
            cells = ([cell(row.get(x), cols[0]), cell(class_label(row.get(x)), cols[1]),
                      cell(short_of(name) if name != RIDE_LIMITED else "ride-limited", cols[2])]
                     if ride else [cell(row.get(x), cols[0])])
            cells += [cell(model_short_label(selected) if selected else None, cols[len(cells)]),
                      Cell(speed_value(entry, smin), speed_text(entry, smin, band=False))]
            values = []
            for m in models:
                other = by_model[m][i] if i < len(by_model[m]) else {}
                other = ride_entry(other) if name == RIDE_LIMITED else (_entry_of(other, name) if ride else other)
                value = speed_value(other, smin)
                values += [value] if value is not None else []
                css = "best" if m == selected else ""
                status = (other.get("status") or "").replace("_", " ")
                cells += [Cell(value, speed_text(other, smin, band=False), css=css), Cell(status or None, status or "—")]
            spread = max(values) - min(values) if len(values) == len(models) else None
            cells.append(cell(spread, cols[-1]))
            table.add_row(cells)
    return table


def _entry_of(row: dict, name: str) -> dict:
    """The threshold entry of ride index or companion ``name`` in a thresholds.json road row."""
    return (row.get("limits") or {}).get(name) or (row.get("companions") or {}).get(name) or {}
