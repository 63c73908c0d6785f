"""Read and check one study folder for the report: nothing is computed here, only read.

A study folder (written by ``run-study run``) holds ``study.json`` and ``table.csv`` (required),
``test.csv``, ``fit.json``, ``thresholds.json``, ``passability.json``, ``verification.json``,
``assumptions.json`` (optional) and ``runs/<run_key>/summary.json``, ``scenario.json``,
``responses.json`` (and ``timeseries.csv``, read by study.report.run_figures). Every problem found is
collected and raised together as one :class:`~study.shared.errors.InputError`, each naming the file,
line, column and field.
"""
from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from study.shared.tables import read_csv_rows
from study.shared.errors import InputError, Problem
from study.run.results import OUTCOMES
from study.shared.study_kinds import KINDS, STUDY_KIND_NAMES, StudyKind
OPTIONAL_JSON = ("fit", "thresholds", "passability", "verification", "assumptions")
#: Columns of table.csv and test.csv that are text, not numbers.
TEXT_COLUMNS = ("outcome", "reason", "run_key")


@dataclass
class Run:
    """One row of table.csv or test.csv: numbers (None where the cell is empty) and texts."""

    point: str
    values: dict[str, float | None]
    outcome: str
    reason: str
    run_key: str

    @property
    def completed(self) -> bool:
        """True when the run completed (failed and not_passed runs are marked in every table)."""
        return self.outcome == "completed"


@dataclass
class StudyData:
    """Everything the report shows of one study folder."""

    directory: Path
    meta: dict[str, Any]
    columns: list[str]
    train: list[Run]
    test: list[Run]
    fit: dict | None = None
    thresholds: dict | None = None
    passability: dict | None = None
    verification: list | None = None
    assumptions: list | None = None
    summaries: dict[str, dict] = field(default_factory=dict)
    scenarios: dict[str, dict] = field(default_factory=dict)
    responses_json: dict[str, dict] = field(default_factory=dict)
    file_hashes: dict[str, str] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)

    @property
    def name(self) -> str:
        """The study's name (study.json ``name``)."""
        return str(self.meta["name"])

    @property
    def study_type(self) -> str:
        """The name of the study's kind: ``road``, ``trench``, ``wall``, ``half_round``, ``trapezoid``
        or ``other``."""
        return str(self.meta["study_type"])

    @property
    def kind(self) -> StudyKind:
        """The study's kind (study.shared.study_kinds): its tables, labels and threshold speeds."""
        return KINDS[self.study_type]

    @property
    def variables(self) -> list[str]:
        """Design variable names, in study.json order."""
        return [str(v["name"]) for v in self.meta["variables"]]

    @property
    def responses(self) -> list[str]:
        """Responses of the study that table.csv has a column for, in study.json order."""
        return [r for r in self.meta["responses"] if r in self.columns]

    def run_dir(self, run: Run) -> Path:
        """The folder of a run (``runs/<run_key>``)."""
        return self.directory / "runs" / run.run_key

    @property
    def title(self) -> str:
        """Report title: study.json ``report.title`` when given, else the name."""
        report = self.meta.get("report")
        return (report.get("title") if isinstance(report, dict) else None) or self.name


def load_study_dir(directory: str | Path) -> StudyData:
    """Read a study folder; raise InputError listing every problem found."""
    d = Path(directory)
    if not d.is_dir():
        raise InputError(Problem(str(d), 0, 0, "", "study folder not found"))
    problems: list[Problem] = []
    meta = _read_meta(d / "study.json", problems)
    if meta is None:
        raise InputError(problems)
    columns, train = _read_table(d / "table.csv", meta, problems, required=True)
    _, test = _read_table(d / "test.csv", meta, problems, required=False)
    optional = {name: _read_json(d / f"{name}.json", problems) for name in OPTIONAL_JSON}
    _check_optional(d, optional, problems)
    if problems:
        raise InputError(problems)
    data = StudyData(d, meta, columns, train, test, **optional)
    data.file_hashes = {p.name: _sha256(p) for p in sorted(d.iterdir()) if p.is_file()
                        and p.suffix in (".json", ".csv", ".yaml", ".yml")}
    _read_summaries(data)
    return data


def _read_meta(path: Path, problems: list[Problem]) -> dict | None:
    if not path.is_file():
        problems.append(Problem(str(path), 0, 0, "", "study.json not found: not a study folder"))
        return None
    text = path.read_text(encoding="utf-8")
    meta = _parse_json(path, text, problems)
    if meta is None:
        return None
    if not isinstance(meta, dict):
        problems.append(Problem(str(path), 1, 1, "", "must be a JSON object"))
        return None
    before = len(problems)
    for key, kind in (("name", str), ("study_type", str), ("variables", list), ("responses", list)):
        if key not in meta:
            problems.append(Problem(str(path), 0, 0, key, "required field missing"))
        elif not isinstance(meta[key], kind):
            problems.append(_at(path, text, key, f"must be a {kind.__name__}"))
    if isinstance(meta.get("study_type"), str) and meta["study_type"] not in KINDS:
        problems.append(_at(path, text, "study_type",
                            f"{meta['study_type']!r} is not one of {', '.join(STUDY_KIND_NAMES)}"))
    for i, var in enumerate(meta.get("variables") or []):
        if not isinstance(var, dict) or not isinstance(var.get("name"), str):
            problems.append(_at(path, text, "variables", f"variables[{i}] needs a 'name' string",
                                f"variables.{i}.name"))
    for i, resp in enumerate(meta.get("responses") or []):
        if not isinstance(resp, str):
            problems.append(_at(path, text, "responses", f"responses[{i}] must be a string", f"responses.{i}"))
    return meta if len(problems) == before else None


def _read_table(path: Path, meta: dict, problems: list[Problem], required: bool) -> tuple[list[str], list[Run]]:
    if not path.is_file():
        if required:
            problems.append(Problem(str(path), 0, 0, "",
                                    f"{path.name} not found (the study table of the training points)"))
        return [], []
    try:
        header, records = read_csv_rows(path)
    except InputError as exc:
        problems.extend(exc.problems)
        return [], []
    needed = ["point", *(v["name"] for v in meta["variables"]), "outcome"]
    missing = [c for c in needed if c not in header]
    if missing:
        problems.append(Problem(str(path), 1, 1, "header", f"missing column(s): {', '.join(missing)}"))
        return header, []
    runs = []
    for line, row, _ in records:
        run = _parse_row(path, line, header, row, problems)
        if run is not None:
            runs.append(run)
    return header, runs


def _parse_row(path: Path, line: int, header: list[str], row: list[str], problems: list[Problem]) -> Run | None:
    if len(row) != len(header):
        problems.append(Problem(str(path), line, 1, "", f"{len(row)} cells, the header has {len(header)}"))
        return None
    cells = dict(zip(header, (c.strip() for c in row)))
    values: dict[str, float | None] = {}
    for index, name in enumerate(header):
        if name in TEXT_COLUMNS or name == "point":
            continue
        text = cells[name]
        try:
            number = float(text) if text else None
        except ValueError:
            number = None
        if text and (number is None or not math.isfinite(number)):
            col = sum(len(c) + 1 for c in row[:index]) + 1
            problems.append(Problem(str(path), line, col, name, f"{text!r} is not a finite number"))
        values[name] = number
    outcome = cells["outcome"]
    if outcome not in OUTCOMES:
        col = sum(len(c) + 1 for c in row[:header.index("outcome")]) + 1
        problems.append(Problem(str(path), line, col, "outcome", f"{outcome!r} is not one of {', '.join(OUTCOMES)}"))
    return Run(point=cells["point"], values=values, outcome=outcome, reason=cells.get("reason", ""),
               run_key=cells.get("run_key", ""))


def _read_json(path: Path, problems: list[Problem]) -> Any:
    if not path.is_file():
        return None
    return _parse_json(path, path.read_text(encoding="utf-8"), problems)


def _parse_json(path: Path, text: str, problems: list[Problem]) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        problems.append(Problem(str(path), exc.lineno, exc.colno, "", f"malformed JSON: {exc.msg}"))
        return None


def _check_optional(d: Path, optional: dict, problems: list[Problem]) -> None:
    """Check the shape of the optional files that the tables index into."""
    expected = {"fit": dict, "thresholds": dict, "passability": dict, "verification": list, "assumptions": list}
    for name, value in optional.items():
        if value is not None and not isinstance(value, expected[name]):
            problems.append(Problem(str(d / f"{name}.json"), 1, 1, "", f"must be a JSON {expected[name].__name__}"))
            optional[name] = None
    fit = optional["fit"]
    if fit is not None:
        if not isinstance(fit.get("responses"), dict):
            problems.append(Problem(str(d / "fit.json"), 0, 0, "responses", "must be an object {response: {...}}"))
        else:
            for resp, entry in fit["responses"].items():
                for i, surface in enumerate(surfaces_of(entry)):
                    message = _surface_problem(surface)
                    if message:
                        problems.append(Problem(str(d / "fit.json"), 0, 0, f"responses.{resp}.surface[{i}]", message))
    thresholds = optional["thresholds"]
    if thresholds is not None:
        if thresholds.get("kind") not in ("ride", "obstacle"):
            problems.append(Problem(str(d / "thresholds.json"), 0, 0, "kind", "must be 'ride' or 'obstacle'"))
        if not isinstance(thresholds.get("rows"), list):
            problems.append(Problem(str(d / "thresholds.json"), 0, 0, "rows", "must be a list"))
    for i, case in enumerate(optional["verification"] or []):
        if not isinstance(case, dict) or not isinstance(case.get("channels"), dict):
            problems.append(Problem(str(d / "verification.json"), 0, 0, f"[{i}].channels",
                                    "each case needs a 'channels' object"))
    for i, item in enumerate(optional["assumptions"] or []):
        if not isinstance(item, dict) or "name" not in item:
            problems.append(Problem(str(d / "assumptions.json"), 0, 0, f"[{i}].name", "each assumption needs a 'name'"))


def surfaces_of(entry: Any) -> list[dict]:
    """The response surfaces of one fit.json response: ``surface`` (one or a list) or ``surfaces``
    (``{model: surface}``), each a dict with ``model``, ``x1``, ``x2`` and ``z``."""
    if not isinstance(entry, dict):
        return []
    found = entry.get("surface")
    surfaces = found if isinstance(found, list) else ([found] if isinstance(found, dict) else [])
    extra = entry.get("surfaces")
    if isinstance(extra, dict):
        surfaces += [dict(s, model=s.get("model", m)) for m, s in extra.items() if isinstance(s, dict)]
    return surfaces


def _surface_problem(surface: dict) -> str:
    x1, x2, z = surface.get("x1"), surface.get("x2"), surface.get("z")
    if not (isinstance(x1, list) and isinstance(x2, list) and isinstance(z, list)):
        return "needs lists x1, x2 and z"
    if len(z) != len(x2) or any(not isinstance(row, list) or len(row) != len(x1) for row in z):
        return f"z must have len(x2) = {len(x2)} rows of len(x1) = {len(x1)} values"
    return ""


def _read_summaries(data: StudyData) -> None:
    """Read runs/<key>/summary.json, scenario.json (the run as simulated: length, step, seed) and
    responses.json (every index of the run, e.g. the hull and wheel-load peaks) of every run; an
    unreadable one is noted, not fatal."""
    for name, store in (("summary.json", data.summaries), ("scenario.json", data.scenarios),
                        ("responses.json", data.responses_json)):
        for run in [*data.train, *data.test]:
            path = data.directory / "runs" / run.run_key / name
            if not run.run_key or run.run_key in store or not path.is_file():
                continue
            try:
                store[run.run_key] = json.loads(path.read_text(encoding="utf-8"))
            except (OSError, json.JSONDecodeError) as exc:
                data.notes.append(f"{path}: unreadable {name}, not used ({exc})")


def _at(path: Path, text: str, key: str, message: str, field_path: str | None = None) -> Problem:
    """A problem located at the first occurrence of ``"key"`` in the JSON text (0 when absent)."""
    offset = text.find(f'"{key}"')
    if offset < 0:
        return Problem(str(path), 0, 0, field_path or key, message)
    line = text.count("\n", 0, offset) + 1
    col = offset - (text.rfind("\n", 0, offset) + 1) + 1
    return Problem(str(path), line, col, field_path or key, message)


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()
