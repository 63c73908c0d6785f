"""Load scenario files safely, validate them, and report every problem as ``file:line:col: field: message``.

YAML is read with ruamel.yaml's round-trip parser, which keeps the line and column of every key,
and constructs only plain mappings, sequences and scalars: a tagged node (``!!python/object`` and
the like) is rejected, so no object is ever built from data.

Before anything is built, the file is checked against limits far above any scenario file's
(:data:`MAX_FILE_BYTES`, :data:`MAX_DEPTH` levels of nesting, :data:`MAX_NODES` values once every
alias is expanded): a file of nested aliases (a "billion laughs") or thousands of brackets is
refused at once with its line and column, instead of hanging or exhausting the stack.
"""
from __future__ import annotations

import copy
import difflib
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable

from pydantic import BaseModel, ValidationError
from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from ruamel.yaml.events import AliasEvent, CollectionEndEvent, CollectionStartEvent, NodeEvent

from study.config.scenario import RunScenario, RunScenarioFile, semantic_problems
from study.config.study_file import StudyFile
from study.config.vehicle import VehicleSpec
from study.shared.errors import InputError, Problem

FILE_KINDS = {"run": RunScenarioFile, "study": StudyFile, "vehicle": VehicleSpec}
#: Largest scenario file read [bytes] (the reference vehicle file is about 20 kB).
MAX_FILE_BYTES = 1_000_000
#: Deepest nesting of mappings and sequences (the shipped files nest 4 levels).
MAX_DEPTH = 50
#: Longest unknown key repeated in a message [characters].
MAX_ECHOED_KEY = 40
#: Most values (scalars, mappings, sequences) in a file with its aliases expanded.
MAX_NODES = 100_000


@dataclass
class SourceDoc:
    """A parsed YAML file: its path, the round-trip data (with positions) and plain data."""

    path: Path
    node: Any

    @property
    def data(self) -> Any:
        return _plain(self.node)

    def walk(self, loc: Iterable[Any]) -> tuple[tuple[int, int], list[Any]]:
        """Follow ``loc`` down the file: the 1-based (line, col) of its deepest part present in the
        file ((1, 1) if none) and the parts that name real keys or indices.

        Elements of ``loc`` that are not keys of the file (pydantic's union tags such as
        ``'trench'`` in ``('terrain', 'trench', 'width_m')``) are skipped; a final element that is
        not in the file (a missing or unknown key) is still part of the field path.
        """
        loc = list(loc)
        node, pos, keys = self.node, (0, 0), []
        for i, part in enumerate(loc):
            if isinstance(node, CommentedMap) and part in node:
                pos, node = node.lc.key(part), node[part]
            elif isinstance(node, CommentedSeq) and isinstance(part, int) and 0 <= part < len(node):
                pos, node = node.lc.item(part), node[part]
            elif i < len(loc) - 1:
                continue
            keys.append(part)
        return (pos[0] + 1, pos[1] + 1), keys

    def locate(self, loc: Iterable[Any]) -> tuple[int, int]:
        """1-based (line, col) of the deepest part of ``loc`` present in the file (see :meth:`walk`)."""
        return self.walk(loc)[0]

    def problem(self, field: str, message: str) -> Problem:
        """A problem at a dotted field path (``"terrain.width_m"``)."""
        loc = [int(p) if p.isdigit() else p for p in field.split(".")] if field else []
        line, col = self.locate(loc)
        return Problem(str(self.path), line, col, field, message)


def is_file(path: Path) -> bool:
    """Whether ``path`` names a readable-looking regular file; a name the system cannot even look
    up (too long, a NUL byte in it) is no file either, not an exception."""
    try:
        return path.is_file()
    except (OSError, ValueError):
        return False


def read_yaml(path: str | Path) -> SourceDoc:
    """Parse a YAML file; a missing file, a syntax error or a tag is an :class:`InputError`."""
    p = Path(path)
    if not is_file(p):
        raise InputError(Problem(str(p), 0, 0, "", "file not found"))
    if p.suffix.lower() not in (".yaml", ".yml"):
        raise InputError(Problem(str(p), 0, 0, "", "not a scenario file: the name must end in .yaml or .yml"))
    try:
        size = p.stat().st_size
        if size > MAX_FILE_BYTES:
            raise InputError(Problem(str(p), 0, 0, "", f"file of {size} bytes: larger than the "
                                                        f"{MAX_FILE_BYTES} bytes a scenario file may have"))
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(Problem(str(p), 0, 0, "", f"not a UTF-8 text file ({exc.reason})")) from None
    except OSError as exc:
        raise InputError(Problem(str(p), 0, 0, "", f"cannot read the file: {exc.strerror or exc}")) from None
    yaml = YAML(typ="rt", pure=True)
    try:
        _check_size(yaml, text, str(p))
        node = yaml.load(text)
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark else (0, 0)
        raise InputError(Problem(str(p), line, col, "", f"YAML syntax error: {exc.problem or exc}")) from None
    except YAMLError as exc:  # a character YAML does not allow (NUL, ESC, ...)
        position = getattr(exc, "position", None)
        line, col = _line_col(text, position) if isinstance(position, int) else (0, 0)
        reason = getattr(exc, "reason", None) or "not readable as YAML"
        character = getattr(exc, "character", None)
        if isinstance(character, str) and len(character) == 1:
            character = ord(character)
        what = f" (character {character:#06x})" if isinstance(character, int) else ""
        raise InputError(Problem(str(p), line, col, "", f"{reason}{what}")) from None
    doc = SourceDoc(p, node)
    tagged = list(_tagged_nodes(node, ()))
    if tagged:
        raise InputError([doc.problem(".".join(map(str, loc)), f"YAML tag {tag!r} is not allowed (plain data only)")
                          for loc, tag in tagged])
    if not isinstance(node, CommentedMap):
        raise InputError(Problem(str(p), 1, 1, "", "expected a mapping of keys at the top level"))
    return doc


def _check_size(yaml: YAML, text: str, path: str) -> None:
    """Refuse, from the event stream alone (nothing built), nesting deeper than :data:`MAX_DEPTH`
    and more than :data:`MAX_NODES` values once the aliases are expanded."""
    sizes: list[int] = [0]  # values counted so far in each open collection, outermost first
    anchors: dict[str, int] = {}  # anchor -> values of its node, expanded
    open_anchors: list[str | None] = []
    for event in yaml.parse(text):
        if isinstance(event, AliasEvent):
            if event.anchor not in anchors:
                raise _limit(path, event, f"alias *{event.anchor} refers to a node that holds it (a loop)")
            sizes[-1] += anchors[event.anchor]
        elif isinstance(event, CollectionStartEvent):
            if len(sizes) > MAX_DEPTH:
                raise _limit(path, event, f"nested more than {MAX_DEPTH} levels deep")
            sizes.append(1)
            open_anchors.append(event.anchor)
        elif isinstance(event, CollectionEndEvent):
            size, anchor = sizes.pop(), open_anchors.pop()
            if anchor is not None:
                anchors[anchor] = size
            sizes[-1] += size
        elif isinstance(event, NodeEvent):  # a scalar
            if event.anchor is not None:
                anchors[event.anchor] = 1
            sizes[-1] += 1
        if sizes[-1] > MAX_NODES or sum(sizes) > MAX_NODES:
            raise _limit(path, event, f"more than {MAX_NODES} values with the aliases expanded")


def _limit(path: str, event: Any, message: str) -> InputError:
    mark = event.start_mark
    return InputError(Problem(path, mark.line + 1, mark.column + 1, "", f"refused: {message}"))


def _line_col(text: str, position: int) -> tuple[int, int]:
    """1-based line and column of character ``position`` of ``text``."""
    before = text[:position]
    return before.count("\n") + 1, position - (before.rfind("\n") + 1) + 1


def validate(model: type[BaseModel], doc: SourceDoc, data: Any | None = None) -> BaseModel:
    """Validate ``data`` (default: the whole file) against ``model``; every error becomes a Problem."""
    try:
        return model.model_validate(doc.data if data is None else data)
    except ValidationError as exc:
        raise InputError([_problem_from_error(model, doc, err) for err in exc.errors()]) from None


def file_kind(doc: SourceDoc) -> str:
    """The kind of a scenario file: its ``kind`` key, else ``vehicle`` when it has no ``kind``."""
    kind = doc.node.get("kind", "vehicle")
    if not isinstance(kind, str) or kind not in FILE_KINDS:
        raise InputError(doc.problem("kind", f"unknown file kind {kind!r}; expected one of {', '.join(FILE_KINDS)}"))
    return kind


def load_vehicle(path: str | Path) -> VehicleSpec:
    """Load and validate a vehicle file."""
    doc = read_yaml(path)
    return validate(VehicleSpec, doc)


def load_run_file(path: str | Path) -> tuple[RunScenarioFile, SourceDoc]:
    """Load and validate a run scenario file without resolving its vehicle."""
    doc = read_yaml(path)
    return validate(RunScenarioFile, doc), doc


def resolve_vehicle(run_file: RunScenarioFile, doc: SourceDoc) -> VehicleSpec:
    """Load the vehicle file a run file names (path relative to the run file)."""
    vehicle_path = doc.path.parent / run_file.vehicle
    if not is_file(vehicle_path):
        raise InputError(doc.problem("vehicle", f"vehicle file not found: {vehicle_path}"))
    return load_vehicle(vehicle_path)


def resolve_run(run_file: RunScenarioFile, doc: SourceDoc, overrides: dict[str, Any] | None = None,
                vehicle: VehicleSpec | None = None) -> RunScenario:
    """Resolve a run file: load its vehicle (unless given), apply dotted-path overrides."""
    if vehicle is None:
        vehicle = resolve_vehicle(run_file, doc)
    data = run_file.model_dump(exclude={"vehicle"}, exclude_unset=False)
    for dotted, value in (overrides or {}).items():
        set_dotted(data, dotted, value)
    data["vehicle"] = vehicle.model_dump()
    try:
        run = RunScenario.model_validate(data)
    except ValidationError as exc:
        problems = [_problem_from_error(RunScenario, doc, err) for err in exc.errors()]
        if overrides:
            for problem in problems:
                problem.message += f" (after overrides {overrides})"
        raise InputError(problems) from None
    problems = [doc.problem(field, message + (f" (after overrides {overrides})" if overrides else ""))
                for field, message in semantic_problems(run)]
    if problems:
        raise InputError(problems)
    return run


def load_run_scenario(path: str | Path) -> RunScenario:
    """Load, validate and resolve a run scenario file."""
    run_file, doc = load_run_file(path)
    return resolve_run(run_file, doc)


@dataclass
class LoadedStudy:
    """A validated study file with its base run scenario, ready to make runs from design points."""

    study: StudyFile
    doc: SourceDoc
    base: RunScenarioFile
    base_doc: SourceDoc
    vehicle: VehicleSpec

    def scenario_for(self, point: dict[str, float]) -> RunScenario:
        """The run scenario of one design point (``{variable name: value}``)."""
        by_name = {v.name: v.path for v in self.study.variables}
        return resolve_run(self.base, self.base_doc, {by_name[k]: float(v) for k, v in point.items()},
                           vehicle=self.vehicle)


def load_study(path: str | Path) -> LoadedStudy:
    """Load a study file and its base run scenario; check that every variable path exists in it."""
    doc = read_yaml(path)
    study = validate(StudyFile, doc)
    base_path = doc.path.parent / study.base
    if not is_file(base_path):
        raise InputError(doc.problem("base", f"base run scenario not found: {base_path}"))
    base, base_doc = load_run_file(base_path)
    loaded = LoadedStudy(study, doc, base, base_doc, resolve_vehicle(base, base_doc))
    base_data = base.model_dump()
    problems = []
    for i, var in enumerate(study.variables):
        try:
            get_dotted(base_data, var.path)
        except KeyError:
            problems.append(doc.problem(f"variables.{i}.path",
                                        f"{var.path!r} is not a field of the base scenario {base_path.name}"))
    if problems:
        raise InputError(problems)
    # resolve the corners of the design space once: a bad range (a negative speed, a width the
    # terrain model refuses) is reported now, at the variable, not in the middle of a study
    for i, var in enumerate(study.variables):
        for bound in ("min", "max"):
            try:
                loaded.scenario_for({var.name: getattr(var, bound)})
            except InputError as exc:
                problems.append(doc.problem(f"variables.{i}.{bound}",
                                            f"value {getattr(var, bound)} gives an invalid run: "
                                            + "; ".join(p.message for p in exc.problems)))
    if problems:
        raise InputError(problems)
    return loaded


def validate_file(path: str | Path) -> str:
    """Validate any scenario file by its kind, resolving references; return the kind."""
    doc = read_yaml(path)
    kind = file_kind(doc)
    if kind == "run":
        resolve_run(validate(RunScenarioFile, doc), doc)
    elif kind == "study":
        load_study(path)
    else:
        validate(VehicleSpec, doc)
    return kind


def get_dotted(data: dict, dotted: str) -> Any:
    node = data
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            raise KeyError(dotted)
        node = node[part]
    return node


def set_dotted(data: dict, dotted: str, value: Any) -> None:
    parts = dotted.split(".")
    node = data
    for part in parts[:-1]:
        node = node.setdefault(part, {})
    node[parts[-1]] = value


def _plain(node: Any) -> Any:
    if isinstance(node, dict):
        return {str(k): _plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_plain(v) for v in node]
    return copy.copy(node)


_PLAIN_TAGS = {f"tag:yaml.org,2002:{t}" for t in ("str", "int", "float", "bool", "null", "map", "seq")}


def _tagged_nodes(node: Any, loc: tuple):
    """(loc, tag) of every node carrying an explicit tag other than the plain core types."""
    tag = getattr(node, "tag", None)
    tag_value = getattr(tag, "value", tag) if tag is not None else None
    if isinstance(tag_value, str) and tag_value not in _PLAIN_TAGS:
        yield loc, tag_value
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _tagged_nodes(v, loc + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _tagged_nodes(v, loc + (i,))


def _problem_from_error(model: type[BaseModel], doc: SourceDoc, err: dict) -> Problem:
    loc = tuple(err["loc"])
    (line, col), keys = doc.walk(loc)
    field = ".".join(_short(str(p)) for p in keys)
    message = err["msg"]
    if err["type"] == "extra_forbidden":
        name = _short(str(loc[-1]))
        allowed = _fields_at(model, loc[:-1])
        guess = difflib.get_close_matches(name, allowed, n=1, cutoff=0.6)
        message = f"unknown key {name!r}" + (f"; did you mean {guess[0]!r}?" if guess else
                                             f"; allowed keys: {', '.join(sorted(allowed))}")
    elif err["type"] == "missing":
        message = "required field is missing"
    elif "input" in err and not isinstance(err["input"], (dict, list)):
        message = f"{message} (got {_short(repr(err['input']))})"
    return Problem(str(doc.path), line, col, field, message)


def _short(text: str) -> str:
    """``text`` cut to :data:`MAX_ECHOED_KEY` characters: a file that is no scenario file (a
    ``vehicle:`` naming some other file) is not printed back line by line."""
    return text if len(text) <= MAX_ECHOED_KEY else text[:MAX_ECHOED_KEY] + "..."


def _fields_at(model: Any, loc: tuple) -> list[str]:
    """Field names of the (nested) model reached by ``loc``; union tags select the member."""
    current = model
    for part in loc:
        if isinstance(part, int):
            continue
        member = _union_member(current, part)
        if member is not None:
            current = member
            continue
        fields = getattr(current, "model_fields", {})
        if part not in fields:
            return []
        current = _model_type(fields[part].annotation)
    return list(getattr(current, "model_fields", {}))


def _model_type(annotation: Any) -> Any:
    """The model class inside Optional[...] / list[...] / Annotated[...]; a Union is returned as is."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _model_type(typing.get_args(annotation)[0])
    if origin in (list, tuple, dict):
        args = typing.get_args(annotation)
        return _model_type(args[-1]) if args else annotation
    if origin is typing.Union:
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        models = [_model_type(a) for a in args]
        models = [m for m in models if isinstance(m, type) and issubclass(m, BaseModel)]
        if len(models) == 1:
            return models[0]
        return annotation
    return annotation


def _union_member(current: Any, tag: Any) -> Any:
    if typing.get_origin(current) is not typing.Union:
        return None
    for member in typing.get_args(current):
        member = _model_type(member)
        fields = getattr(member, "model_fields", {})
        type_field = fields.get("type")
        if type_field is not None and type_field.default == tag:
            return member
    return None
