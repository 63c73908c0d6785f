"""Turn the Chrono driver's CSV into input for ``run-study metrics`` and into the figures of a run.

The driver (``m113_driver.cpp``) writes one row per sample from the start of driving: ``time_s``, the
driver's-seat accelerations ``ax_mps2, ay_mps2, az_mps2`` (chassis frame, gravity excluded), the
chassis reference point ``x_m, y_m, z_m``, the chassis centre of mass ``com_x_m, com_z_m``,
``speed_mps``, ``pitch_rad``, ``roll_rad``, the driver inputs and ``load_wheel<i>_<side>_n``.

The workbench measures a road run from where its hull centre of mass starts (x = 0) over the run's
distance or duration. The Chrono vehicle starts further back and gets up to speed on a flat apron,
so its evaluation window is where its centre of mass is on the same stretch: from the sample where
``com_x_m`` reaches 0 for the run's duration, or until ``com_x_m`` reaches the run's distance. The
file written for ``run-study metrics`` keeps the samples before the window (they warm the ISO 2631
filters up, as ``--start-s`` expects) and ends with the window.
"""
from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

#: Columns every driver CSV has (the wheel loads follow).
REQUIRED = ("time_s", "ax_mps2", "ay_mps2", "az_mps2", "x_m", "com_x_m", "com_z_m", "speed_mps",
            "pitch_rad", "roll_rad")
#: Chassis reference point (sprocket axle line) to the rear of the track [m]: idler centre 3.95 m behind
#: it plus the idler radius 0.255 m (Chrono's M113, track_assembly/M113_TrackAssemblySinglePin.cpp:37 and
#: M113_IdlerWheel.cpp:37 of Chrono 10.0.0).
TRACK_REAR_BEHIND_REFERENCE_M = 3.95 + 0.255


@dataclass(frozen=True)
class DriverRecord:
    """A driver CSV as columns: ``columns[name]`` (n,) float arrays; ``path`` where it came from."""

    path: Path
    columns: dict[str, np.ndarray]

    @property
    def time_s(self) -> np.ndarray:
        return self.columns["time_s"]

    def wheel_load_names(self) -> list[str]:
        return [name for name in self.columns if name.startswith("load_wheel")]


@dataclass(frozen=True)
class Window:
    """The evaluation window: sample indices ``first`` .. ``last`` (inclusive) and their times [s]."""

    first: int
    last: int
    start_s: float
    end_s: float

    @property
    def duration_s(self) -> float:
        return self.end_s - self.start_s


def read_driver_csv(path: str | Path) -> DriverRecord:
    """Read a driver CSV; ValueError naming the file if a required column is missing or it has no rows."""
    path = Path(path)
    with path.open(newline="") as handle:
        reader = csv.reader(handle)
        header = next(reader, None)
        rows = [row for row in reader if row]
    if header is None or not rows:
        raise ValueError(f"{path}: no samples (the run ended before driving?)")
    missing = [name for name in REQUIRED if name not in header]
    if missing:
        raise ValueError(f"{path}: missing columns {', '.join(missing)}")
    data = np.array(rows, dtype=float)
    return DriverRecord(path, {name: data[:, i] for i, name in enumerate(header)})


def road_window(record: DriverRecord, distance_m: float | None = None,
                duration_s: float | None = None) -> Window:
    """The samples where the centre of mass drives the run's stretch from x = 0: ``distance_m`` [m] of
    it or ``duration_s`` [s] from reaching it (exactly one). ValueError if the CoM never reaches x = 0
    or the record ends before the window does."""
    if (distance_m is None) == (duration_s is None):
        raise ValueError("give exactly one of distance_m and duration_s")
    com_x, t = record.columns["com_x_m"], record.time_s
    reached = np.nonzero(com_x >= 0.0)[0]
    if len(reached) == 0:
        raise ValueError(f"{record.path}: the centre of mass never reached x = 0 (max {com_x.max():.3g} m)")
    first = int(reached[0])
    if distance_m is not None:
        beyond = np.nonzero(com_x >= distance_m)[0]
        if len(beyond) == 0:
            raise ValueError(f"{record.path}: the run ended at x = {com_x[-1]:.4g} m, before {distance_m:g} m")
        last = int(beyond[0])
    else:
        beyond = np.nonzero(t >= t[first] + duration_s - 1e-9)[0]
        if len(beyond) == 0:
            raise ValueError(f"{record.path}: the run ended {t[-1] - t[first]:.4g} s after x = 0, "
                             f"before {duration_s:g} s")
        last = int(beyond[0])
    return Window(first, last, float(t[first]), float(t[last]))


def write_metrics_input(record: DriverRecord, window: Window, path: str | Path) -> None:
    """Write the samples up to the window's end (time, the three seat accelerations and every other
    column) for ``run-study metrics PATH --start-s window.start_s``."""
    names = list(record.columns)
    data = np.column_stack([record.columns[name][: window.last + 1] for name in names])
    np.savetxt(Path(path), data, delimiter=",", header=",".join(names), comments="", fmt="%.9g")


def window_figures(record: DriverRecord, window: Window, target_speed_mps: float) -> dict[str, float]:
    """Speed hold and attitude over the window, and the mean wheel loads [N] (sums per side)."""
    part = slice(window.first, window.last + 1)
    speed = record.columns["speed_mps"][part]
    figures = {
        "window_start_s": window.start_s,
        "window_s": window.duration_s,
        "mean_speed_mps": float(speed.mean()),
        "speed_error_pct": float(100 * (speed.mean() - target_speed_mps) / target_speed_mps),
        "max_speed_deviation_pct": float(100 * np.max(np.abs(speed - target_speed_mps)) / target_speed_mps),
        "mean_com_z_m": float(record.columns["com_z_m"][part].mean()),
        "rms_pitch_rad": float(np.sqrt(np.mean(record.columns["pitch_rad"][part] ** 2))),
    }
    for name in record.wheel_load_names():
        figures[f"mean_{name}"] = float(record.columns[name][part].mean())
    sides = ("left", "right")
    if all(f"sprocket_{q}_{side}_{u}" in record.columns for side in sides
           for q, u in (("torque", "nm"), ("speed", "radps"))):
        # the power the driveline puts into the tracks [W]; over the mean speed it is the tracks'
        # whole resistance (rolling, internal losses, and the acceleration of a vehicle off its target)
        power = sum(record.columns[f"sprocket_torque_{side}_nm"][part] * record.columns[f"sprocket_speed_{side}_radps"][part]
                    for side in sides)
        figures["mean_sprocket_power_w"] = float(power.mean())
        figures["sprocket_power_over_speed_n"] = float(power.mean() / max(speed.mean(), 1e-9))
    return figures


def static_state(record: DriverRecord) -> dict[str, float]:
    """The first sample (the settled state at the start of driving): CoM height [m], each wheel load
    and their total [N]."""
    state = {"static_com_z_m": float(record.columns["com_z_m"][0]),
             "static_reference_z_m": float(record.columns["z_m"][0]) if "z_m" in record.columns else float("nan")}
    loads = {name: float(record.columns[name][0]) for name in record.wheel_load_names()}
    state.update({f"static_{name}": value for name, value in loads.items()})
    state["static_wheel_load_total_n"] = float(sum(loads.values()))
    return state


def crossing(record: DriverRecord, obstacle_end_m: float, min_final_speed_mps: float = 0.2) -> dict[str, object]:
    """Whether the whole track got past an obstacle ending at ``obstacle_end_m`` [m] and still moved.

    The rear of the track is the idler's rear, :data:`TRACK_REAR_BEHIND_REFERENCE_M` behind the
    chassis reference point."""
    rear = record.columns["x_m"] - TRACK_REAR_BEHIND_REFERENCE_M
    past = float(rear.max() - obstacle_end_m)
    final_speed = float(record.columns["speed_mps"][-1])
    return {"crossed": bool(past > 0 and final_speed > min_final_speed_mps), "past_obstacle_m": past,
            "final_speed_mps": final_speed}
