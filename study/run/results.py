"""The result of one simulation run: signals, a summary and an outcome.

A ``RunResult`` is plain data (numpy arrays, floats, strings): picklable, written to and read from
a run folder, and all that code downstream of the simulation ever sees. No Exudyn here.

Timeseries channel names carry their unit (``_s``, ``_m``, ``_mps``, ``_mps2``, ``_rad``, ``_n``,
``_nm``); ``time_s`` is the common time base, uniformly sampled. Channels a complete vehicle run
provides:

- ``time_s``; ``speed_mps`` (hull forward speed), ``vehicle_speed_mps`` (whole vehicle's centre of mass);
- ``driver_ax_mps2``, ``driver_ay_mps2``, ``driver_az_mps2``; ``gunner_ax_mps2`` .. ``gunner_az_mps2``:
  seat accelerations in the hull frame, gravity excluded;
- ``hull_az_mps2`` (centre of mass, vertical, gravity excluded), ``pitch_rad``, ``roll_rad``;
- ``travel_wheel1_m``: dynamic travel of the left first road wheel (paper's definition);
- ``hull_lateral_m``, ``track_slip``, ``load_wheel{i}_{left|right}_n`` and
  ``sprocket_torque_{left|right}_nm``.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from study.shared.files import atomic_write, write_json

OUTCOMES = ("completed", "failed", "not_passed")


@dataclass
class RunResult:
    """One run: ``outcome`` in OUTCOMES, a human-readable ``reason`` (empty when completed),
    ``timeseries`` (channel name -> 1-D array, all of one length) and ``summary`` (JSON-able)."""

    outcome: str
    reason: str = ""
    timeseries: dict[str, np.ndarray] = field(default_factory=dict)
    summary: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self):
        if self.outcome not in OUTCOMES:
            raise ValueError(f"outcome must be one of {OUTCOMES}, not {self.outcome!r}")

    def write(self, directory: str | os.PathLike) -> None:
        """Write ``timeseries.csv`` and ``summary.json`` into ``directory``, each atomically."""
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        summary = dict(self.summary, outcome=self.outcome, reason=self.reason)
        if self.timeseries:
            names = list(self.timeseries)
            data = np.column_stack([np.asarray(self.timeseries[n], dtype=float) for n in names])
            atomic_write(d / "timeseries.csv",
                         lambda f: np.savetxt(f, data, delimiter=",", header=",".join(names),
                                              comments="", fmt="%.9g"))
        write_json(d / "summary.json", _jsonable(summary))

    @classmethod
    def read(cls, directory: str | os.PathLike) -> "RunResult":
        """Read a run folder written by :meth:`write`."""
        d = Path(directory)
        summary = json.loads((d / "summary.json").read_text())
        from study.shared.tables import read_timeseries

        csv = d / "timeseries.csv"
        ts = read_timeseries(csv) if csv.exists() else {}
        return cls(outcome=summary.get("outcome", "failed"), reason=summary.get("reason", ""),
                   timeseries=ts, summary=summary)


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.generic):
        return _jsonable(obj.item())
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj

