"""Synthetic study folders for the report tests (analytic responses, no simulation), and the
tests of reading a study folder (study.report.inputs).

The writers here are imported by the other report tests: ``write_road_study``,
``write_trench_study``, ``write_wall_study`` each write a complete folder the way the study
runner does (study.json, table.csv, test.csv, fit.json, thresholds.json; the road one also
passability.json, verification.json, assumptions.json and a few runs/<key>/summary.json), with
some failed and not_passed rows.
"""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from study.shared.errors import InputError
from study.report.inputs import load_study_dir

ROAD_RESPONSES = ["y1_driver_av_mps2", "y2_driver_awz_mps2", "y3_travel_rms_m", "y4_gunner_av_mps2"]
ALL_RESPONSES = [*ROAD_RESPONSES, "y5_shock_peak_mps2", "driver_absorbed_power_w"]
ROAD_SCALE = {"y1_driver_av_mps2": 0.8, "y2_driver_awz_mps2": 0.55, "y3_travel_rms_m": 0.09, "y4_gunner_av_mps2": 0.6}
LIMITS = {"y1_driver_av_mps2": 1.0, "y2_driver_awz_mps2": 0.69, "y3_travel_rms_m": 0.12,
          "y4_gunner_av_mps2": 0.75, "y5_shock_peak_mps2": 25.0}
ROAD_FAILED = {"5": "solver diverged at t = 3.2 s", "18": "hull contact lost at t = 7.9 s"}
TRENCH_WIDTHS = [round(v, 9) for v in np.linspace(2.0, 2.7, 8)]
TRENCH_SPEEDS = [round(v, 9) for v in np.linspace(7.2, 57.6, 8)]
WALL_HEIGHTS = [round(v, 9) for v in np.linspace(0.4, 0.9, 6)]
WALL_SPEEDS = [round(v, 9) for v in np.linspace(3.6, 28.8, 8)]
TRENCH_OUTCOMES = {(2.7, 7.2): ("not_passed", "front dropped into the trench and hit the far wall"),
                   (2.7, 14.4): ("not_passed", "front dropped into the trench and hit the far wall"),
                   (2.6, 57.6): ("failed", "solver diverged at t = 4.1 s")}
WALL_OUTCOMES = {(0.9, 3.6): ("not_passed", "track slipped on the wall edge"),
                 (0.8, 28.8): ("failed", "step size too small at t = 2.0 s")}


def road_value(resp: str, speed: float, gd: float) -> float:
    """Analytic road response: grows with speed and roughness."""
    return ROAD_SCALE[resp] * (speed / 30.0) ** 0.9 * math.sqrt(gd / 2.56e-4)


def trench_value(width: float, speed: float) -> float:
    """Analytic trench y5: rises with speed, and falls again at high speed for widths above 2.3 m."""
    u = speed / 57.6
    return 8.0 + 30.0 * u * (width - 1.6) - (14.0 * u * u if width > 2.3 else 0.0)


def wall_value(height: float, speed: float) -> float:
    """Analytic wall y5: rises monotonically with speed and height."""
    return 4.0 + 32.0 * (height / 0.9) * (speed / 28.8)


def _columns(variables: list[str]) -> list[str]:
    return ["point", *variables, *ALL_RESPONSES, "outcome", "reason", "wall_time_s", "run_key"]


def _row(point, values: dict, outcome="completed", reason="") -> dict:
    row = {"point": point, "outcome": outcome, "reason": reason, "wall_time_s": 100.0 + int(point) % 7,
           "run_key": f"{int(point):04d}" + "ab" * 30}
    row.update({k: ("" if v is None else v) for k, v in values.items()})
    return row


def _write_csv(path: Path, columns: list[str], rows: list[dict]) -> None:
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, columns, restval="")
        writer.writeheader()
        writer.writerows(rows)


def _meta(name, study_type, variables, responses, **extra) -> dict:
    meta = {"name": name, "study_type": study_type, "variables": variables, "responses": responses,
            "design": {"method": "grid" if study_type != "road" else "lhs"},
            "thresholds": {r: LIMITS[r] for r in responses if r in LIMITS},
            "surrogates": ["prsm", "kriging", "rbfnn"], "package_versions": {"numpy": "2.4.6", "exudyn": "1.13.6"},
            "model_version": "0.1.0", "created": "2025-01-02T03:04:05+00:00", "study_file": f"{name}.yaml",
            "study_sha256": "0" * 64, "seed_note": "extra keys are tolerated"}
    meta.update(extra)
    return meta


def _metrics(base: float) -> dict:
    return {"prsm": {"r2": 0.97 - base, "rel_rmse": 0.05 + base, "rmse": 0.02, "q2_loo": 0.95, "q2_kfold": 0.94},
            "kriging": {"r2": 0.90 - base, "rel_rmse": 0.09 + base, "rmse": 0.04, "q2_loo": 0.88, "q2_kfold": None},
            "rbfnn": {"r2": 0.98 - base, "rel_rmse": 0.04 + base, "rmse": 0.015, "q2_loo": 0.96, "q2_kfold": 0.95}}


def _surface(fn, x1, x2, model) -> dict:
    return {"model": model, "x1": list(x1), "x2": list(x2), "z": [[fn(a, b) for a in x1] for b in x2]}


def _crossing(fn, limit: float, lo: float, hi: float) -> dict:
    """Threshold-speed entry of an increasing-then-whatever function of speed, by bisection."""
    speeds = np.linspace(lo, hi, 401)
    values = np.array([fn(s) for s in speeds])
    above = np.flatnonzero(values >= limit)
    if not above.size:
        return {"speed_kmh": hi, "status": "above_studied_range", "speed_low_kmh": None, "speed_high_kmh": None}
    if above[0] == 0:
        return {"speed_kmh": None, "status": "below_studied_range", "speed_low_kmh": None, "speed_high_kmh": None}
    a, b = speeds[above[0] - 1], speeds[above[0]]
    for _ in range(60):
        m = 0.5 * (a + b)
        a, b = (m, b) if fn(m) < limit else (a, m)
    s = 0.5 * (a + b)
    return {"speed_kmh": s, "status": "within_range", "speed_low_kmh": s - 1.0, "speed_high_kmh": s + 1.0}


def write_road_study(root: Path, name: str = "uneven_road") -> Path:
    """A road study: 40 pseudo-LHS samples over speed 10-60 km/h x Gd(n0), 15 test points."""
    d = root / name
    (d / "runs").mkdir(parents=True)
    variables = [{"name": "speed_kmh", "path": "speed_kmh", "min": 10.0, "max": 60.0, "levels": None},
                 {"name": "gd_n0_m3", "path": "terrain.gd_n0_m3", "min": 6.4e-5, "max": 1.024e-3, "levels": None}]
    (d / "study.json").write_text(json.dumps(_meta(name, "road", variables, ROAD_RESPONSES,
                                                   report={"title": "Uneven road", "rel_rmse": "rmse_over_mean"})))
    rows = []
    strata = np.random.default_rng(1).permutation(40)
    for i in range(40):
        speed = round(10.0 + 50.0 * (i + 0.5) / 40, 9)
        gd = round(6.4e-5 + (1.024e-3 - 6.4e-5) * (strata[i] + 0.5) / 40, 12)
        point = str(i + 1)
        values = {"speed_kmh": speed, "gd_n0_m3": gd}
        if point in ROAD_FAILED:
            rows.append(_row(point, values, "failed", ROAD_FAILED[point]))
            continue
        values.update({r: road_value(r, speed, gd) for r in ROAD_RESPONSES})
        values["driver_absorbed_power_w"] = 1.4 * values["y2_driver_awz_mps2"] ** 2
        rows.append(_row(point, values))
    _write_csv(d / "table.csv", _columns(["speed_kmh", "gd_n0_m3"]), rows)
    tests = []
    for i in range(15):
        speed, gd = 12.0 + 3.1 * i, 8e-5 + 6e-5 * i
        values = {"speed_kmh": speed, "gd_n0_m3": gd, **{r: road_value(r, speed, gd) for r in ROAD_RESPONSES}}
        tests.append(_row(str(101 + i), values))
    _write_csv(d / "test.csv", _columns(["speed_kmh", "gd_n0_m3"]), tests)
    speeds, gds = np.linspace(10, 60, 15), np.linspace(6.4e-5, 1.024e-3, 12)
    responses = {}
    for k, r in enumerate(ROAD_RESPONSES):
        model = ["prsm", "kriging", "rbfnn", "prsm"][k]
        entry = {**_metrics(0.01 * k), "best": "rbfnn", "best_by_test": "rbfnn" if k != 1 else "prsm",
                 "surface": _surface(lambda s, g, r=r: road_value(r, s, g), speeds, gds, model)}
        if k == 0:
            entry["surfaces"] = {"rbfnn": _surface(lambda s, g: road_value(r, s, g), speeds, gds, "rbfnn")}
        responses[r] = entry
    (d / "fit.json").write_text(json.dumps({"inputs": ["speed_kmh", "gd_n0_m3"], "responses": responses,
                                            "rel_rmse_formula": {"name": "rmse_over_mean", "text": "RMSE / mean(y)"}}))
    rows = []
    for gd in (6.4e-5, 1.28e-4, 2.56e-4, 5.12e-4, 1.024e-3):
        limits = {r: _crossing(lambda s, r=r: road_value(r, s, gd), LIMITS[r], 10.0, 60.0) for r in ROAD_RESPONSES}
        within = {r: e["speed_kmh"] for r, e in limits.items() if e["status"] == "within_range"}
        limiting = min(within, key=within.get) if within else None
        rows.append({"gd_n0_m3": gd, "limits": limits, "limiting_index": limiting,
                     "ride_limited_speed_kmh": within[limiting] if limiting else 60.0})
    by_model = {m: [dict(r, ride_limited_speed_kmh=r["ride_limited_speed_kmh"] * (f if r["limiting_index"] else 1.0),
                         status="within_range" if r["limiting_index"] else "above_studied_range") for r in rows]
                for m, f in (("prsm", 0.98), ("kriging", 1.0), ("rbfnn", 1.03))}
    (d / "thresholds.json").write_text(json.dumps({"kind": "ride", "roughness_name": "gd_n0_m3", "rows": rows,
                                                   "by_model": by_model}))
    (d / "passability.json").write_text(json.dumps({
        "vehicle": {"name": "reference", "com_to_sprocket_m": 2.83, "com_to_idler_m": 2.68, "com_height_m": 0.914,
                    "idler_axle_height_m": 0.74, "sprocket_axle_height_m": 0.62, "sprocket_pitch_radius_m": 0.3,
                    "total_mass_kg": 42192.0},
        "trench": {"static_method_m": 2.68, "kuhner_m": 2.76, "simulated_limit_m": None},
        "wall": {"stage1_m": 0.9, "stage2_m": 1.09, "simulated_limit_m": 0.9},
        "formulas": {"static": "B = min(a, b)", "stage2": "H = (l - (h_g + r) tan a) sin a + r (1 - cos a)"}}))
    (d / "verification.json").write_text(json.dumps([
        {"case": "gear 3 road", "terrain": "iso8608",
         "channels": {"az_mps2": {"sim_rms": 1.2, "meas_rms": 1.1, "sim_dominant_hz": 2.5, "meas_dominant_hz": 2.25},
                      "ax_mps2": {"sim_rms": 0.4, "meas_rms": None, "sim_dominant_hz": 1.5, "meas_dominant_hz": None}},
         "indices": {"y2_driver_awz_mps2": {"sim": 0.8, "meas": 0.75}},
         "psd": {"az_mps2": {"f_hz": [0.5, 1, 2, 4, 8], "sim": [0.1, 0.3, 0.5, 0.2, 0.05],
                             "meas": [0.12, 0.28, 0.45, 0.22, 0.06]}}},
        {"case": "platform gear 1", "terrain": "platform",
         "channels": {"az_mps2": {"sim_rms": 2.0, "meas_rms": None, "sim_dominant_hz": 3.0, "meas_dominant_hz": None}}}]))
    (d / "assumptions.json").write_text(json.dumps([
        {"name": "Shock limit", "value": "25 m/s^2 (paper), 2.5 g = 24.52 m/s^2", "source": "paper", "note": ""},
        {"name": "Hull mass", "value": 18000, "source": "assumed", "note": "no vehicle data in the paper"}]))
    for point in ("1", "2", "3"):
        key = f"{int(point):04d}" + "ab" * 30
        (d / "runs" / key).mkdir()
        (d / "runs" / key / "summary.json").write_text(json.dumps(
            {"bodies": 231, "coordinates": 1386, "real_time_factor": 12.5 + int(point), "outcome": "completed"}))
        (d / "runs" / key / "scenario.json").write_text(json.dumps(
            {"duration_s": 8.0, "settle_s": 1.0, "sample_rate_hz": 500.0, "speed_kmh": 20.0,
             "solver": {"step_size_s": 1 / 3000, "integrator": "velocity_verlet", "arm_tilt_inertia_scale": 1.0},
             "terrain": {"type": "iso8608", "seed": int(point)}}))
        write_timeseries(d / "runs" / key / "timeseries.csv", seed=int(point))
    return d


TIMESERIES_CHANNELS = (["time_s", "driver_ax_mps2", "driver_ay_mps2", "driver_az_mps2", "gunner_ax_mps2",
                        "gunner_ay_mps2", "gunner_az_mps2", "hull_az_mps2"]
                       + [f"load_wheel{i}_{s}_n" for s in ("left", "right") for i in range(1, 7)])


def write_timeseries(path: Path, seed: int, duration_s: float = 4.0, rate_hz: float = 500.0) -> None:
    """A run's timeseries.csv with the report's channels: a 2 Hz body motion plus noise on the seats,
    wheel loads around 35 kN."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration_s, 1.0 / rate_hz)
    body = np.sin(2 * np.pi * 2.0 * t)
    columns = [t]
    for name in TIMESERIES_CHANNELS[1:]:
        if name.startswith("load"):
            columns.append(35e3 + 5e3 * body + 2e3 * rng.standard_normal(len(t)))
        else:
            gain = 1.0 if name.endswith("az_mps2") else 0.3
            columns.append(gain * body + 0.2 * rng.standard_normal(len(t)))
    np.savetxt(path, np.column_stack(columns), delimiter=",", header=",".join(TIMESERIES_CHANNELS), comments="",
               fmt="%.6g")


def _grid_rows(size: str, sizes, speeds, fn, outcomes) -> list:
    """Table rows of a size x speed grid, y5 = fn(size, speed); ``outcomes`` {(size, speed): (outcome,
    reason)} for the runs that did not complete (a failed run has no y5, a not_passed one keeps it)."""
    rows, point = [], 0
    for s in sizes:
        for v in speeds:
            point += 1
            outcome, reason = outcomes.get((s, v), ("completed", ""))
            y5 = None if outcome == "failed" else fn(s, v)
            rows.append(_row(str(point), {size: s, "speed_kmh": v, "y5_shock_peak_mps2": y5}, outcome, reason))
    return rows


def _grid_study(root: Path, name: str, study_type: str, size: str, sizes, speeds, fn, outcomes, n_test) -> Path:
    d = root / name
    d.mkdir(parents=True)
    variables = [{"name": size, "path": f"terrain.{size}", "min": sizes[0], "max": sizes[-1], "levels": len(sizes)},
                 {"name": "speed_kmh", "path": "speed_kmh", "min": speeds[0], "max": speeds[-1], "levels": len(speeds)}]
    (d / "study.json").write_text(json.dumps(_meta(name, study_type, variables, ["y5_shock_peak_mps2"])))
    _write_csv(d / "table.csv", _columns([size, "speed_kmh"]), _grid_rows(size, sizes, speeds, fn, outcomes))
    rng = np.random.default_rng(3)
    tests = []
    for i in range(n_test):
        s, v = rng.uniform(sizes[0], sizes[-1]), rng.uniform(speeds[0], speeds[-1])
        tests.append(_row(str(1001 + i), {size: s, "speed_kmh": v, "y5_shock_peak_mps2": fn(s, v)}))
    _write_csv(d / "test.csv", _columns([size, "speed_kmh"]), tests)
    model = "rbfnn" if study_type == "trench" else "prsm"
    xs, ys = np.linspace(sizes[0], sizes[-1], 10), np.linspace(speeds[0], speeds[-1], 14)
    fit = {"inputs": [size, "speed_kmh"], "rel_rmse_formula": {"name": "rmse_over_mean", "text": "RMSE / mean(y)"},
           "responses": {"y5_shock_peak_mps2": {**_metrics(0.0), "best": model, "best_by_test": model,
                                                "surface": _surface(fn, xs, ys, model)}}}
    (d / "fit.json").write_text(json.dumps(fit))
    rows = [{size: s, **_crossing(lambda v, s=s: fn(s, v), 25.0, speeds[0], speeds[-1])} for s in sizes]
    by_model = {m: [dict(r, speed_kmh=r["speed_kmh"] * f if r["status"] == "within_range" else r["speed_kmh"])
                    for r in rows]
                for m, f in (("prsm", 1.02), ("kriging", 0.97), ("rbfnn", 1.0))}
    (d / "thresholds.json").write_text(json.dumps({"kind": "obstacle", "size_name": size, "limit_mps2": 25.0,
                                                   "rows": rows, "by_model": by_model}))
    for row in rows_written(d):  # every completed run's indices, with the hull and wheel-load peaks
        if row["outcome"] == "completed":
            (d / "runs" / row["run_key"]).mkdir(parents=True, exist_ok=True)
            y5 = float(row["y5_shock_peak_mps2"])
            (d / "runs" / row["run_key"] / "responses.json").write_text(json.dumps(
                {"outcome": "completed", "responses": {"y5_shock_peak_mps2": y5, "hull_com_peak_az_mps2": 0.8 * y5,
                                                       "wheel_load_peak_n": 9e4 + 1e3 * y5}}))
    return d


def rows_written(d: Path) -> list[dict]:
    """The training rows of a study folder's table.csv as dicts of strings."""
    return read_table_csv(d / "table.csv")


def write_trench_study(root: Path, name: str = "trench") -> Path:
    """The trench study: 8 widths x 8 speeds, 10 test points."""
    return _grid_study(root, name, "trench", "width_m", TRENCH_WIDTHS, TRENCH_SPEEDS, trench_value, TRENCH_OUTCOMES, 10)


def write_wall_study(root: Path, name: str = "wall") -> Path:
    """The wall study: 6 heights x 8 speeds, 10 test points."""
    return _grid_study(root, name, "wall", "height_m", WALL_HEIGHTS, WALL_SPEEDS, wall_value, WALL_OUTCOMES, 10)


def read_table_csv(path: Path) -> list[dict]:
    """The rows of a study table as dicts of strings."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# --- tests of study.report.inputs ---------------------------------------------------------------

def test_loads_a_road_folder(tmp_path):
    data = load_study_dir(write_road_study(tmp_path))
    assert data.name == "uneven_road" and data.study_type == "road"
    assert len(data.train) == 40 and len(data.test) == 15
    assert data.responses == ROAD_RESPONSES
    failed = [r for r in data.train if not r.completed]
    assert {r.point for r in failed} == set(ROAD_FAILED)
    assert all(r.values["y1_driver_av_mps2"] is None for r in failed)
    assert len(data.summaries) == 3 and data.fit and data.thresholds and data.passability


def test_missing_folder_is_bad_input(tmp_path):
    with pytest.raises(InputError) as exc:
        load_study_dir(tmp_path / "nope")
    assert "study folder not found" in str(exc.value)


def test_folder_without_table_csv_is_bad_input(tmp_path):
    d = write_trench_study(tmp_path)
    (d / "table.csv").unlink()
    with pytest.raises(InputError) as exc:
        load_study_dir(d)
    assert exc.value.problems[0].path.endswith("table.csv")


def test_malformed_study_json_names_line_and_column(tmp_path):
    d = write_wall_study(tmp_path)
    (d / "study.json").write_text('{\n  "name": "wall",\n  "study_type": "wall",\n  "variables": [,]\n}')
    with pytest.raises(InputError) as exc:
        load_study_dir(d)
    problem = exc.value.problems[0]
    assert (problem.line, problem.col) == (4, 17) and "malformed JSON" in problem.message


def test_study_json_field_problems_are_located(tmp_path):
    d = write_wall_study(tmp_path)
    meta = json.loads((d / "study.json").read_text())
    meta["study_type"] = "bridge"
    del meta["responses"]
    (d / "study.json").write_text(json.dumps(meta, indent=1))
    with pytest.raises(InputError) as exc:
        load_study_dir(d)
    fields = {p.field: p for p in exc.value.problems}
    assert set(fields) == {"responses", "study_type"}
    assert fields["study_type"].line > 1 and "bridge" in fields["study_type"].message


def test_bad_number_in_table_csv_names_its_cell(tmp_path):
    d = write_trench_study(tmp_path)
    lines = (d / "table.csv").read_text().splitlines()
    cells = lines[3].split(",")
    cells[1] = "wide"
    lines[3] = ",".join(cells)
    (d / "table.csv").write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError) as exc:
        load_study_dir(d)
    problem = exc.value.problems[0]
    assert (problem.line, problem.col, problem.field) == (4, len(cells[0]) + 2, "width_m")


@pytest.mark.parametrize("content, said", [(b"point,width_m\x00\n", "NUL bytes"), (b"\xff\xfe\x00\x01", "UTF-8")])
def test_binary_table_csv_is_bad_input_not_a_traceback(tmp_path, content, said):
    """The report reads its tables through study/shared/tables.py: a binary table.csv is a problem naming the
    file (it raised UnicodeDecodeError from csv.reader before)."""
    d = write_trench_study(tmp_path)
    (d / "table.csv").write_bytes(content)
    with pytest.raises(InputError) as exc:
        load_study_dir(d)
    problem = exc.value.problems[0]
    assert problem.path.endswith("table.csv") and said in problem.message


def test_surface_of_wrong_shape_is_bad_input(tmp_path):
    d = write_wall_study(tmp_path)
    fit = json.loads((d / "fit.json").read_text())
    fit["responses"]["y5_shock_peak_mps2"]["surface"]["z"].pop()
    (d / "fit.json").write_text(json.dumps(fit))
    with pytest.raises(InputError) as exc:
        load_study_dir(d)
    assert "responses.y5_shock_peak_mps2.surface[0]" == exc.value.problems[0].field


_BUILT: dict[str, dict] = {}


def built_reports(tmp_path_factory) -> dict[str, dict]:
    """The road, trench, wall and combined reports, built once per test session (the figures
    take a few seconds). Each entry: the study folder ``dir`` (None for combined) and the paths
    of ``html``, ``excel`` and ``tables``."""
    from study.report.build import build_report

    if not _BUILT:
        root = tmp_path_factory.mktemp("report-studies")
        dirs = {"road": write_road_study(root), "trench": write_trench_study(root), "wall": write_wall_study(root)}
        for name, d in dirs.items():
            _BUILT[name] = {"dir": d, **build_report([d], d)}
        _BUILT["combined"] = {"dir": None, **build_report(list(dirs.values()), root / "combined")}
    return _BUILT


def test_table_starting_with_a_blank_line_is_named_as_such(tmp_path):
    """study/shared/tables.py: a blank first line is not called an empty file."""
    from study.shared.tables import read_csv_rows

    path = tmp_path / "t.csv"
    path.write_text("\npoint,width_m\n1,2.0\n")
    with pytest.raises(InputError) as exc:
        read_csv_rows(path)
    assert "first line must be the header" in exc.value.problems[0].message
    path.write_text("")
    with pytest.raises(InputError) as exc:
        read_csv_rows(path)
    assert "empty file" in exc.value.problems[0].message
