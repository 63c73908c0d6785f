"""A half-round obstacle study gets rated speeds per obstacle height through the path a wall study
takes (study.answers.pipeline, study.shared.study_kinds), and its report shows them; a synthetic table, no simulation."""
from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from test_report_data import _columns, _grid_rows, _meta, _write_csv

from study.answers.pipeline import after_study, fit_study, threshold_document

HEIGHTS = [0.1, 0.2, 0.3, 0.4]
SPEEDS = [10.0, 17.5, 25.0, 32.5, 40.0]
LIMIT = 25.0


def half_round_y5(height_m: float, speed_kmh: float) -> float:
    """Shock peak rising with height and speed (bilinear), crossing 25 m/s^2 at 5.33 / height km/h."""
    return 5.0 + 60.0 * (height_m / 0.4) * (speed_kmh / 40.0)


def rated_speed(height_m: float) -> float:
    """The speed [km/h] at which :func:`half_round_y5` reaches the limit."""
    return (LIMIT - 5.0) * 40.0 * 0.4 / (60.0 * height_m)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """A half-round folder as the runner writes it (a not_passed run keeps its y5, a failed one has
    none), through after_study; returns (folder, study.json)."""
    d = tmp_path_factory.mktemp("half-round") / "half_round"
    d.mkdir()
    variables = [{"name": "height_m", "path": "terrain.height_m", "min": 0.1, "max": 0.4, "levels": 4},
                 {"name": "speed_kmh", "path": "speed_kmh", "min": 10.0, "max": 40.0, "levels": 5}]
    meta = _meta("half_round", "half_round", variables, ["y5_shock_peak_mps2"])
    outcomes = {(0.4, 10.0): ("not_passed", "bounced back off the half-round"), (0.1, 40.0): ("failed", "diverged")}
    rows = _grid_rows("height_m", HEIGHTS, SPEEDS, half_round_y5, outcomes)
    (d / "study.json").write_text(json.dumps(meta))
    _write_csv(d / "table.csv", _columns(["height_m", "speed_kmh"]), rows)
    after_study(d, log=lambda message: None)
    return d, meta


def test_half_round_gets_a_rated_speed_per_height(study):
    d, _ = study
    document = json.loads((d / "thresholds.json").read_text())
    assert document["kind"] == "obstacle" and document["size_name"] == "height_m" and document["limit_mps2"] == LIMIT
    assert [r["height_m"] for r in document["rows"]] == pytest.approx(HEIGHTS)
    assert set(document["by_model"]) == {"prsm", "kriging", "rbfnn"}
    lowest, *crossing = document["rows"]
    # 0.1 m: y5 stays below 20 m/s^2 up to 40 km/h
    assert lowest["status"] == "above_studied_range" and lowest["speed_kmh"] == 40.0
    for row in crossing:
        assert row["status"] == "within_range"
        # 18 completed points of a bilinear function: the quadratic surface (selected) holds it exactly
        # (measured 1e-14 km/h off), Kriging alone is 0.013 km/h off; 0.1 km/h admits either selection
        assert row["speed_kmh"] == pytest.approx(rated_speed(row["height_m"]), abs=0.1)


def test_half_round_takes_the_wall_path(study):
    """The same table named a wall study gives the same thresholds document: one path for every
    obstacle, only the kind's labels differ."""
    d, meta = study
    inputs = [v["name"] for v in meta["variables"]]
    fits = fit_study(d, meta, inputs, log=lambda message: None)
    as_wall = threshold_document(dict(meta, study_type="wall"), inputs, fits)
    assert as_wall == json.loads((d / "thresholds.json").read_text())
    assert threshold_document(dict(meta, study_type="other"), inputs, fits) is None


def test_half_round_report_shows_the_rated_speeds_and_the_grid(study):
    d, _ = study
    with open(d / "tables" / "threshold-speeds.csv", newline="") as f:
        rows = [r for r in csv.DictReader(f) if not r["height_m"].startswith("#")]
    assert [float(r["height_m"]) for r in rows] == pytest.approx(HEIGHTS)
    thresholds = json.loads((d / "thresholds.json").read_text())["rows"]
    assert [float(r["speed_kmh"]) for r in rows] == pytest.approx([r["speed_kmh"] for r in thresholds])
    html = (d / "report.html").read_text()
    assert "Per half-round height, the speed at which the driver-seat shock peak y5 reaches 25 m/s²" in html
    assert "crossing the half-round: 4 half-round heights x 5 speeds" in html
    assert "Half-round height [m]" in html and "Wall height [m]" not in html  # the kind names the size variable
    with open(d / "tables" / "shock-grid.csv", newline="") as f:
        grid = [r for r in csv.reader(f) if not r[0].startswith("#")]
    assert len(grid) == 1 + len(HEIGHTS)  # header, one row per height
    kept = float(grid[-1][1])  # the not_passed run at 0.4 m and 10 km/h keeps its shock peak
    assert kept == pytest.approx(half_round_y5(0.4, 10.0))
    assert np.isclose(float(grid[1][2]), half_round_y5(0.1, 17.5))
