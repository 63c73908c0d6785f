"""Build the report of one or more study folders: HTML, Excel and a CSV per table.

``build_report([dir], dir)`` writes ``report.html``, ``report.xlsx`` and ``tables/<id>.csv`` from
the files of the folder alone; no simulation is rerun. Several folders make one combined report
with all their tables (a table that more than one study has gets the study name in its id and
sheet name). A section whose data is missing says so and shows no number.
"""
from __future__ import annotations

import os
from collections import Counter
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path

from study import __version__
from study.shared.errors import InputError
from study.report import (adaptive_section, annex_tables, figures, headline, paper_side, run_figures, run_tables,
                          study_tables, threshold_figures, threshold_tables)
from study.report.inputs import StudyData, load_study_dir
from study.report.tables import Table, write_csv
from study.shared.responses import ABSORBED_POWER, PAPER_THRESHOLDS
from study.shared.tables import read_timeseries

#: Paper tables, the report section each belongs to, and what it needs.
PAPER_TABLES = {
    "1": ("comfort", ""), "6": ("results", "a road study"), "9": ("results", "a trench study"),
    "10": ("results", "a wall study"), "7": ("passability", "passability.json with vehicle dimensions"),
    "8": ("passability", "passability.json with vehicle dimensions"),
    "11": ("verification", "verification.json with road cases"),
    "12": ("verification", "verification.json with road cases"),
    "13": ("verification", "verification.json with obstacle-platform cases"),
    "14": ("surrogates", "a road study with fit.json"), "15": ("surrogates", "a road study with fit.json"),
    "16": ("surrogates", "a trench study with fit.json"), "17": ("surrogates", "a wall study with fit.json"),
}
SECTIONS = (
    ("headline", "Headline: the answer first"), ("paper", "The paper and this model side by side"),
    ("comfort", "Comfort scale"), ("results", "Simulation results"), ("passability", "Geometric passability"),
    ("verification", "Model verification"), ("surrogates", "Surrogate models"),
    ("thresholds", "Threshold speeds"), ("run", "A representative run"), ("runs", "Runs and model"),
    ("methods", "Methods and assumptions"),
    ("provenance", "Provenance"),
)
EXCEL_SHEET_CHARS = str.maketrans({c: "-" for c in "[]:*?/\\"})


@dataclass
class Note:
    """A sentence in a section, e.g. why a table is missing."""

    text: str
    kind = "note"


@dataclass
class Section:
    """A report section: tables, figures and notes in reading order."""

    key: str
    title: str
    items: list = field(default_factory=list)


@dataclass
class Report:
    """A whole report, ready to render."""

    title: str
    generated: str
    version: str
    studies: list[StudyData]
    sections: list[Section]

    @property
    def tables(self) -> list[Table]:
        """Every table, in reading order."""
        return [i for s in self.sections for i in s.items if i.kind == "table"]

    @property
    def figures(self) -> list[figures.Figure]:
        """Every figure, in reading order."""
        return [i for s in self.sections for i in s.items if i.kind == "figure"]

    @property
    def banners(self) -> list:
        """Every banner (smoke-test warnings), in reading order."""
        return [i for s in self.sections for i in s.items if i.kind == "banner"]

    @property
    def answers(self) -> list[str]:
        """The headline sentence of each study."""
        return [i.text for s in self.sections for i in s.items if i.kind == "sentence"]

    @property
    def notes(self) -> list[str]:
        """Every note, prefixed with its section title."""
        return [f"{s.title}: {i.text}" for s in self.sections for i in s.items if i.kind == "note"]


def build_report(study_dirs: list[Path], out_dir: Path) -> dict[str, Path]:
    """Write report.html, report.xlsx and tables/*.csv of ``study_dirs`` into ``out_dir``.

    Returns ``{"html": path, "excel": path, "tables": folder}``. Raises InputError for a missing
    folder, a folder without table.csv, or malformed input files (every problem at once).
    """
    from study.report.excel import write_workbook
    from study.report.html import write_html

    report = assemble(load_studies(study_dirs))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    tables_dir = out / "tables"
    for table in report.tables:
        write_csv(table, tables_dir / f"{table.key}.csv")
    return {"html": write_html(report, out / "report.html"),
            "excel": write_workbook(report, out / "report.xlsx"), "tables": tables_dir}


def build_run_report(run_dir: Path, out_dir: Path | None = None) -> Path:
    """Write ``run_report.html`` of one run folder (its timeseries.csv and, when present, scenario.json,
    summary.json and responses.json): what was run, its indices against their limits, seat and hull
    time histories, weighted PSD, wheel loads, absorbed power. A run inside a study folder is held
    to the study's limits. Returns the path. Raises InputError when the folder or its
    timeseries.csv is missing or unreadable."""
    from study.shared.errors import Problem
    from study.report.html import write_html

    run_dir = Path(run_dir)
    csv_path = run_dir / "timeseries.csv"
    if not csv_path.is_file():
        raise InputError(Problem(str(csv_path), 0, 0, "", "no timeseries.csv: not a run folder "
                                 "(run-study simulate --out DIR or a study's runs/<key>/ writes one)"))
    try:
        ts = read_timeseries(csv_path)
    except (OSError, ValueError) as exc:
        raise InputError(Problem(str(csv_path), 0, 0, "", f"unreadable time series: {exc}")) from None
    if "time_s" not in ts:
        raise InputError(Problem(str(csv_path), 1, 1, "header", "no time_s column"))
    record = run_tables.read_run(run_dir, ts)
    limits = _study_limits(run_dir)
    title = run_tables.run_title(record)
    section = Section("run", f"Run {run_dir.name}: {title}")
    section.items += [run_tables.run_table(record, "run"), run_tables.indices_table(record, ts, "run-indices",
                                                                                     limits=limits)]
    section.items += run_figures.run_figures(ts, run_dir.name, limits.get(ABSORBED_POWER, PAPER_THRESHOLDS[ABSORBED_POWER]),
                                             label=title)
    report = Report(f"Run report: {title}", _generated(), __version__, [], [section])
    _number_figures(report)
    out = Path(out_dir) if out_dir else run_dir
    out.mkdir(parents=True, exist_ok=True)
    return write_html(report, out / "run_report.html")


def _study_limits(run_dir: Path) -> dict[str, float]:
    """The limits of the study a run folder belongs to (``<study>/runs/<key>/``: its study.json
    ``thresholds``), else none (the paper's apply)."""
    import json

    path = run_dir.resolve().parent.parent / "study.json"
    try:
        limits = json.loads(path.read_text(encoding="utf-8")).get("thresholds") if path.is_file() else None
    except (OSError, ValueError, AttributeError):
        return {}
    return {k: float(v) for k, v in limits.items() if isinstance(v, (int, float))} if isinstance(limits, dict) else {}


def load_studies(study_dirs: list[Path]) -> list[StudyData]:
    """Load every folder; raise one InputError with the problems of all of them."""
    if not study_dirs:
        raise InputError("no study folder given")
    studies, problems = [], []
    for d in study_dirs:
        try:
            studies.append(load_study_dir(d))
        except InputError as exc:
            problems += exc.problems
    if problems:
        raise InputError(problems)
    return studies


def assemble(studies: list[StudyData], generated: str | None = None) -> Report:
    """Lay out the report of ``studies``: every section, table, figure and missing-data note."""
    generated = generated or _generated()
    sections = {key: Section(key, title) for key, title in SECTIONS}
    sections["comfort"].items.append(study_tables.comfort_table())
    for data in studies:
        sections["headline"].items += headline.headline_items(data)
        _results(data, sections["results"])
        sections["passability"].items += annex_tables.passability_tables(data)
        sections["verification"].items += annex_tables.verification_tables(data) + figures.psd_figures(data)
        _surrogates(data, sections["surrogates"])
        _thresholds(data, sections["thresholds"])
        sections["thresholds"].items += adaptive_section.adaptive_items(data, studies)
        _representative_run(data, sections["run"])
        summary = annex_tables.model_summary_table(data)
        sections["runs"].items += ([summary] if summary else []) + [annex_tables.runs_table(data)]
        sections["provenance"].items.append(annex_tables.provenance_table(data, generated, __version__))
        sections["provenance"].items += [Note(n) for n in data.notes]
    sections["paper"].items.append(paper_side.side_by_side_table(studies))
    sections["methods"].items.append(annex_tables.assumptions_table(studies))
    _missing_tables(studies, sections)
    report = Report(_title(studies), generated, __version__, studies, list(sections.values()))
    _unique_names(report)
    _number_figures(report)
    return report


def _results(data: StudyData, section: Section) -> None:
    if data.kind.crossing:
        grid, why = study_tables.grid_table(data)
        if grid is None:
            number = data.kind.paper.grid_table if data.kind.paper else None
            section.items.append(Note(f"{data.name}: no {f'Table {number}' if number else 'y5 grid'}: {why}."))
            section.items.append(study_tables.points_table(data, data.train))
        else:
            section.items.append(grid)
            for figure in (figures.grid_figure(data), figures.pass_fail_figure(data)):
                section.items += [figure] if figure else []
    else:
        section.items.append(study_tables.points_table(data, data.train))
    if data.test:
        section.items.append(study_tables.points_table(data, data.test, test=True))
    else:
        section.items.append(Note(f"{data.name}: no test.csv (or it is empty): no test points."))


def _surrogates(data: StudyData, section: Section) -> None:
    if not data.fit:
        section.items.append(Note(f"{data.name}: no fit.json in {data.directory}: no response surfaces and no "
                                  "accuracy tables (run-study fit writes it)."))
        return
    surfaces = figures.surface_figures(data)
    section.items += surfaces
    if not surfaces:
        section.items.append(Note(f"{data.name}: fit.json holds no response surface to plot."))
    predicted = figures.prediction_figure(data)
    section.items += [predicted] if predicted else []
    section.items += [Note(text) for text in study_tables.accuracy_notes(data)]
    section.items += study_tables.accuracy_tables(data)


def _thresholds(data: StudyData, section: Section) -> None:
    table = threshold_tables.threshold_table(data)
    if table is None:
        section.items.append(Note(f"{data.name}: no thresholds.json in {data.directory}: no threshold speeds."))
        return
    banner = headline.smoke_banner(data)
    table.warnings += [banner.warning] if banner is not None else []
    section.items.append(table)
    figure = threshold_figures.threshold_figure(data)
    section.items += [figure] if figure else []
    by_model = threshold_tables.by_model_table(data)
    section.items += [by_model] if by_model else []
    figure = threshold_figures.threshold_models_figure(data)
    section.items += [figure] if figure else []


def _representative_run(data: StudyData, section: Section) -> None:
    run = run_figures.representative_run(data)
    if run is None:
        section.items.append(Note(f"{data.name}: no completed training run with a timeseries.csv in "
                                  f"{data.directory / 'runs'}: no time histories."))
        return
    try:
        ts = read_timeseries(data.run_dir(run) / "timeseries.csv")
    except (OSError, ValueError) as exc:
        section.items.append(Note(f"{data.name}: unreadable {data.run_dir(run) / 'timeseries.csv'} ({exc})."))
        return
    resp = data.responses[0] if data.responses else None
    where = ", ".join(f"{v} = {run.values.get(v):.4g}" for v in data.variables if run.values.get(v) is not None)
    why = f" (the median {resp.split('_')[0]} of the completed training runs)" if resp else ""
    section.items.append(Note(f"{data.name}: training point {run.point}{why}: {where}; folder "
                              f"{data.run_dir(run)}. Any run: run-study report --run RUN_FOLDER."))
    limits = {**PAPER_THRESHOLDS, **(data.meta.get("thresholds") or {})}
    record = run_tables.read_run(data.run_dir(run), ts)
    key = f"run-{figures.slug(data.name)}"
    section.items += [run_tables.run_table(record, key, data.name),
                      run_tables.indices_table(record, ts, f"{key}-indices", data.name, limits)]
    section.items += run_figures.run_figures(ts, f"{data.name} point {run.point}", limits[ABSORBED_POWER])


def _missing_tables(studies: list[StudyData], sections: dict[str, Section]) -> None:
    """A note for each paper table the studies do not supply, saying what it needs."""
    present = {t.sheet.split(" ")[1] for s in sections.values() for t in s.items
               if t.kind == "table" and t.sheet.startswith("Table ")}
    names = ", ".join(f"{d.name} ({d.study_type})" for d in studies)
    for number, (key, needs) in PAPER_TABLES.items():
        if number not in present:
            sections[key].items.append(Note(f"Table {number} is not shown: it needs {needs}; "
                                            f"this report has {names}."))


def _unique_names(report: Report) -> None:
    """Give every table and figure a unique id, and every table a unique Excel sheet name."""
    items = report.tables + report.figures
    counts = Counter(i.key for i in items)
    for item in items:
        if counts[item.key] > 1:
            item.key = f"{item.key}-{figures.slug(item.study)}"
            if item.kind == "table":
                item.sheet = f"{item.sheet} ({item.study})"
    used: set[str] = set()
    for table in report.tables:
        base = name = table.sheet.translate(EXCEL_SHEET_CHARS)[:31]
        n = 2
        while name.lower() in used:
            name, n = f"{base[: 31 - len(str(n)) - 1]} {n}", n + 1
        used.add(name.lower())
        table.sheet = name


def _number_figures(report: Report) -> None:
    """Number every figure once, in reading order (the paper's numbers are in the captions)."""
    for n, figure in enumerate(report.figures, start=1):
        figure.title = f"Figure {n}. {figure.title}"


def _title(studies: list[StudyData]) -> str:
    if len(studies) == 1:
        return f"Study report: {studies[0].title}"
    return "Combined study report: " + ", ".join(d.title for d in studies)


def _generated() -> str:
    """Now (UTC), or SOURCE_DATE_EPOCH when set, for reproducible output."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    when = datetime.fromtimestamp(int(epoch), timezone.utc) if epoch else datetime.now(timezone.utc)
    return when.replace(microsecond=0).isoformat()
