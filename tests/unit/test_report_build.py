"""``run-study report`` and ``build_report``: where the files go, bad input (exit 2), and folders
that hold only the required files."""
from __future__ import annotations

import csv
import json
import re

import openpyxl
import pytest
from test_report_data import write_road_study, write_timeseries, write_wall_study

from study.cli import main
from study.commands.report import default_out
from study.shared.errors import InputError
from study.report.build import build_report, build_run_report

OPTIONAL = ("test.csv", "fit.json", "thresholds.json", "passability.json", "verification.json", "assumptions.json")


def _bare(d, study_type=None):
    """Keep only study.json and table.csv in the folder."""
    for name in OPTIONAL:
        (d / name).unlink(missing_ok=True)
    if study_type:
        meta = json.loads((d / "study.json").read_text())
        meta["study_type"] = study_type
        (d / "study.json").write_text(json.dumps(meta))
    return d


def test_one_folder_gets_its_own_report(tmp_path, capsys):
    d = write_wall_study(tmp_path)
    assert main(["report", str(d)]) == 0
    assert (d / "report.html").is_file() and (d / "report.xlsx").is_file() and (d / "tables" / "table-10.csv").is_file()
    assert "report.html" in capsys.readouterr().out


def test_several_folders_make_one_combined_report(tmp_path):
    wall = write_wall_study(tmp_path)
    road = _bare(write_road_study(tmp_path))
    out = tmp_path / "combined"
    assert main(["report", str(road), str(wall), "--out", str(out)]) == 0
    sheets = openpyxl.load_workbook(out / "report.xlsx").sheetnames
    assert {"Table 6", "Table 10", "Table 17", "Runs (uneven_road)", "Runs (wall)"} <= set(sheets)
    assert default_out([road, wall]) == tmp_path.resolve() / "combined_report"


def _truncate_study_json(d):
    (d / "study.json").write_text('{"name": "wall",')
    return d


@pytest.mark.parametrize("break_folder, expected", [
    (lambda d: d / "missing", "study folder not found"),
    (lambda d: (d / "table.csv").unlink() or d, "table.csv not found"),
    (_truncate_study_json, "study.json:1:17: <file>: malformed JSON"),
])
def test_bad_input_exits_2_with_the_problem(tmp_path, capsys, break_folder, expected):
    d = break_folder(write_wall_study(tmp_path))
    assert main(["report", str(d)]) == 2
    assert expected in capsys.readouterr().err


def test_problems_of_every_folder_are_reported_together(tmp_path):
    with pytest.raises(InputError) as exc:
        build_report([tmp_path / "a", tmp_path / "b"], tmp_path / "out")
    assert len(exc.value.problems) == 2


def test_bare_folder_reports_what_is_missing_and_invents_nothing(tmp_path):
    d = _bare(write_road_study(tmp_path))
    written = build_report([d], d)
    sheets = openpyxl.load_workbook(written["excel"]).sheetnames
    assert sheets == ["Notes", "Fidelity", "Paper side by side", "Table 1", "Table 6", "Run", "Run indices",
                      "Model summary", "Runs", "Assumptions", "Provenance"]
    html = written["html"].read_text()
    for text in ("no fit.json", "no thresholds.json", "no test.csv", "Table 14 is not shown", "Table 7 is not shown"):
        assert text in html
    assert 'id="table-14"' not in html and 'id="figure-surfaces' not in html and 'id="headline-' not in html


def test_other_study_type_lists_its_training_points(tmp_path):
    d = _bare(write_wall_study(tmp_path), study_type="other")
    written = build_report([d], d)
    assert "Training points" in openpyxl.load_workbook(written["excel"]).sheetnames
    with open(written["tables"] / "training-points.csv", newline="") as f:
        rows = [r for r in csv.reader(f) if not r[0].startswith("#")]
    assert rows[0][:3] == ["point", "height_m", "speed_kmh"] and len(rows) == 1 + 48


def test_run_report_of_one_run_folder(tmp_path, capsys):
    """run-study report --run: the four figures of a run; its absorbed power is the index's."""
    import re

    import numpy as np

    from study.metrics.absorbed_power import absorbed_power_time
    from study.shared.tables import read_timeseries

    run = tmp_path / "run"
    run.mkdir()
    write_timeseries(run / "timeseries.csv", seed=4)
    assert main(["report", "--run", str(run)]) == 0
    html = (run / "run_report.html").read_text()
    assert capsys.readouterr().out.strip() == f"run report: {run / 'run_report.html'}"
    for what in ("seat", "psd", "wheel-loads", "absorbed-power"):
        assert f'id="figure-run-{what}-run"' in html, what
    ts = read_timeseries(run / "timeseries.csv")
    expected = absorbed_power_time(ts["driver_az_mps2"], 500.0)
    stated = float(re.search(r"running mean at the end of the record is ([0-9.e+-]+) W", html).group(1))
    assert stated == np.float64(float(f"{expected:.3g}"))
    assert main(["report", "--run", str(tmp_path)]) == 2  # no timeseries.csv: bad input
    assert "no timeseries.csv" in capsys.readouterr().err


def test_a_run_report_opens_with_what_was_run_and_its_indices_against_their_limits(tmp_path):
    """A study's run folder (scenario.json, summary.json, responses.json): the title and first table
    say road, class, speed and outcome; the indices stand in display units beside the study's limits
    with the comfort class; a wheel load below zero is said and marked."""
    import numpy as np

    from study.report.run_figures import wheel_loads
    from study.shared.tables import read_timeseries

    study = write_road_study(tmp_path)
    run = study / "runs" / "0002abab"
    run.mkdir()
    write_timeseries(run / "timeseries.csv", seed=2)
    ts = read_timeseries(run / "timeseries.csv")
    ts["load_wheel4_right_n"] = np.where(ts["time_s"] > 1.07, -7.0e3, ts["load_wheel4_right_n"])
    np.savetxt(run / "timeseries.csv", np.column_stack(list(ts.values())), delimiter=",", header=",".join(ts),
               comments="", fmt="%.6g")
    (run / "scenario.json").write_text(json.dumps({
        "speed_kmh": 37.8, "settle_s": 0.5, "vehicle": {"name": "reference"},
        "terrain": {"type": "iso8608", "gd_n0_m3": 6.43e-4, "seed": 1, "length_m": 120.0},
        "solver": {"step_size_s": 1 / 3000, "integrator": "velocity_verlet"}}))
    (run / "summary.json").write_text(json.dumps({"outcome": "completed", "reason": "", "bodies": 231,
                                                  "coordinates": 1386, "driving_time_s": 1.5, "distance_m": 15.45,
                                                  "mean_speed_mps": 10.32, "wall_time_s": 200.5,
                                                  "real_time_factor": 0.01}))
    responses = {"y1_driver_av_mps2": 0.8642, "y2_driver_awz_mps2": 0.8109, "y3_travel_rms_m": 0.01503,
                 "y4_gunner_av_mps2": 0.6084, "y5_shock_peak_mps2": 2.641, "driver_absorbed_power_w": 0.4857,
                 "wheel_load_peak_n": 9.298e4}
    (run / "responses.json").write_text(json.dumps({"outcome": "completed", "responses": responses}))
    meta = json.loads((study / "study.json").read_text())
    (study / "study.json").write_text(json.dumps(dict(meta, thresholds=dict(meta["thresholds"], y1_driver_av_mps2=0.8))))
    html = build_run_report(run).read_text()
    title = "ISO 8608 random road, class D at 37.8 km/h: completed"
    assert f"<title>Run report: {title}</title>" in html and "0002abab" not in html.split("<h1>")[1].split("</h1>")[0]
    cells = [re.sub(r"<[^>]+>", "", c).strip() for c in re.findall(r"<td[^>]*>(.*?)</td>", html, re.S)]
    row = {cells[i]: cells[i + 1] for i in range(len(cells) - 1)}
    assert row["Terrain"] == "ISO 8608 random road, class D (Gd(n0) = 6.43e-04 m³), seed 1, length 120 m"
    assert row["Speed"] == "37.8 km/h set, 37.2 km/h on average" and row["Outcome"] == "completed"

    def index_row(label):
        i = cells.index(label)
        return cells[i:i + 8]

    assert index_row("y2 driver vertical weighted RMS")[2:] == ["0.811", "m/s²", "0.69", "1.18",
                                                                "above the limit by 18 %", "—"]
    # the study's own limit (0.8 m/s²), not the paper's 1 m/s², and the comfort class of the total value
    assert index_row("y1 driver total weighted RMS")[4:] == ["0.8", "1.08", "above the limit by 8 %",
                                                             "fairly uncomfortable"]
    assert index_row("y3 wheel-1 dynamic travel RMS")[2:5] == ["15", "mm", "120"]
    assert index_row("Road-wheel vertical load, largest")[2:4] == ["93", "kN"]
    low = min(wheel_loads(read_timeseries(run / "timeseries.csv")), key=lambda w: w.low_n)
    lowest = next(c for c in cells if c.startswith("Road-wheel vertical load, lowest"))
    assert lowest == f"Road-wheel vertical load, lowest (wheel 4 right at {low.low_s:.2f} s)"
    assert index_row(lowest)[2:] == ["-7", "kN", "0", "—", "below zero on 1 wheel: the contact pulls", "—"]
    assert 'class="over-limit num"' in html and "1 wheel load goes below zero" in html
    assert "summary.json:" not in html and "responses.json:" not in html  # no key=value dumps


def test_a_simulate_folder_says_what_was_run_and_gets_its_indices_computed(tmp_path, monkeypatch, capsys):
    """run-study simulate writes scenario.json beside its signals; report --run of that folder states
    the road, its class and speed, and computes the indices from timeseries.csv (no responses.json)."""
    from pathlib import Path

    import study.run.simulate
    from study.metrics.indices import ResponseSettings, compute_responses
    from study.run.results import RunResult
    from study.shared.tables import read_timeseries

    write_timeseries(tmp_path / "source.csv", seed=3)
    ts = read_timeseries(tmp_path / "source.csv")
    ts["travel_wheel1_m"] = 0.01 * ts["driver_az_mps2"]
    monkeypatch.setattr(study.run.simulate, "simulate", lambda scenario, **kw: RunResult(
        "completed", timeseries=ts, summary={"outcome": "completed", "bodies": 231, "coordinates": 1386}))
    road = Path(__file__).resolve().parents[2] / "scenarios" / "checks" / "road_C_30kmh.yaml"
    out = tmp_path / "run"
    assert main(["simulate", str(road), "--out", str(out)]) == 0
    assert "scenario.json" in capsys.readouterr().out
    assert json.loads((out / "scenario.json").read_text())["speed_kmh"] == 30.0
    html = build_run_report(out).read_text()
    assert "<title>Run report: ISO 8608 random road, class C at 30.0 km/h: completed</title>" in html
    assert "computed from timeseries.csv here (no responses.json)" in html
    y2 = compute_responses(read_timeseries(out / "timeseries.csv"), ResponseSettings())["y2_driver_awz_mps2"]
    cells = [re.sub(r"<[^>]+>", "", c).strip() for c in re.findall(r"<td[^>]*>(.*?)</td>", html, re.S)]
    assert cells[cells.index("y2 driver vertical weighted RMS") + 2] == f"{y2:.3g}"
