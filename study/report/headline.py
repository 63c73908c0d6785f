"""The answer first: per study, a smoke-test banner when it is one, the headline threshold speeds
(per ISO 8608 class on a road, per obstacle size over an obstacle) with the limiting index,
the surrogate used, the band and the other surrogates' speeds, and the study's fidelity."""
from __future__ import annotations

from dataclasses import dataclass, field

from study.report.fidelity import Fidelity, study_fidelity, values_text
from study.report.inputs import StudyData
from study.report.roughness import class_label, class_mean_of
from study.report.tables import Cell, Table, cell, label_of, quantity_column, short_of, text_column, variable_column
from study.report.threshold_tables import (
    companions_of, limit_text, ride_entry, ride_limits, selected_model, speed_cells, speed_range, speed_text, speed_value,
)
from study.shared.responses import SHOCK
from study.surrogates.registry import SURROGATE_NAMES, label as model_label, short_label as model_short_label

#: Keys of the headline's columns of each surrogate alone, and the suffix of a companion's speed.
MODEL_SPEED_KEYS = frozenset(f"{m}_speed_kmh" for m in SURROGATE_NAMES)
COMPANION_SPEED_SUFFIX = "_beside_speed_kmh"


@dataclass
class Banner:
    """A highlighted statement at the top of a report, e.g. that a study is a smoke test."""

    title: str
    text: str
    reasons: list[str] = field(default_factory=list)
    key: str = "smoke-test"
    kind = "banner"

    @property
    def warning(self) -> str:
        """The banner as one sentence, for a sheet or file that carries the numbers it warns of."""
        return f"{self.title.upper()}: {self.text} ({'; '.join(self.reasons)})." if self.reasons else \
            f"{self.title.upper()}: {self.text}"


def headline_items(data: StudyData) -> list:
    """The headline of one study: banner (smoke tests only), headline table, fidelity table."""
    fidelity = study_fidelity(data)
    banner = smoke_banner(data, fidelity)
    items: list = [banner] if banner is not None else []
    table = headline_table(data)
    if table is not None:
        if banner is not None:
            table.warnings.append(banner.warning)
        items.append(table)
        sentence = headline_sentence(data, table)
        items += [Sentence(sentence, key=f"answer-{data.name}")] if sentence else []
    items.append(fidelity_table(data, fidelity))
    return items


def smoke_banner(data: StudyData, fidelity: Fidelity | None = None) -> Banner | None:
    """The smoke-test banner of a study whose runs are too few or too short for results, else None."""
    reasons = (fidelity or study_fidelity(data)).smoke_reasons()
    if not reasons:
        return None
    return Banner(f"Smoke test: {data.name}", "This study checks that the chain runs end to end; its numbers are not "
                  "results. Rerun with the paper's study files (scenarios/paper/) for numbers to use.", reasons,
                  key=f"smoke-test-{data.name}")


@dataclass
class Sentence:
    """The answer in one sentence, shown in bold under the headline table."""

    text: str
    key: str = "answer"
    kind = "sentence"


def headline_sentence(data: StudyData, table: Table) -> str:
    """The headline table's middle row (the class C road of the quick study) as one sentence."""
    if not table.rows:
        return ""
    keys = [c.key for c in table.columns]
    row = dict(zip(keys, table.rows[len(table.rows) // 2]))
    alone = [row[k].value for k in keys if k in MODEL_SPEED_KEYS and row[k].value is not None]
    where = (f"On an ISO 8608 class {row['iso8608_class'].text.split(' ')[0]} road (Gd(n0) = "
             f"{row[keys[1]].value:.3g} m³)" if "iso8608_class" in row else
             f"Over a {table.columns[0].label.lower()} of {row[keys[0]].value:g} {table.columns[0].unit}")
    speed = row["speed_kmh"].text
    status = row["status"].value or ""
    if status == "within range":
        what = (f"{speed} km/h, limited by {row['limiting_index'].text} from the "
                f"{row['surrogate'].text.split(' (')[0]} surrogate")
    elif status == "above studied range":
        what = f"not limited in the studied speeds ({speed} km/h)"
    else:
        what = f"limited below the studied speeds ({speed} km/h)"
    spread = f"; the three surrogates alone give {min(alone):.1f}-{max(alone):.1f} km/h" if len(alone) > 1 else ""
    beside = "".join(f"; beside it, the {c.label[0].lower()}{c.label[1:]} is {row[c.key].text} km/h"
                     for c in table.columns if c.key.endswith(COMPANION_SPEED_SUFFIX))
    return f"{data.name}: {where} the speed is {what}{spread}{beside}."


def headline_table(data: StudyData) -> Table | None:
    """Road: the ride-limited speed at each ISO 8608 class mean in the studied range (every
    roughness row when none is); an obstacle: the rated speed per size. None without thresholds.json."""
    t = data.thresholds
    if not t or not isinstance(t.get("rows"), list):
        return None
    rows = [r for r in t["rows"] if isinstance(r, dict)]
    by_model = {m: v for m, v in (t.get("by_model") or {}).items() if isinstance(v, list)}
    smin, smax = speed_range(data)
    ride = t.get("kind") == "ride"
    x = (t.get("roughness_name") or "gd_n0_m3") if ride else (t.get("size_name") or "size_m")
    indexed = list(enumerate(rows))
    if ride:
        at_means = [(i, r) for i, r in indexed if isinstance(r.get(x), (int, float)) and class_mean_of(r[x])]
        indexed = at_means or indexed
    what = "Ride-limited speed" if ride else "Rated speed"
    cols = ([text_column("iso8608_class", "Road (ISO 8608 class)")] if ride else []) + [variable_column(data, x)]
    cols += [quantity_column("speed_kmh", what), text_column("status", "Status"),
             quantity_column("speed_low_kmh", "Band low"), quantity_column("speed_high_kmh", "Band high")]
    cols[-2].html = cols[-1].html = False
    cols += [text_column("limiting_index", "Limiting index"), text_column("surrogate", "Surrogate used")]
    cols += [quantity_column(f"{m}_speed_kmh", f"{model_short_label(m)} alone") for m in by_model]
    limits = ride_limits(data)
    companions = companions_of(rows) if ride else []
    cols += [quantity_column(f"{n}{COMPANION_SPEED_SUFFIX}", f"Speed at the {limit_text(n, limits[n]).split(' ', 1)[1]} "
                             f"{label_of(n).lower().replace('driver ', '')} limit" if n in limits else
                             f"Speed at the {short_of(n)} limit") for n in companions]
    names = list(dict.fromkeys(n for r in rows for n in (r.get("limits") or {}))) if ride else [SHOCK]
    obstacle = data.kind.size_label or "obstacle size"
    caption = (f"{what} per {'road class (at the class mean of Gd(n0))' if ride else obstacle}: the lowest speed at "
               "which an index reaches its limit "
               f"({', '.join(limit_text(n, limits[n]) for n in names if n in limits)}), "
               f"from the surrogate selected for that index by cross-validation; in brackets its band (a model without a "
               f"predictive std: the spread of its cross-validation refits, which use fewer points, so the full fit may "
               f"lie outside it) "
               f"(studied speeds {smin:g}-{smax:g} km/h; ≥: not reached up to the top of that range). "
               "Then the same speed from each surrogate alone"
               + (", and, beside it and not part of it, the speed at which the driver's absorbed power reaches its "
                  "limit (the NRMM ride criterion; its own surrogate, ≥: not reached)" if companions else "")
               + ". Details in the threshold-speed tables."
               if smin is not None and smax is not None else f"{what} per {obstacle}.")
    table = Table(f"headline-{data.name}", "Headline", f"Headline: {what.lower()} of {data.name}", caption, cols,
                  study=data.name)
    for i, r in indexed:
        entry = ride_entry(r) if ride else r
        limiting = r.get("limiting_index") if ride else (SHOCK if entry.get("status") == "within_range" else None)
        model = selected_model(data, limiting) if limiting else (selected_model(data, SHOCK) if not ride else None)
        shown = speed_cells(entry, smin)
        cells = ([cell(class_label(r.get(x)), cols[0])] if ride else []) + [cell(r.get(x), cols[1 if ride else 0])]
        cells += shown
        cells += [cell(short_of(limiting) if limiting else "none in range", cols[len(cells)]),
                  cell(model_label(model) if model else None, cols[len(cells) + 1])]
        for m, other_rows in by_model.items():
            other = other_rows[i] if i < len(other_rows) else {}
            other = ride_entry(other) if ride else other
            cells.append(Cell(speed_value(other, smin), speed_text(other, smin, band=False)))
        for n in companions:
            entry = (r.get("companions") or {}).get(n) or {}
            cells.append(Cell(speed_value(entry, smin), speed_text(entry, smin, band=False)))
        table.add_row(cells)
    return table


def fidelity_table(data: StudyData, f: Fidelity) -> Table:
    """What the study's runs were and how many points it has."""
    cols = [text_column("item", "Item"), text_column("value", "This study")]
    table = Table(f"fidelity-{data.name}", "Fidelity", f"Fidelity of {data.name}",
                  "What the runs of this study were (from their scenario.json) and how many points the surrogates "
                  "were fitted and tested on.", cols, study=data.name)
    start = f.evaluation_start_s
    rows = [
        ("Study type", data.study_type),
        ("Run length (driven, after settling)", values_text(f.driven_s, unit="s")),
        ("Settling before driving", values_text(f.settle_s, unit="s")),
        ("Indices evaluated from", f"{start:g} s of driving" if start is not None else "not recorded"),
        ("Integration step", values_text(f.step_s, 1e3, ".4g", "ms")
         + (f" (1/{round(1 / min(f.step_s))} s)" if f.step_s and len(f.step_s) == 1 else "")),
        ("Integrator", values_text(f.integrators)),
        ("Swing-arm tilt inertia scale", values_text(f.arm_inertia_scale)),
        ("Signals sampled at", values_text(f.sample_rate_hz, unit="Hz")),
        ("Road profile seeds", (f"{len(f.road_seeds)} ({', '.join(map(str, sorted(f.road_seeds)))})"
                                if f.road_seeds else "—" if not data.kind.ride else "not recorded")),
        ("Training points", f"{f.training} ({sum(r.completed for r in data.train)} completed)"),
        ("Test points", f"{f.test} ({sum(r.completed for r in data.test)} completed)"),
        ("Runs read", f"{f.scenarios} scenario.json of {len({r.run_key for r in [*data.train, *data.test]})} runs"),
        ("Smoke test", "yes: " + "; ".join(f.smoke_reasons()) if f.smoke_reasons() else "no"),
    ]
    for item, value in rows:
        table.add_row([cell(item, cols[0]), cell(value, cols[1])])
    return table
