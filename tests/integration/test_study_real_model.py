"""A tiny road study with the real model (Exudyn) and the real indices, through the YAML loader.

Two grid points and one test point of 0.3 s driving each, in two worker processes; then the same
study again, which must compute nothing.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path


ROOT = Path(__file__).resolve().parents[2]
VEHICLE = ROOT / "scenarios" / "vehicles" / "reference.yaml"

BASE = f"""kind: run
name: tiny_road
vehicle: {VEHICLE}
terrain:
  type: iso8608
  gd_n0_m3: 2.56e-4
  seed: 1
  length_m: 60.0
  lead_in_m: 2.0
speed_kmh: 20.0
duration_s: 0.3
settle_s: 0.2
sample_rate_hz: 500.0
"""

STUDY = """kind: study
name: tiny
study_type: road
base: base.yaml
variables:
  - {name: speed_kmh, path: speed_kmh, min: 15.0, max: 25.0, levels: 2}
design: {method: grid}
test_points: {count: 1, seed: 2}
report: {evaluation_start_s: 0.05}
"""


def test_a_tiny_road_study_with_the_real_model(tmp_path):
    from study.config.loader import load_study
    from study.execution.runner import run_study

    (tmp_path / "base.yaml").write_text(BASE)
    (tmp_path / "study.yaml").write_text(STUDY)
    loaded = load_study(tmp_path / "study.yaml")
    summary = run_study(loaded, tmp_path / "out", executor="processes", jobs=2, progress=False)
    assert summary.computed == 3, summary.text()
    with open(tmp_path / "out" / "table.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [row["speed_kmh"] for row in rows] == ["15.0", "25.0"]
    for row in rows:
        assert row["outcome"] == "completed", row["reason"]
        for name in ("y1_driver_av_mps2", "y2_driver_awz_mps2", "y3_travel_rms_m", "y4_gunner_av_mps2"):
            assert math.isfinite(float(row[name])) and float(row[name]) >= 0.0
        run = tmp_path / "out" / "runs" / row["run_key"]
        assert (run / "timeseries.csv").is_file() and (run / "run.log").stat().st_size > 0
    again = run_study(loaded, tmp_path / "out", executor="serial", progress=False)
    assert again.computed == 0 and again.cached == 3
