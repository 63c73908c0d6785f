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
"""
from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from study import MODEL_VERSION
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
    """The finished run's record, or None when the run has not finished (no readable record,
    or a record of another key)."""
    try:
        record = json.loads((Path(folder) / RECORD_FILE).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(record, dict) or record.get("run_key") != key:
        return None
    return record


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
