"""The report's adaptive-design part: thresholds with their band beside a grid study's, the curve
figure, and every run in the order chosen (study.report.adaptive_section)."""
from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
import test_runner_adaptive as adaptive  # noqa: E402
import test_runner_support as fake  # noqa: E402

from study.execution.runner import run_study  # noqa: E402
from study.answers.pipeline import after_study  # noqa: E402
from study.report.build import build_report  # noqa: E402


def _run(study, folder: Path) -> None:
    """``study`` (a fake study) run serially into ``folder`` with the fake simulation."""
    run_study(study, folder, executor="serial", simulate_fn=fake.fake_simulate, responses_fn=fake.fake_responses,
              progress=False)


@pytest.fixture
def studies(tmp_path, monkeypatch):
    monkeypatch.setenv("FAKE_SIM_SLEEP_S", "0")
    _run(adaptive.adaptive_study(), tmp_path / "adaptive")
    grid = fake.fake_study()
    grid.study.thresholds = {"y5_shock_peak_mps2": adaptive.LIMIT}
    _run(grid, tmp_path / "grid")
    after_study(tmp_path / "grid", log=lambda message: None)  # its thresholds.json
    return tmp_path


def _csv(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return [row for row in csv.DictReader(line for line in f if not line.startswith("#"))]


def test_the_adaptive_thresholds_stand_beside_the_grid_study_and_the_runs_in_order(studies):
    written = build_report([studies / "adaptive", studies / "grid"], studies / "combined")
    rows = _csv(written["tables"] / "adaptive-thresholds-fake-adaptive.csv")
    assert [float(r["width_m"]) for r in rows] == [2.0, 2.3, 2.6]
    for row in rows:
        assert float(row["threshold_speed_kmh"]) == pytest.approx(50.0 / float(row["width_m"]), abs=0.5)
        assert float(row["low_speed_kmh"]) <= float(row["threshold_speed_kmh"]) <= float(row["high_speed_kmh"])
        # the 3 x 3 grid's Kriging threshold, beside it
        assert float(row["grid_speed_kmh"]) == pytest.approx(float(row["threshold_speed_kmh"]), abs=3.0)
    points = _csv(written["tables"] / "adaptive-points-fake-adaptive.csv")
    document = json.loads((studies / "adaptive" / "adaptive.json").read_text())
    assert [int(p["order"]) for p in points] == list(range(1, 13))
    assert [int(p["batch"]) for p in points] == [p["batch"] for p in document["points"]]
    assert all(float(p["y5_shock_peak_mps2"]) > 0 for p in points)
    html = written["html"].read_text()
    assert 'id="figure-adaptive-fake-adaptive"' in html and 'id="adaptive-points-fake-adaptive"' in html


def test_a_study_without_adaptive_json_has_no_adaptive_part_and_alone_says_there_is_no_grid(studies):
    html = build_report([studies / "grid"], studies / "grid-report")["html"].read_text()
    assert "adaptive-thresholds" not in html
    html = build_report([studies / "adaptive"], studies / "adaptive-report")["html"].read_text()
    assert "no grid study of the same type and model version" in html


def test_an_adaptive_study_without_test_points_is_not_a_smoke_test(tmp_path, monkeypatch):
    """Its answer is the threshold with its band; a grid study with too few test points still is one."""
    monkeypatch.setenv("FAKE_SIM_SLEEP_S", "0")
    _run(adaptive.adaptive_study(test_count=0), tmp_path / "adaptive")
    html = build_report([tmp_path / "adaptive"], tmp_path / "report")["html"].read_text()
    assert "Smoke test: fake-adaptive" not in html and 'id="figure-adaptive-fake-adaptive"' in html
    grid = fake.fake_study()
    _run(grid, tmp_path / "grid")
    html = build_report([tmp_path / "grid"], tmp_path / "grid-report")["html"].read_text()
    assert f"Smoke test: {grid.study.name}" in html


def test_a_grid_level_between_the_shown_curve_levels_gets_its_own_row():
    """The road case: a 41-level curve shows every 5th level; the grid's class C mean (index 8)
    must still stand beside its grid threshold, and a value the curve does not hold adds no row."""
    from study.report.adaptive_section import LEVEL_STEP, levels

    gd = [6.4e-5 + i * 2.4e-5 for i in range(41)]
    curve = {"gd_n0_m3": gd, "threshold": [60.0 - i for i in range(41)], "low": [None] * 41, "high": [None] * 41,
             "status": ["within_range"] * 41, "response": ["y2_driver_awz_mps2"] * 41}
    shown = [row["gd_n0_m3"] for row in levels({"curve": curve}, also=(2.56e-4, 3.0e-4))]
    assert shown == sorted(gd[i] for i in set(range(0, 41, LEVEL_STEP)) | {8})
    row = levels({"curve": curve}, also=(2.56e-4,))[2]
    assert row["gd_n0_m3"] == pytest.approx(2.56e-4) and row["threshold"] == 52.0


def test_the_threshold_table_states_each_responses_fitted_scatter(studies):
    """What the design's noise term came to, from adaptive.json, in the caption of its table."""
    from study.report.adaptive_section import scatter_sentence

    document = json.loads((studies / "adaptive" / "adaptive.json").read_text())
    sd = document["noise"]["y5_shock_peak_mps2"]["sd"]
    sentence = scatter_sentence(document)
    assert f"y5 sd of ln y {sd:.2g}" in sentence
    html = build_report([studies / "adaptive"], studies / "report")["html"].read_text()
    assert "Fitted scatter of one run about the mean" in html
    assert scatter_sentence({"noise": {"y3_travel_rms_m": {"log": False, "sd": 0.0123}}}) == (
        " Fitted scatter of one run about the mean (the noise term): y3 sd 0.0123 (in its unit).")
    assert scatter_sentence({}) == ""
