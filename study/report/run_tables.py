"""What a run was and what it gave, as two tables that open its report: the run (vehicle, terrain
with its ISO 8608 class or its obstacle, speed, length, outcome) and its indices against their
limits, in display units, with the comfort class of the total values.

A run folder holds ``scenario.json`` (what was simulated), ``summary.json`` (the model and how the
run went) and, in a study, ``responses.json`` (its indices); ``run-study simulate --out`` writes
the first two and the indices are then computed here from ``timeseries.csv``, as a study would.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from study.report.roughness import class_label
from study.report.run_figures import pulling, wheel_loads
from study.report.tables import Cell, Table, cell, display_unit, text_column
from study.shared.responses import BY_NAME as RESPONSES, COMFORT_RESPONSE, PAPER_THRESHOLDS, RIDE, SHOCK_KIND

#: The total values whose ISO 2631-1 comfort class is shown (driver's and gunner's seats).
COMFORT_VALUES = (COMFORT_RESPONSE, "y4_gunner_av_mps2")
#: Indices of a run besides the responses: label and the unit they are shown in (factor, unit).
OTHER_INDICES = {
    "driver_crest_factor": ("Driver crest factor (weighted z; above 9 ISO 2631-1 asks for the VDV)", 1.0, ""),
    "driver_vdv_mps175": ("Driver vibration dose value (z)", 1.0, "m/s^1.75"),
    "hull_com_peak_az_mps2": ("Hull CoM vertical acceleration peak (30 Hz)", 1.0, "m/s²"),
    "wheel_load_peak_n": ("Road-wheel vertical load, largest", 1e-3, "kN"),
}
WHAT_LIMITS = {RIDE: "ride on a road", SHOCK_KIND: "obstacle crossing", "companion": "ride (NRMM criterion)"}
OBSTACLE_SIZES = {"width_m": "width", "height_m": "height", "depth_m": "depth", "bump_height_m": "bump height"}
TERRAIN_NAMES = {"flat": "flat road", "iso8608": "ISO 8608 random road", "trench": "trench", "wall": "vertical wall",
                 "platform": "bump platform", "trapezoid": "trapezoidal obstacle", "half_round": "half-round obstacle"}


@dataclass
class RunRecord:
    """The files of one run folder that say what it was: ``scenario`` (scenario.json), ``summary``
    (summary.json), ``responses`` (name -> value, responses.json's or computed) and ``notes`` on
    what could not be read."""

    folder: Path
    scenario: dict = field(default_factory=dict)
    summary: dict = field(default_factory=dict)
    responses: dict = field(default_factory=dict)
    computed: bool = False
    notes: list[str] = field(default_factory=list)

    @property
    def outcome(self) -> str:
        """completed, not_passed or failed (summary.json's, else responses.json's); "" when unknown."""
        return str(self.summary.get("outcome") or "")

    @property
    def reason(self) -> str:
        """Why a run did not complete, as recorded."""
        return str(self.summary.get("reason") or "")


def read_run(folder: Path, ts: dict[str, np.ndarray] | None = None) -> RunRecord:
    """The record of a run folder; without responses.json and given its time series ``ts``, the
    indices computed from it (evaluated from the start of the record)."""
    record = RunRecord(Path(folder))
    for name, attribute in (("scenario.json", "scenario"), ("summary.json", "summary"), ("responses.json", None)):
        path = record.folder / name
        if not path.is_file():
            continue
        try:
            value = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            record.notes.append(f"{path}: unreadable, not used ({exc}).")
            continue
        if not isinstance(value, dict):
            record.notes.append(f"{path}: not a JSON object, not used.")
        elif attribute:
            setattr(record, attribute, value)
        else:
            record.responses = {k: v for k, v in (value.get("responses") or {}).items() if _number(v)}
            record.summary.setdefault("outcome", value.get("outcome"))
            record.summary.setdefault("reason", value.get("reason"))
    if not record.responses and ts is not None and record.outcome != "failed":
        record.responses, record.computed = _computed(ts, record)
    return record


def _computed(ts: dict[str, np.ndarray], record: RunRecord) -> tuple[dict, bool]:
    from study.metrics.indices import ResponseSettings, compute_responses

    try:
        return {k: float(v) for k, v in compute_responses(ts, ResponseSettings()).items() if _number(v)}, True
    except (KeyError, ValueError) as exc:
        record.notes.append(f"No indices: responses.json is absent and timeseries.csv gives none ({exc}).")
        return {}, False


def run_title(record: RunRecord) -> str:
    """``ISO 8608 random road, class C (mean) at 27.5 km/h: completed``."""
    speed = record.scenario.get("speed_kmh")
    where = terrain_text(record.scenario.get("terrain"), short=True)
    at = f" at {speed:.1f} km/h" if _number(speed) else ""
    return f"{where}{at}: {record.outcome.replace('_', ' ') or 'outcome not recorded'}"


def terrain_text(terrain, short: bool = False) -> str:
    """The terrain with its ISO 8608 class or its obstacle's size."""
    if not isinstance(terrain, dict):
        return "terrain not recorded"
    kind = str(terrain.get("type", "?"))
    name = TERRAIN_NAMES.get(kind, kind)
    if kind == "iso8608":
        gd = terrain.get("gd_n0_m3")
        found = terrain.get("road_class") or (class_label(gd) if _number(gd) else None)
        text = f"{name}, class {found}" if found else name
        if short:
            return text
        text += f" (Gd(n0) = {gd:.2e} m³)" if _number(gd) else ""
        return text + "".join(f", {label} {terrain[k]:g}{unit}" for k, label, unit in
                              (("seed", "seed", ""), ("length_m", "length", " m")) if _number(terrain.get(k)))
    sizes = [(label, terrain[k]) for k, label in OBSTACLE_SIZES.items() if _number(terrain.get(k))]
    text = f"{name}, " + ", ".join(f"{label} {v:g} m" for label, v in sizes) if sizes else name
    return text if short or not _number(terrain.get("position_m")) else f"{text}, at {terrain['position_m']:g} m"


def run_table(record: RunRecord, key: str, study: str = "") -> Table:
    """What was run: vehicle, terrain, speed, length, solver, outcome, where the files are."""
    cols = [text_column("item", "Item"), text_column("value", "Value")]
    table = Table(key, "Run", f"What was run: {run_title(record)}",
                  "From the run's scenario.json (what was simulated) and summary.json (how it went).", cols, study=study)
    s, summary = record.scenario, record.summary
    vehicle = s.get("vehicle") if isinstance(s.get("vehicle"), dict) else {}
    model = ", ".join(f"{summary[k]:,} {what}" for k, what in (("bodies", "rigid bodies"), ("coordinates", "coordinates"))
                      if _number(summary.get(k)))
    speed = s.get("speed_kmh")
    mean = summary.get("mean_speed_mps")
    driven = [f"{summary['driving_time_s']:g} s" if _number(summary.get("driving_time_s")) else None,
              f"{summary['distance_m']:.1f} m" if _number(summary.get("distance_m")) else None]
    settle = summary.get("settle_s", s.get("settle_s"))
    solver = s.get("solver") if isinstance(s.get("solver"), dict) else {}
    step = solver.get("step_size_s")
    rows = [("Vehicle", " ".join(filter(None, [str(vehicle.get("name") or "not recorded"),
                                               f"({model})" if model else ""]))),
            ("Terrain", terrain_text(s.get("terrain"))),
            ("Speed", (f"{speed:.1f} km/h set" if _number(speed) else "not recorded")
             + (f", {mean * 3.6:.1f} km/h on average" if _number(mean) else "")),
            ("Driven", ", ".join(filter(None, driven)) + (f" after {settle:g} s of settling" if _number(settle) else "")
             if any(driven) else "not recorded"),
            ("Outcome", (record.outcome.replace("_", " ") or "not recorded") + (f": {record.reason}" if record.reason
                                                                               else "")),
            ("Integration", (f"step {step * 1e3:.4g} ms (1/{round(1 / step)} s)" if _number(step) and step > 0 else
                             "step not recorded") + (f", {solver['integrator']}" if solver.get("integrator") else "")),
            ("Wall time", f"{summary['wall_time_s']:.0f} s (real-time factor {summary.get('real_time_factor', 0):.3g})"
             if _number(summary.get("wall_time_s")) else None),
            ("Folder", str(record.folder))]
    for item, value in rows:
        css = f"run-{record.outcome}" if item == "Outcome" and record.outcome not in ("", "completed") else ""
        table.add_row([cell(item, cols[0]), cell(value, cols[1], css=css)])
    table.footnotes += [("note", n) for n in record.notes]
    return table


def indices_table(record: RunRecord, ts: dict[str, np.ndarray] | None, key: str, study: str = "",
                  limits: dict[str, float] | None = None) -> Table:
    """The run's indices in display units against their limits (``limits``, else the paper's), the
    comfort class of the total values, the other indices, and the lowest wheel load."""
    from study.metrics.indices import comfort_class

    limits = {**PAPER_THRESHOLDS, **(limits or {})}
    cols = [text_column("index", "Index"), text_column("limits", "What it limits"),
            _value_column("value", "Value"), text_column("unit", "Unit"), _value_column("limit", "Limit"),
            _value_column("ratio", "Value / limit", ".2f"), text_column("verdict", "Against the limit"),
            text_column("comfort", "ISO 2631-1 comfort (Table 1)")]
    source = ("computed from timeseries.csv here (no responses.json), over the whole record" if record.computed else
              "from the run's responses.json")
    table = Table(key, "Run indices", "Indices of the run against their limits",
                  f"Every index of the run {source}, in the unit the report shows it in, beside its limit; y5 limits "
                  "an obstacle crossing, y1-y4 and the absorbed power the ride on a road. Comfort: the class of the "
                  "total value by the upper-bound rule of Table 1.", cols, study=study)
    for name, response in RESPONSES.items():
        value = record.responses.get(name)
        if value is None:
            continue
        factor, unit = display_unit(name)
        limit = limits.get(name)
        over = limit is not None and value > limit
        verdict = "—" if limit is None else (f"above the limit by {100 * (value / limit - 1):.0f} %" if over
                                             else "within the limit")
        table.add_row([cell(response.label, cols[0]), cell(WHAT_LIMITS.get(response.kind, ""), cols[1]),
                       _value(value * factor), cell(unit, cols[3]),
                       _value(None if limit is None else limit * factor),
                       _value(None if limit is None else value / limit, ".2f", css="over-limit" if over else ""),
                       cell(verdict, cols[6], css="over-limit" if over else ""),
                       cell(comfort_class(value) if name in COMFORT_VALUES else None, cols[7])])
    for name, (label, factor, unit) in OTHER_INDICES.items():
        if record.responses.get(name) is not None:
            table.add_row([cell(label, cols[0]), cell(None, cols[1]), _value(record.responses[name] * factor),
                           cell(unit or "—", cols[3]), _value(None), _value(None), cell(None, cols[6]), cell(None, cols[7])])
    loads = wheel_loads(ts) if ts is not None and "time_s" in ts else []
    if loads:
        low = min(loads, key=lambda w: w.low_n)
        pulled = pulling(loads)
        said = (f"below zero on {len(pulled)} wheel{'s' if len(pulled) > 1 else ''}: the contact pulls"
                if pulled else "no load below zero")
        table.add_row([cell(f"Road-wheel vertical load, lowest ({low.name} at {low.low_s:.2f} s)", cols[0]),
                       cell(None, cols[1]), _value(low.low_n / 1e3, css="over-limit" if pulled else ""),
                       cell("kN", cols[3]), _value(0.0), _value(None),
                       cell(said, cols[6], css="over-limit" if pulled else ""), cell(None, cols[7])])
    return table


def _value_column(key: str, label: str, fmt: str = ".3g"):
    column = text_column(key, label)
    column.fmt, column.excel_format = fmt, "General"
    return column


def _value(value, fmt: str = ".3g", css: str = "") -> Cell:
    """A number as the run tables print it (3 significant digits), a dash for None."""
    return Cell(None, "—") if value is None else Cell(float(value), format(value, fmt), css=css)


def _number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)
