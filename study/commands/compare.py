"""``run-study compare MEASURED.csv --scenario S.yaml [--out DIR] [--json]``: model verification.

Computes, for a measured accelerometer record and for the simulation of the matching scenario,
per axis the RMS (of the record minus its mean), the dominant frequency (the highest peak of the
Welch PSD at or above 0.5 Hz) and the PSD itself, and the ride and shock indices of
``study.metrics`` (weighted RMS per axis, total value, absorbed power, 30 Hz shock peak). The
case is added to ``DIR/verification.json`` (a case of the same name is replaced), which
``run-study report`` shows as Tables 11-13.

MEASURED.csv has a header row and the columns ``time_s`` (uniformly sampled, at least 250 Hz)
and any of ``ax_mps2``, ``ay_mps2``, ``az_mps2`` (seat accelerations, gravity excluded, as the
simulation's). An axis that the file lacks stays unmeasured (null): nothing is made up.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import math
import sys
from pathlib import Path
from typing import Callable

import numpy as np

from study.shared.channels import SEATS
from study.shared.tables import read_csv_rows
from study.shared.errors import EXIT_OK, EXIT_RUNTIME, InputError, Problem
from study.commands.metrics import MAX_ACCELERATION_MPS2, MAX_TIME_S
from study.shared.files import check_output_dir, write_json

AXES = ("ax_mps2", "ay_mps2", "az_mps2")
WEIGHTINGS = {"ax_mps2": "Wd", "ay_mps2": "Wd", "az_mps2": "Wk"}
MIN_DOMINANT_HZ = 0.5
PSD_MAX_HZ = 80.0
PSD_SEGMENT_S = 4.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("measured", metavar="MEASURED.csv", help="measured accelerations: time_s and ax/ay/az_mps2")
    parser.add_argument("--scenario", required=True, metavar="S.yaml", help="run scenario of the measured test")
    parser.add_argument("--out", metavar="DIR", help="folder of verification.json (default: the measured file's)")
    parser.add_argument("--json", action="store_true", help="print the case as JSON instead of a summary")
    parser.add_argument("--case", metavar="NAME", help="case name (default: the scenario's name)")
    parser.add_argument("--seat", choices=SEATS, default="driver", help="simulated seat to compare with")
    parser.add_argument("--start-s", type=float, default=0.0, metavar="S",
                        help="skip the first S seconds of the measured record and of the simulation's driving "
                             "(its time_s starts at 0 when driving starts, after the settle time)")


def run(args: argparse.Namespace) -> int:
    if not math.isfinite(args.start_s) or args.start_s < 0:
        raise InputError(Problem("--start-s", 0, 0, "start_s", f"must be a finite number >= 0 (got {args.start_s})"))
    out = check_output_dir(Path(args.out) if args.out else Path(args.measured).parent)
    read_verification(out)  # a malformed verification.json is refused now, not after the simulation
    case = compare(Path(args.measured), Path(args.scenario), seat=args.seat, case_name=args.case,
                   start_s=args.start_s)
    if case is None:
        return EXIT_RUNTIME
    path = write_verification(case, out)
    if args.json:
        print(json.dumps(case, indent=2))
    else:
        print(f"{case['case']}: written to {path}")
        for axis, ch in case["channels"].items():
            meas = "not measured" if ch["meas_rms"] is None else _summary(ch["meas_rms"], ch["meas_dominant_hz"])
            print(f"  {axis}: simulated {_summary(ch['sim_rms'], ch['sim_dominant_hz'])}, measured {meas}")
    return EXIT_OK


def _summary(rms_mps2: float | None, dominant_hz: float | None) -> str:
    rms_text = "-" if rms_mps2 is None else f"{rms_mps2:.3f} m/s^2"
    return rms_text + ("" if dominant_hz is None else f" at {dominant_hz:.2f} Hz")


def compare(measured: Path, scenario: Path, *, seat: str = "driver", case_name: str | None = None,
            start_s: float = 0.0, simulate: Callable | None = None,
            load_scenario: Callable | None = None) -> dict | None:
    """The verification case of ``measured`` against the simulation of ``scenario``.

    ``simulate`` (default ``study.run.simulate.simulate``) and ``load_scenario`` (default
    ``study.config.loader.load_run_scenario``) can be injected. Returns None, after saying why on
    stderr, when the simulation fails. The measured record is read and checked (its rate, its
    evaluation window) before anything is simulated. Both windows start ``start_s`` into the
    driving: the simulation's ``time_s`` is 0 when driving starts (settling is not in it), the
    measured record's window starts at its first time plus ``start_s``.
    """
    record = read_measured(measured)
    meas_stats = record_statistics(record["time_s"], {a: v for a, v in record.items() if a in AXES},
                                   float(record["time_s"][0]) + start_s, str(measured))
    if load_scenario is None:
        from study.config.loader import load_run_scenario as load_scenario
    run_scenario = load_scenario(scenario)
    if simulate is None:
        from study.run.simulate import simulate  # imports Exudyn: only when a simulation is asked for
    result = simulate(run_scenario)
    if result.outcome == "failed":
        print(f"{scenario}: the simulation failed ({result.reason}); nothing written", file=sys.stderr)
        return None
    ts = result.timeseries
    sim = {axis: ts[f"{seat}_{axis}"] for axis in AXES if f"{seat}_{axis}" in ts}
    sim_stats = record_statistics(ts["time_s"], sim, start_s)
    return {
        "case": case_name or run_scenario.name,
        "terrain": run_scenario.terrain.type,
        "seat": seat,
        "scenario_file": str(scenario),
        "measured_file": str(measured),
        "measured_sha256": hashlib.sha256(Path(measured).read_bytes()).hexdigest(),
        "simulation_outcome": result.outcome,
        "channels": {axis: _pair_channel(sim_stats["axes"].get(axis), meas_stats["axes"].get(axis)) for axis in AXES},
        "indices": {f"{seat}_{name}": {"sim": sim_stats["indices"].get(name), "meas": meas_stats["indices"].get(name)}
                    for name in sim_stats["indices"]},
        "psd": {axis: {"f_hz": sim_stats["axes"][axis]["f_hz"], "sim": sim_stats["axes"][axis]["psd"],
                       "meas": _psd_on(meas_stats["axes"].get(axis), sim_stats["axes"][axis]["f_hz"])}
                for axis in AXES if axis in sim_stats["axes"]},
    }


def read_measured(path: Path) -> dict[str, np.ndarray]:
    """The columns of a measured CSV as arrays: ``time_s`` and the acceleration axes it has."""
    header, records = read_csv_rows(path, missing="measured file not found")
    if "time_s" not in header or not any(a in header for a in AXES):
        raise InputError(Problem(str(path), 1, 1, "header",
                                 f"needs time_s and at least one of {', '.join(AXES)}; "
                                 f"found {', '.join(header) or 'nothing'}"))
    rows = [(line, row) for line, row, _ in records]
    wanted = [h for h in header if h == "time_s" or h in AXES]
    columns = {h: [] for h in wanted}
    problems = []
    for line, row in rows:
        for h in wanted:
            i = header.index(h)
            text = row[i].strip() if i < len(row) else ""
            try:
                value = float(text)
            except ValueError:
                problems.append(Problem(str(path), line, sum(len(c) + 1 for c in row[:i]) + 1, h,
                                        f"{text!r} is not a number"))
                continue
            if not np.isfinite(value):
                problems.append(Problem(str(path), line, sum(len(c) + 1 for c in row[:i]) + 1, h, "not finite"))
            elif abs(value) > (MAX_TIME_S if h == "time_s" else MAX_ACCELERATION_MPS2):
                problems.append(Problem(str(path), line, sum(len(c) + 1 for c in row[:i]) + 1, h,
                                        f"{text} is beyond the +-"
                                        f"{MAX_TIME_S if h == 'time_s' else MAX_ACCELERATION_MPS2:g} this column may hold"))
            columns[h].append(value)
    if problems:
        raise InputError(problems)
    if len(columns["time_s"]) < 2:
        raise InputError(Problem(str(path), 0, 0, "time_s", "needs at least two samples"))
    return {h: np.asarray(v) for h, v in columns.items()}


def record_statistics(time_s, axes: dict[str, np.ndarray], start_s: float, source: str = "simulation") -> dict:
    """Per axis: RMS about the mean, dominant frequency and PSD (up to 80 Hz) from ``start_s``;
    and the indices of study.metrics (those whose axes are present). Bad time base -> InputError."""
    from study.metrics.absorbed_power import absorbed_power_time
    from study.metrics.indices import axis_weighted_rms, evaluation_window, rms, sample_rate_hz, total_value
    from study.metrics.shock import shock_peak
    from study.metrics.weighting import check_sample_rate

    try:
        fs = sample_rate_hz(time_s)
        check_sample_rate(fs)
        window = evaluation_window(time_s, start_s)
    except ValueError as exc:
        raise InputError(Problem(source, 0, 0, "time_s", str(exc))) from None
    stats: dict = {"axes": {}, "indices": {}}
    for axis, values in axes.items():
        x = np.asarray(values, dtype=float)
        part = x[window] - np.mean(x[window])
        f, psd = _psd(part, fs)
        keep = f <= PSD_MAX_HZ
        stats["axes"][axis] = {"rms": rms(part), "dominant_hz": _dominant(f, psd),
                               "f_hz": f[keep].tolist(), "psd": psd[keep].tolist()}
        stats["indices"][f"aw{axis[1]}_mps2"] = axis_weighted_rms(x, fs, WEIGHTINGS[axis], window)
    if all(f"aw{a}_mps2" in stats["indices"] for a in "xyz"):
        stats["indices"]["av_mps2"] = total_value(*(stats["indices"][f"aw{a}_mps2"] for a in "xyz"))
    if "az_mps2" in axes:
        stats["indices"]["absorbed_power_w"] = absorbed_power_time(np.asarray(axes["az_mps2"], float), fs, window)
        stats["indices"]["shock_peak_mps2"] = shock_peak(np.asarray(axes["az_mps2"], float), fs, window)
    return stats


def _psd(x: np.ndarray, fs: float) -> tuple[np.ndarray, np.ndarray]:
    from scipy.signal import welch

    return welch(x, fs=fs, nperseg=min(len(x), int(round(PSD_SEGMENT_S * fs))), detrend="constant")


def _dominant(f: np.ndarray, psd: np.ndarray) -> float | None:
    inside = f >= MIN_DOMINANT_HZ
    return float(f[inside][np.argmax(psd[inside])]) if inside.any() else None


def _psd_on(stats: dict | None, f_hz: list[float]) -> list[float] | None:
    """The measured PSD interpolated onto the simulation's frequencies (None when unmeasured)."""
    if stats is None:
        return None
    return np.interp(f_hz, stats["f_hz"], stats["psd"]).tolist()


def _pair_channel(sim: dict | None, meas: dict | None) -> dict:
    return {"sim_rms": sim and sim["rms"], "meas_rms": meas and meas["rms"],
            "sim_dominant_hz": sim and sim["dominant_hz"], "meas_dominant_hz": meas and meas["dominant_hz"]}


def read_verification(out_dir: Path) -> list:
    """The cases of ``out_dir/verification.json`` ([] when there is none); a file that is not a
    JSON list of cases is an InputError naming it (with line and column for bad JSON)."""
    path = out_dir / "verification.json"
    if not path.exists():
        return []
    try:
        cases = json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as exc:
        raise InputError(Problem(str(path), 0, 0, "", f"not a UTF-8 JSON file ({exc.reason})")) from None
    except json.JSONDecodeError as exc:
        raise InputError(Problem(str(path), exc.lineno, exc.colno, "", f"malformed JSON: {exc.msg}")) from None
    except OSError as exc:
        raise InputError(Problem(str(path), 0, 0, "", f"cannot read the file: {exc.strerror or exc}")) from None
    if not isinstance(cases, list) or not all(isinstance(c, dict) for c in cases):
        raise InputError(Problem(str(path), 1, 1, "", "must be a JSON list of cases (objects)"))
    return cases


def write_verification(case: dict, out_dir: Path) -> Path:
    """Add ``case`` to ``out_dir/verification.json`` (replacing a case of the same name), atomically."""
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "verification.json"
    cases = read_verification(out_dir)
    cases = [c for c in cases if not (isinstance(c, dict) and c.get("case") == case["case"])] + [case]
    write_json(path, cases, sort_keys=False)
    return path
