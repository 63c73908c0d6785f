"""Run a study: every design point and test point becomes a cached run; then the tables.

Study folder (``out_dir``)::

    runs/<key>/     one folder per run (see study.execution.cache)
    table.csv       the training points, in design order
    test.csv        the test points, in their drawn order
    study.json      provenance: the study, its source files, seeds, versions, run counts, and
                    status (running | interrupted | stopped | finished)
    study.lock      while a study runs: its driver's pid and host (study.execution.folder)

Both tables have the columns ``point`` (1-based row number), the design variables in study order
(their units in their names), the responses :data:`study.shared.responses.RESPONSE_NAMES` (empty when not computed),
``outcome`` (completed | failed | not_passed), ``reason``, ``wall_time_s`` (the run's time in its
worker [s]) and ``run_key`` (the run's folder name under ``runs/``). Numbers are written with
``repr`` (shortest exact form), so the same study gives byte-identical tables.

Responses are computed for completed runs only, except that a ``not_passed`` run (the vehicle did
not cross the obstacle) keeps its shock peak ``y5_shock_peak_mps2`` up to the failure
(:data:`study.shared.responses.KEPT_WHEN_NOT_PASSED`). A failed
run never has a response.

An adaptive design (``design.method: adaptive``, :mod:`study.execution.adaptive_runs`) runs its
initial design and then one batch after another through the same cache and executor, each batch
chosen from the records before it; ``table.csv`` lists its points in the order chosen, and
``adaptive.json`` holds the design's order, batches, history and threshold curve. Test points are
drawn after the design, away from its points.

Runs are submitted longest simulated time first (so the study ends sooner); the tables keep
design order. Only this process (the driver) writes the tables and ``study.json``; workers write
their own run folders.
"""
from __future__ import annotations

import csv
import functools
import hashlib
import inspect
import io
import json
import logging
import math
import numbers
import platform
import sys
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path
from typing import Any, Callable, Iterator, Protocol

from study import MODEL_VERSION, __version__
from study.config.scenario import RunScenario
from study.config.study_file import StudyFile
from study.design.points import make_design, make_test_points
from study.shared.errors import InputError, Problem
from study.execution.cache import (LOG_FILE, SCENARIO_FILE, clear_results, needs_run, read_record, run_folder,
                                   run_key, write_record)
from study.execution.executors import ExecutorLost, Task, make_backend, run_tasks
from study.execution.adaptive_runs import ADAPTIVE_JSON
from study.execution.progress import StudyProgress
from study.execution.folder import FolderLock, check_same_study, remove_stale_derived
from study.shared.files import open_no_follow, write_json, write_text
from study.shared.responses import KEPT_WHEN_NOT_PASSED, RESPONSE_NAMES
from study.run.results import OUTCOMES, RunResult

TABLE_FILE = "table.csv"
TEST_FILE = "test.csv"
STUDY_JSON = "study.json"
RUNS_DIR = "runs"
#: settled states shared by the study's runs (:mod:`study.vehicle.settled`)
SETTLED_DIR = "settled"


#: Distributions whose versions study.json records (absent ones as null).
RECORDED_PACKAGES = ("numpy", "scipy", "exudyn", "scikit-learn", "pydantic", "dask", "distributed")

#: Runs that are not completed listed by :meth:`StudyRunSummary.text`.
MAX_LISTED_FAILURES = 20

SimulateFn = Callable[..., RunResult]
ResponsesFn = Callable[[dict, dict], dict]


class StudyRunError(RuntimeError):
    """The study could not run (simulation or metrics missing, executor lost). Exit code 1."""

    exit_code = 1


class StudySource(Protocol):
    """What :func:`run_study` needs of a study: :class:`~study.config.loader.LoadedStudy` or any
    object with these two members. Optional ``doc.path`` and ``base_doc.path`` (the study file and
    its base run file) are recorded in study.json with their sha256."""

    study: StudyFile

    def scenario_for(self, point: dict[str, float]) -> RunScenario: ...


@dataclass
class StudyRunSummary:
    """What a study run did. Counts are over table rows (training + test points)."""

    study_dir: Path
    training: int
    test: int
    computed: int
    cached: int
    outcomes: dict[str, int]
    failures: list[str] = field(default_factory=list)
    wall_time_s: float = 0.0

    def text(self) -> str:
        counts = ", ".join(f"{self.outcomes.get(o, 0)} {o}" for o in OUTCOMES)
        lines = [f"{self.training} training + {self.test} test points: {counts}; "
                 f"{self.computed} runs computed, {self.cached} from cache, {self.wall_time_s:.1f} s",
                 f"tables: {self.study_dir / TABLE_FILE}, {self.study_dir / TEST_FILE}"]
        lines += [f"  {line}" for line in self.failures[:MAX_LISTED_FAILURES]]
        if len(self.failures) > MAX_LISTED_FAILURES:
            lines.append(f"  ... and {len(self.failures) - MAX_LISTED_FAILURES} more (see the tables)")
        return "\n".join(lines)


@dataclass
class _Run:
    """One planned run: its key, folder and scenario, and ``where`` it stands (table, point, design
    values) for the progress lines."""

    key: str
    folder: Path
    scenario: RunScenario
    where: str = ""


#: How the progress lines name the point of a table (an adaptive design's batches are not numbered).
POINT_NAMES = {"training": "training point", "test": "test point", "batch": "design point"}


def _owning_the_folder(run: Callable[..., StudyRunSummary]) -> Callable[..., StudyRunSummary]:
    """Run ``run`` holding the study folder's lock, after checking that the folder holds no other
    study (unless ``force``): see :mod:`study.execution.folder`."""
    signature = inspect.signature(run)

    @functools.wraps(run)
    def owning(*args, **kwargs) -> StudyRunSummary:
        bound = signature.bind(*args, **kwargs)
        bound.apply_defaults()
        with FolderLock(bound.arguments["out_dir"]):
            check_same_study(bound.arguments["out_dir"], bound.arguments["loaded"].study.name,
                             bound.arguments["force"])
            return run(*args, **kwargs)

    return owning


@_owning_the_folder
def run_study(loaded: StudySource, out_dir: str | Path, executor: str = "processes", jobs: int | None = None,
              dask_address: str | None = None, simulate_fn: SimulateFn | None = None,
              responses_fn: ResponsesFn | None = None, retry_failed: bool = False, force: bool = False,
              progress: bool = True) -> StudyRunSummary:
    """Run every point of ``loaded.study`` not yet finished in ``out_dir``, then write the tables.

    ``executor``: ``serial``, ``processes`` (``jobs`` workers, default one per core) or ``dask``
    (``dask_address``: ``tcp://HOST:PORT`` or ``local:N``). ``simulate_fn(scenario, progress=False,
    log=logger) -> RunResult`` defaults to :func:`study.run.simulate.simulate`; ``responses_fn(timeseries,
    evaluation) -> {name: value}`` to :func:`metrics_responses`. Both must be module-level
    functions (they are pickled by name). ``retry_failed`` reruns failed runs, ``force`` every run.
    ``progress``: a progress bar on a terminal, else one line per finished run on stdout
    (:mod:`study.execution.progress`).

    The folder is owned by this call (:class:`~study.execution.folder.FolderLock`): a second study
    on it is refused while this one runs, and a folder holding a study of another name is refused
    unless ``force``. A finished run is only ever replaced by the call that recomputes it.

    Raises :class:`~study.shared.errors.InputError` for a point giving an invalid scenario or test points
    that do not fit in the box (before any run), a folder in use or holding another study,
    ``ValueError`` for bad executor arguments, :class:`StudyRunError` when the study cannot run;
    KeyboardInterrupt stops the workers, keeps every finished run and propagates.
    """
    started = time.time()
    study = loaded.study
    out = Path(out_dir)
    backend = make_backend(executor, jobs, dask_address)
    simulate_fn = simulate_fn or _default_simulate(out / SETTLED_DIR)
    responses_fn = responses_fn or _default_responses()
    evaluation = {"start_s": float(study.report.evaluation_start_s)}

    state = _RunState(loaded, out / RUNS_DIR, evaluation, simulate_fn, responses_fn, retry_failed, force)
    adaptive = study.design.method == "adaptive"
    design = None
    if not adaptive:  # every point is known: bad input is reported before anything is written
        training = make_design(study)
        test = _test_points(loaded, training)
        state.plan({"training": training, "test": test})
    provenance = _provenance(loaded, evaluation, started)
    definition = study.model_dump(mode="json", exclude={"kind"})
    definition_before = _read_definition(out / STUDY_JSON, definition)
    if definition_before is not None and definition_before != definition:
        # another study, or this one edited: its tables and what was built on them are not this study's,
        # even if this run is interrupted before writing new ones (the runs stay: they are keyed by content)
        for name in (TABLE_FILE, TEST_FILE, ADAPTIVE_JSON):
            (out / name).unlink(missing_ok=True)
        remove_stale_derived(out, True)
    write_json(out / STUDY_JSON, dict(provenance, status="running", executor=backend.describe()))
    total = study.design.budget + study.test_points.count if adaptive else len(state.runs)
    with StudyProgress(study.name, total, state.records, enabled=progress) as bar:
        state.bar = bar
        try:
            if adaptive:
                from study.execution.adaptive_runs import run_adaptive_design

                design = run_adaptive_design(study, state.evaluate_points(backend))
                training = design.points
                test = _test_points(loaded, training)
                state.plan({"training": training, "test": test})
            state.execute(backend, list(state.runs.values()))
        except (KeyboardInterrupt, ExecutorLost) as exc:
            status = "interrupted" if isinstance(exc, KeyboardInterrupt) else "stopped"
            write_json(out / STUDY_JSON, dict(provenance, status=status, executor=backend.describe(),
                                              runs=_run_counts(state.table_keys(), state.records, state.computed,
                                                               state.fresh)))
            if isinstance(exc, ExecutorLost):
                raise StudyRunError(str(exc)) from exc
            raise

    keys, records = state.keys, state.records
    tables = {TABLE_FILE: _table_text(study, training, keys["training"], records),
              TEST_FILE: _table_text(study, test, keys["test"], records)}
    changed = definition_before != definition or any(
        _read_text(out / name) != text for name, text in tables.items())
    remove_stale_derived(out, changed, getattr(loaded, "vehicle", None))
    for name, text in tables.items():
        write_text(out / name, text)
    if design is not None:
        from study.execution.adaptive_runs import adaptive_document

        write_json(out / ADAPTIVE_JSON, adaptive_document(study, design, keys["training"], records), sort_keys=False)
    counts = _run_counts(state.table_keys(), records, state.computed, state.fresh)
    write_json(out / STUDY_JSON, dict(provenance, status="finished", runs=counts, executor=backend.describe(),
                                      finished=_utc_now(), wall_time_s=round(time.time() - started, 3)))
    outcomes = {o: counts["training"][o] + counts["test"][o] for o in OUTCOMES}
    return StudyRunSummary(out, len(training), len(test), len(state.computed), len(state.runs) - len(state.computed),
                           outcomes, _failure_lines(state.table_keys(), records), time.time() - started)


def _test_points(loaded: StudySource, training: list[dict]) -> list[dict]:
    try:
        return make_test_points(loaded.study, training)
    except ValueError as exc:
        raise InputError(_problem(loaded, "test_points.count", str(exc))) from None


class _RunState:
    """The runs of one call of :func:`run_study`: planned runs by key, their records (None while
    pending), the keys that needed computing (``computed``) and those computed so far (``fresh``)."""

    def __init__(self, loaded: StudySource, runs_root: Path, evaluation: dict, simulate_fn: SimulateFn,
                 responses_fn: ResponsesFn, retry_failed: bool, force: bool):
        self.loaded, self.runs_root, self.evaluation = loaded, runs_root, evaluation
        self.simulate_fn, self.responses_fn = simulate_fn, responses_fn
        self.retry_failed, self.force = retry_failed, force
        self.runs: dict[str, _Run] = {}
        self.records: dict[str, dict | None] = {}
        self.keys: dict[str, list[str]] = {}
        self.computed: set[str] = set()
        self.replaced: set[str] = set()  # finished runs asked to be recomputed (retry_failed, force)
        self.fresh: set[str] = set()
        self.bar: StudyProgress | None = None

    def plan(self, tables: dict[str, list[dict]]) -> dict[str, list[str]]:
        """Plan the runs of ``tables`` (name -> points); read the cache of those not planned before."""
        runs, keys = _plan(self.loaded, tables, self.evaluation, self.runs_root)
        for key, run in runs.items():
            if key not in self.runs:
                self.runs[key] = run
                record = read_record(run.folder, key)
                self.records[key] = record
                if needs_run(record, self.retry_failed, self.force):
                    self.computed.add(key)
                    if record is not None:
                        self.replaced.add(key)
                    self.records[key] = None  # pending until recomputed
        self.keys.update(keys)
        return keys

    def execute(self, backend, runs: list[_Run]) -> None:
        """Compute those of ``runs`` that need it and were not computed by this call yet, longest first."""
        todo = [run for run in runs if run.key in self.computed and run.key not in self.fresh]
        todo.sort(key=lambda run: -(run.scenario.settle_s + run.scenario.drive_time_s))
        tasks = [Task(run.key, execute_run, (run.scenario, run.key, str(run.folder), self.evaluation,
                                             self.simulate_fn, self.responses_fn, run.key in self.replaced))
                 for run in todo]

        def on_result(task: Task, record: dict | None, error: str | None) -> None:
            run = self.runs[task.id]
            on_disk = read_record(run.folder, run.key)
            if error is not None and on_disk is not None:
                record = on_disk  # the worker finished the run, then died or lost its connection
            elif on_disk is None:
                record = record or _failure_record(run.key, error)
                _save_record(run, record)  # died worker, or a worker without the shared folder
            self.records[run.key] = record
            self.fresh.add(run.key)
            if self.bar is not None:
                self.bar.update(record, run.where)

        run_tasks(backend, tasks, on_result)

    def table_keys(self) -> dict[str, list[str]]:
        """Each table's keys; while an adaptive design runs, its points so far as the training table."""
        if "training" in self.keys:
            return {"training": self.keys["training"], "test": self.keys.get("test", [])}
        return {"training": self.keys.get("batches", []), "test": []}

    def evaluate_points(self, backend) -> Callable[[list[dict]], list[dict]]:
        """An ``evaluate`` for an adaptive design: each call runs its points through the cache and
        ``backend`` and returns their records, in the order of the points."""
        def evaluate(points: list[dict]) -> list[dict]:
            keys = self.plan({"batch": points})["batch"]
            self.keys["batches"] = self.keys.get("batches", []) + keys
            self.execute(backend, [self.runs[key] for key in keys])
            return [self.records[key] for key in keys]

        return evaluate


def execute_run(scenario: RunScenario, key: str, folder: str, evaluation: dict,
                simulate_fn: SimulateFn, responses_fn: ResponsesFn, replace: bool = False) -> dict:
    """Simulate one run in this (worker) process, write its folder and return its record.

    The worker function of every executor: plain picklable arguments, a small JSON-able return
    (the ``responses.json`` record, see :mod:`study.execution.cache`). An exception from the
    simulation or the response evaluation is a failed run, not an error; KeyboardInterrupt leaves
    the run unfinished (no record). A run already finished in ``folder`` is returned as it is,
    nothing touched (a task run twice: a Dask worker lost after finishing it), unless ``replace``
    (the driver asked for it to be recomputed).
    """
    path = Path(folder)
    if not replace:
        finished = read_record(path, key)
        if finished is not None:
            return finished
    path.mkdir(parents=True, exist_ok=True)
    clear_results(path)
    write_json(path / SCENARIO_FILE, scenario.model_dump(mode="json"))
    start = time.perf_counter()
    with _run_log(path / LOG_FILE) as log:
        log.info("run %s: %s terrain at %s km/h, model %s", key[:16], scenario.terrain.type,
                 scenario.speed_kmh, MODEL_VERSION)
        try:
            result = simulate_fn(scenario, progress=False, log=log)
        except Exception as exc:
            log.exception("the simulation raised")
            result = RunResult("failed", reason=f"simulation raised {type(exc).__name__}: {exc}")
        outcome, reason, responses = _evaluate(result, evaluation, responses_fn, log)
        result.write(path)
        record = _record(key, outcome, reason, responses, time.perf_counter() - start)
        write_record(path, record)
        log.info("finished: %s %s", outcome, reason)
    return record


def metrics_responses(timeseries: dict, evaluation: dict) -> dict[str, float]:
    """The default response function: ``compute_responses(timeseries, ResponseSettings(**evaluation))``
    of :mod:`study.metrics.indices`."""
    from study.metrics.indices import ResponseSettings, compute_responses

    return compute_responses(timeseries, ResponseSettings(**evaluation))


def _default_simulate(settled_dir: Path) -> SimulateFn:
    """:func:`study.run.simulate.simulate` sharing one settled state per key through ``settled_dir``."""
    try:
        from study.run.simulate import simulate
    except ImportError as exc:
        raise StudyRunError(f"the simulation is not available (study.run.simulate: {exc})") from exc
    return functools.partial(simulate, settled_dir=str(settled_dir))


def _default_responses() -> ResponsesFn:
    try:
        import study.metrics.indices  # noqa: F401  (checked here, used in the workers)
    except ImportError as exc:
        raise StudyRunError(f"the ride and shock indices are not available (study.metrics.indices: {exc})") from exc
    return metrics_responses


def _plan(loaded: StudySource, tables: dict[str, list[dict]], evaluation: dict,
          runs_root: Path) -> tuple[dict[str, _Run], dict[str, list[str]]]:
    """The runs of every point (one per distinct key) and each table's keys, row by row."""
    runs: dict[str, _Run] = {}
    keys: dict[str, list[str]] = {}
    for table, points in tables.items():
        keys[table] = []
        for i, point in enumerate(points, start=1):
            scenario = loaded.scenario_for(point)
            key = run_key(scenario.model_dump(mode="json"), evaluation)
            runs.setdefault(key, _Run(key, run_folder(runs_root, key), scenario, _where(table, i, point)))
            keys[table].append(key)
    return runs, keys


def _where(table: str, number: int, point: dict[str, float]) -> str:
    """``training point 2: speed_kmh 27.5, gd_n0_m3 0.00021`` (a batch point is not numbered)."""
    name = POINT_NAMES.get(table, f"{table} point")
    values = ", ".join(f"{k} {float(v):.4g}" for k, v in point.items())
    return f"{name}{'' if table == 'batch' else f' {number}'}: {values}"


def _evaluate(result: RunResult, evaluation: dict, responses_fn: ResponsesFn,
              log: logging.Logger) -> tuple[str, str, dict[str, float]]:
    """(outcome, reason, responses) of a simulation result; only finite numbers are kept."""
    if result.outcome == "failed":
        return "failed", result.reason, {}
    try:
        values = responses_fn(result.timeseries, evaluation)
    except Exception as exc:
        log.exception("the response evaluation raised")
        why = f"response evaluation raised {type(exc).__name__}: {exc}"
        if result.outcome == "completed":
            return "failed", why, {}
        return result.outcome, f"{result.reason}; {why}", {}
    responses = {k: float(v) for k, v in values.items()
                 if isinstance(v, numbers.Real) and math.isfinite(float(v))}
    if result.outcome == "not_passed":
        responses = {k: v for k, v in responses.items() if k in KEPT_WHEN_NOT_PASSED}
    return result.outcome, result.reason, responses


def _record(key: str, outcome: str, reason: str, responses: dict, wall_time_s: float | None) -> dict:
    return {"run_key": key, "outcome": outcome, "reason": reason, "responses": responses,
            "wall_time_s": None if wall_time_s is None else round(wall_time_s, 3),
            "model_version": MODEL_VERSION, "finished_utc": _utc_now()}


def _failure_record(key: str, error: str | None) -> dict:
    return _record(key, "failed", error or "no result", {}, None)


def _save_record(run: _Run, record: dict) -> None:
    """Write a run's record from the driver (scenario.json too, when the worker did not)."""
    run.folder.mkdir(parents=True, exist_ok=True)
    if not (run.folder / SCENARIO_FILE).exists():
        write_json(run.folder / SCENARIO_FILE, run.scenario.model_dump(mode="json"))
    write_record(run.folder, record)


@contextmanager
def _run_log(path: Path) -> Iterator[logging.Logger]:
    """Send the ``study`` loggers' INFO and above to ``path`` while a run executes.

    The handler sits on the package logger, so the model's own loggers (``study.vehicle`` ...)
    land in the run's log too; this assumes one run at a time per process (workers are
    single-threaded).
    """
    stream = open_no_follow(path)
    handler = logging.StreamHandler(stream)
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s"))
    package = logging.getLogger("study")
    level = package.level
    package.addHandler(handler)
    package.setLevel(logging.INFO)
    try:
        yield logging.getLogger("study.run")
    finally:
        package.removeHandler(handler)
        package.setLevel(level)
        handler.close()
        stream.close()


def _read_definition(path: Path, definition: dict) -> dict | None:
    """The fields of ``definition`` (a study file's) as an earlier run recorded them in study.json
    (None: no such file)."""
    try:
        meta = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(meta, dict):
        return None
    return {name: meta.get(name) for name in definition}


def _read_text(path: Path) -> str | None:
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return None


def _table_text(study: StudyFile, points: list[dict], keys: list[str], records: dict[str, dict]) -> str:
    names = [v.name for v in study.variables]
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["point", *names, *RESPONSE_NAMES, "outcome", "reason", "wall_time_s", "run_key"])
    for i, (point, key) in enumerate(zip(points, keys), start=1):
        record = records[key]
        responses = record.get("responses", {})
        writer.writerow([i, *(_number(point[n]) for n in names), *(_number(responses.get(r)) for r in RESPONSE_NAMES),
                         record["outcome"], record.get("reason", ""), _number(record.get("wall_time_s")),
                         run_folder("", key).name])
    return buffer.getvalue()


def _number(x: Any) -> str:
    return "" if x is None else repr(float(x))


def _run_counts(keys: dict[str, list[str]], records: dict[str, dict | None], computed: set[str],
                fresh: set[str]) -> dict:
    """Rows by outcome per table (unfinished rows as ``pending``); unique runs, those computed by
    this call (``fresh``) and those taken from the cache (not in ``computed``)."""
    counts: dict[str, Any] = {}
    for table, table_keys in keys.items():
        by_outcome = dict.fromkeys((*OUTCOMES, "pending"), 0)
        for key in table_keys:
            by_outcome[records[key]["outcome"] if records.get(key) else "pending"] += 1
        counts[table] = by_outcome
    counts["unique_runs"] = len(records)
    counts["computed"] = len(fresh)
    counts["cached"] = len(records) - len(computed)
    return counts


def _failure_lines(keys: dict[str, list[str]], records: dict[str, dict]) -> list[str]:
    lines = []
    for table, table_keys in keys.items():
        for i, key in enumerate(table_keys, start=1):
            record = records[key]
            if record["outcome"] != "completed":
                lines.append(f"{table} point {i}: {record['outcome']}: {record.get('reason', '')}")
    return lines


def _provenance(loaded: StudySource, evaluation: dict, started: float) -> dict:
    """The fixed part of study.json: the study file's fields (``kind`` aside), its source files and
    their sha256, the seeds, the evaluation settings, the versions, the platform and processor. The
    report reads ``name``, ``study_type``, ``variables``, ``responses``, ``design``, ``surrogates``,
    ``report``, ``study_file``, ``study_sha256``, ``created``, ``model_version`` and
    ``package_versions``, and lists the rest in its provenance table."""
    study = loaded.study
    meta = study.model_dump(mode="json", exclude={"kind"})
    for prefix, attr in (("study", "doc"), ("base", "base_doc")):
        path = getattr(getattr(loaded, attr, None), "path", None)
        meta[f"{prefix}_file"] = str(Path(path).resolve()) if path is not None else None
        meta[f"{prefix}_sha256"] = hashlib.sha256(Path(path).read_bytes()).hexdigest() if path is not None else None
    versions = {"python": platform.python_version(), "tracked-ride-workbench": __version__}
    for package in RECORDED_PACKAGES:
        try:
            versions[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            versions[package] = None
    return {**meta, "seeds": {"design": study.design.seed, "test_points": study.test_points.seed},
            "evaluation": evaluation, "model_version": MODEL_VERSION, "package_versions": versions,
            "platform": platform.platform(), "processor": processor_name(), "command": sys.argv,
            "created": datetime.fromtimestamp(started, timezone.utc).isoformat(timespec="seconds"),
            "tables": {"training": TABLE_FILE, "test": TEST_FILE}}


def processor_name(cpuinfo: str = "/proc/cpuinfo") -> str:
    """The CPU the study ran on: the first ``model name`` of ``cpuinfo`` (Linux), else what
    :func:`platform.processor` or :func:`platform.machine` says. Recorded because the same code and
    packages give obstacle runs a few per cent apart on different CPUs (benchmarks/RESULTS.md,
    2026-12-20): two studies that differ in it are not expected to agree to the digit."""
    try:
        with open(cpuinfo, encoding="utf-8", errors="replace") as f:
            for line in f:
                key, _, value = line.partition(":")
                if key.strip() == "model name" and value.strip():
                    return value.strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _problem(loaded: StudySource, field: str, message: str) -> Problem | str:
    """A problem at ``field`` of the study file when its position is known, else the message."""
    doc = getattr(loaded, "doc", None)
    return doc.problem(field, message) if doc is not None else f"{field}: {message}"


def _utc_now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")
