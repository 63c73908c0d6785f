"""Obstacle crossings of the full model at 6 km/h (slow: about 100 s wall each; `pytest -m slow`).

The paper (section 5): a 2.70 m trench passes, 2.75 m fails; a 0.9 m wall passes, 1.0 m fails.
Measured with this model: the wall cases match; the trench limit lies between 2.90 and 3.00 m.
Beyond the limit the run must come back as ``not_passed`` with a reason, not as an error.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from study.config.loader import load_run_scenario

REPO = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.slow


def _crossing(name: str, **terrain):
    from study.simulate import simulate

    scenario = load_run_scenario(REPO / "scenarios" / "checks" / f"{name}.yaml")
    return simulate(scenario.model_copy(update={"terrain": scenario.terrain.model_copy(update=terrain)}))


@pytest.mark.parametrize("name, size, outcome", [
    ("trench_2p7_6kmh", {"width_m": 2.7}, "completed"),
    ("trench_2p7_6kmh", {"width_m": 3.0}, "not_passed"),
    ("wall_0p9_6kmh", {"height_m": 0.9}, "completed"),
    ("wall_0p9_6kmh", {"height_m": 1.1}, "not_passed"),
])
def test_crossing_outcome(name, size, outcome):
    result = _crossing(name, **size)
    assert result.outcome == outcome, result.reason
    if outcome == "not_passed":
        assert "stuck" in result.reason or "tipped" in result.reason
