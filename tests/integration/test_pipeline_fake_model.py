"""The whole chain after the simulations: study -> table -> surrogates -> thresholds -> report,
on the runner's cheap fake simulation (the real model is too slow for this)."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import openpyxl
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "unit"))
from test_runner_support import fake_responses, fake_road_study, fake_simulate, fake_study  # noqa: E402

from study.execution.runner import run_study  # noqa: E402
from study.answers.pipeline import after_study  # noqa: E402


def test_study_to_report(tmp_path):
    out = tmp_path / "fake"
    run_study(fake_study(), out, executor="serial", simulate_fn=fake_simulate, responses_fn=fake_responses,
              progress=False)
    written = after_study(out, log=lambda m: None)
    assert {"fit", "thresholds", "html", "excel"} <= set(written)
    fit = json.loads((out / "fit.json").read_text())
    entry = fit["responses"]["y5_shock_peak_mps2"]
    assert entry["best"] in ("prsm", "kriging", "rbfnn")
    thresholds = json.loads((out / "thresholds.json").read_text())
    assert thresholds["kind"] == "obstacle" and len(thresholds["rows"]) == 3
    book = openpyxl.load_workbook(out / "report.xlsx")
    assert "Table 9" in book.sheetnames and "Threshold speeds" in book.sheetnames
    html = (out / "report.html").read_text()
    assert 'id="table-9"' in html


def _csv(path: Path) -> list[dict]:
    import csv

    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def test_a_road_study_gets_the_6_w_speed_per_class_beside_the_ride_indices(tmp_path):
    """The driver's absorbed power goes through the ride indices' surrogates and bands: fitted beside
    the study's ride index (y2), its 6 W speed per roughness row in thresholds.json, in the threshold and headline tables and
    not in the ride-limited speed; its values stand in the table of runs. The fake P is 3 RMS² with an
    RMS of 0.0283 m/s² per km/h on class C and twice that on class D: 6 W at 25 km/h on D, beyond
    40 km/h (the top of the study) on B and C."""
    out = tmp_path / "road"
    run_study(fake_road_study(), out, executor="serial", simulate_fn=fake_simulate, responses_fn=fake_responses,
              progress=False)
    written = after_study(out, log=lambda m: None)
    fit = json.loads((out / "fit.json").read_text())
    assert "driver_absorbed_power_w" in fit["responses"]
    rows = json.loads((out / "thresholds.json").read_text())["rows"]
    assert [r["gd_n0_m3"] for r in rows if r["gd_n0_m3"] in (6.4e-5, 2.56e-4, 1.024e-3)] == [6.4e-5, 2.56e-4, 1.024e-3]
    by_class = {r["gd_n0_m3"]: r for r in rows}
    power = {gd: r["companions"]["driver_absorbed_power_w"] for gd, r in by_class.items()}
    assert all(p["limit"] == 6.0 for p in power.values())
    assert "driver_absorbed_power_w" not in by_class[1.024e-3]["limits"]
    assert power[6.4e-5]["status"] == power[2.56e-4]["status"] == "above_studied_range"
    assert power[1.024e-3]["status"] == "within_range"
    # three speed levels 15 km/h apart bracket the true 25 km/h; the fit of speed² x Gd(n0) is not exact
    assert 20.0 < power[1.024e-3]["speed_kmh"] < 30.0
    assert by_class[1.024e-3]["ride_limited_speed_kmh"] < power[1.024e-3]["speed_kmh"]  # y2 binds first (13.5 km/h)
    thresholds = _csv(written["tables"] / "threshold-speeds.csv")
    assert float(thresholds[-1]["driver_absorbed_power_w_speed_kmh"]) == pytest.approx(power[1.024e-3]["speed_kmh"])
    assert thresholds[0]["driver_absorbed_power_w_speed_status"] == "above studied range"
    headline = _csv(written["tables"] / "headline-fake-road.csv")
    assert [h["iso8608_class"] for h in headline] == ["B (mean)", "C (mean)", "D (mean)"]
    assert float(headline[-1]["driver_absorbed_power_w_beside_speed_kmh"]) == pytest.approx(
        power[1.024e-3]["speed_kmh"])
    runs = _csv(written["tables"] / "table-6.csv")
    assert all(float(r["driver_absorbed_power_w"]) > 0 for r in runs)
    html = (out / "report.html").read_text()
    assert "Speed at the 6 W absorbed power limit" in html and "P 6 W speed" in html
