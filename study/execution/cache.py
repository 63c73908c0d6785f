"""The run cache: one folder per run, named by the run's content, reused while the content stays.

A run's key is the sha256 of the canonical JSON (sorted keys, no spaces) of::

    {"scenario": <resolved RunScenario, model_dump(mode="json")>,
     "evaluation": <evaluation settings, e.g. {"start_s": 0.5}>,
     "model_version": study.MODEL_VERSION}

so any change in the resolved scenario (its ``name`` and ``description`` texts and the vehicle's
included), in the evaluation window or in the model version gives a new run, and nothing else
does. The folder is ``runs/<first 16 hex digits of the key>/`` and holds:

- ``scenario.json``: the resolved scenario (what was simulated);
- ``run.log``: the run's log;
- ``timeseries.csv``, ``summary.json``: the :class:`~study.run.results.RunResult`;
- ``responses.json``: the run record, written atomically and LAST: its presence (with the full
  key inside) is what marks a finished run. Keys: ``run_key``, ``outcome``, ``reason``,
  ``responses`` (name -> float; only the responses computed), ``wall_time_s``,
  ``model_version``, ``finished_utc``.

Derived caches are not trusted blindly: a record that does not read is an unfinished run (run
again), and a settled state (``<study>/settled/*.npz``, :mod:`study.vehicle.settled`) that does not
load is removed by :func:`discard_unreadable_settled`, so the runs that need it settle again
instead of failing on it.
"""
from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from study import MODEL_VERSION
from study.run.results import OUTCOMES
from study.shared.files import write_json

SCENARIO_FILE = "scenario.json"
RECORD_FILE = "responses.json"
LOG_FILE = "run.log"
#: What :meth:`study.run.results.RunResult.write` writes.
RESULT_FILES = ("timeseries.csv", "summary.json")

#: Hex digits of the key used as the folder name (64 bits).
FOLDER_KEY_LENGTH = 16


def canonical_json(obj: Any) -> str:
    """JSON with sorted keys and no whitespace; NaN and infinity are refused."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=True, allow_nan=False)


def run_key(scenario: dict, evaluation: dict, model_version: str = MODEL_VERSION) -> str:
    """The full sha256 hex key of one run (see the module docstring)."""
    payload = {"scenario": physical_content(scenario), "evaluation": evaluation, "model_version": model_version}
    return hashlib.sha256(canonical_json(payload).encode("ascii")).hexdigest()


#: Keys that name or describe a scenario or vehicle without changing its physics: left out of the key,
#: so fixing a typo in a description does not rerun a study.
DESCRIPTIVE_KEYS = ("name", "description")


def physical_content(scenario: dict) -> dict:
    """The scenario without its descriptive texts (top level and vehicle)."""
    content = {k: v for k, v in scenario.items() if k not in DESCRIPTIVE_KEYS}
    if isinstance(content.get("vehicle"), dict):
        content["vehicle"] = {k: v for k, v in content["vehicle"].items() if k not in DESCRIPTIVE_KEYS}
    return content


def run_folder(runs_root: str | Path, key: str) -> Path:
    """The folder of the run with full key ``key``: ``runs_root/<key[:16]>``."""
    return Path(runs_root) / key[:FOLDER_KEY_LENGTH]


def read_record(folder: str | Path, key: str) -> dict | None:
    """The finished run's record, or None when the run has not finished: no readable record, a
    record of another key, or one not of the record's shape (an outcome of
    :data:`study.run.results.OUTCOMES`, a text reason, numeric responses), which is run again."""
    try:
        record = json.loads((Path(folder) / RECORD_FILE).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(record, dict) or record.get("run_key") != key:
        return None
    responses = record.get("responses", {})
    if record.get("outcome") not in OUTCOMES or not isinstance(record.get("reason", ""), str) \
            or not isinstance(responses, dict) or not all(_is_number(v) for v in responses.values()) \
            or not (record.get("wall_time_s") is None or _is_number(record["wall_time_s"])):
        return None
    return record


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def write_record(folder: str | Path, record: dict) -> None:
    """Write ``responses.json`` atomically (the finished-run marker)."""
    write_json(Path(folder) / RECORD_FILE, record)


def clear_results(folder: str | Path) -> None:
    """Remove the finished-run marker, then the results, before a run is (re)computed: a rerun
    that fails early leaves no result of the run before it. Only the run that recomputes the
    folder calls it (:func:`study.execution.runner.execute_run` returns a finished run untouched
    unless its driver asked for it to be replaced), and only one driver owns a study folder."""
    for name in (RECORD_FILE, *RESULT_FILES):
        (Path(folder) / name).unlink(missing_ok=True)


def needs_run(record: dict | None, retry_failed: bool = False, force: bool = False) -> bool:
    """Whether a run with this record must be computed: unfinished, forced, or failed and retried."""
    if force or record is None:
        return True
    return retry_failed and record.get("outcome") == "failed"


def discard_unreadable_settled(folder: str | Path) -> list[str]:
    """Remove the settled states in ``folder`` that do not load (truncated, not an ``.npz``, arrays
    or metadata missing, a key that is not the file's); return ``"<file>: <why>"`` for each one.

    A settled state is written atomically (:func:`study.shared.files.atomic_write`), so a file another
    worker is writing is never seen half-written, and removing an unreadable one is always safe:
    the next run of its key settles and stores it again."""
    discarded = []
    for path in sorted(Path(folder).glob("*.npz")):
        why = _settled_problem(path)
        if why:
            path.unlink(missing_ok=True)
            discarded.append(f"{path.name}: {why}")
    return discarded


def _settled_problem(path: Path) -> str:
    """Why the settled state ``path`` does not load ('' when it does)."""
    try:
        with np.load(path, allow_pickle=False) as data:
            meta = json.loads(str(data["meta"]))
            np.asarray(data["q"], dtype=float)
    except Exception as exc:  # noqa: BLE001 (any failure to read makes the file useless: zip, npy, JSON ...)
        return f"unreadable ({type(exc).__name__}: {exc})"
    if not isinstance(meta, dict) or not str(meta.get("key", "")).startswith(path.stem) \
            or not {"controller", "static"} <= set(meta):
        return "not a settled state of its key"
    return ""
