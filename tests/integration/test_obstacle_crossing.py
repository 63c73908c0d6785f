"""Obstacle crossings of the full model at 6 km/h (slow: about 100 s wall each; `pytest -m slow`).

The paper (section 5): a 2.70 m trench passes, 2.75 m fails; a 0.9 m wall passes, 1.0 m fails.
Measured with model 0.4.0 (obstacle 7 m ahead, scenarios/checks): the trench limit between 2.75 and
2.78 m (static method 2.68 m, set by the idler), the wall limit between 0.95 and 1.00 m (first
stage 0.85 m, its no-lift bound 0.97 m, second stage 1.28 m); benchmarks/RESULTS.md. Beyond the limit the run must come back as ``not_passed``
with a reason saying where the vehicle is held, not as an error, and a study holding such runs finishes.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from study.config.loader import load_run_scenario

REPO = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.slow


def _crossing(name: str, **terrain):
    from study.run.simulate import simulate

    scenario = load_run_scenario(REPO / "scenarios" / "checks" / f"{name}.yaml")
    return simulate(scenario.model_copy(update={"terrain": scenario.terrain.model_copy(update=terrain)}))


@pytest.mark.parametrize("name, size, outcome", [
    ("trench_2p7_6kmh", {"width_m": 2.75}, "completed"),
    ("trench_2p7_6kmh", {"width_m": 2.8}, "not_passed"),
    ("wall_0p9_6kmh", {"height_m": 0.95}, "completed"),
    ("wall_0p9_6kmh", {"height_m": 1.0}, "not_passed"),
])
def test_crossing_outcome(name, size, outcome):
    result = _crossing(name, **size)
    assert result.outcome == outcome, result.reason
    if outcome == "not_passed":
        held = result.reason.partition("; ")[2]   # where the vehicle is held (study.run.crossing)
        assert ("trench" if "width_m" in size else "wall") in held, result.reason


STUDY = """kind: study
name: beyond_the_limits
study_type: {kind}
base: {base}
variables:
  - {{name: {var}, path: terrain.{var}, min: {low}, max: {high}, levels: 2}}
design: {{method: grid}}
responses: [y5_shock_peak_mps2]
"""


@pytest.mark.parametrize("kind, base, var, low, high", [
    ("trench", "trench_2p7_6kmh.yaml", "width_m", 2.7, 3.1),    # 0.3 m beyond the simulated limit
    ("wall", "wall_0p9_6kmh.yaml", "height_m", 0.9, 1.2),       # 0.2 m beyond it
])
def test_a_study_with_an_impassable_obstacle_finishes(tmp_path, kind, base, var, low, high):
    import csv

    from study.config.loader import load_study
    from study.execution.runner import run_study

    path = tmp_path / "study.yaml"
    path.write_text(STUDY.format(kind=kind, base=REPO / "scenarios" / "checks" / base, var=var, low=low, high=high))
    summary = run_study(load_study(path), tmp_path / "out", executor="processes", jobs=2, progress=False)
    with open(tmp_path / "out" / "table.csv", newline="") as f:
        rows = {float(row[var]): row for row in csv.DictReader(f)}
    assert rows[low]["outcome"] == "completed", rows[low]["reason"]
    assert rows[high]["outcome"] == "not_passed", summary.text()
    assert any(word in rows[high]["reason"] for word in ("stuck", "tipped", "fell into the trench"))
    assert float(rows[high]["y5_shock_peak_mps2"]) > 0.0  # the shock on the way is kept
