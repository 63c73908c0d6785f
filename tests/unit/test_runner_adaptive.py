"""Adaptive studies through the runner: batches through the cache and the executors, resume after
an interruption with the same points, not_passed and failed runs, adaptive.json, study-file checks.

The fake study is the runner tests' (trench width 2.0-2.6 m x speed 10-30 km/h, fake signals whose
shock peak is 0.05 * speed * width), with the limit set to 2.5 m/s^2: the threshold is 50 / width
km/h (25 km/h at 2.0 m, 19.2 km/h at 2.6 m).
"""
from __future__ import annotations

import csv
import json
import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
import test_runner_support as fake  # noqa: E402

from study.config.study_file import StudyFile  # noqa: E402
from study.execution.adaptive_runs import design_value  # noqa: E402
from study.execution.runner import run_study  # noqa: E402
from study.run.results import RunResult  # noqa: E402

LIMIT = 2.5
#: The fake shock peak is the sine's largest sample: 250 Hz samples of a 2 Hz sine reach 1 to 1e-3.
PEAK_TOLERANCE_KMH = 0.5


def adaptive_study(budget: int = 12, initial: int = 6, batch: int = 2, test_count: int = 2) -> fake.FakeStudy:
    study = StudyFile(
        name="fake-adaptive", study_type="trench", base="unused.yaml",
        variables=[{"name": "width_m", "path": "terrain.width_m", "min": 2.0, "max": 2.6, "levels": 3},
                   {"name": "speed_kmh", "path": "speed_kmh", "min": 10.0, "max": 30.0}],
        design={"method": "adaptive", "budget": budget, "initial": initial, "batch": batch, "seed": 0,
                # no early stop: every test sees the whole budget (the fake peak is linear in ln speed and
                # ln width, which the log model pins to a band of 0.003 km/h after 10 runs)
                "tolerance": 1e-6},
        test_points={"count": test_count, "seed": 7}, responses=["y5_shock_peak_mps2"],
        thresholds={"y5_shock_peak_mps2": LIMIT}, report={"evaluation_start_s": 0.2})
    return fake.FakeStudy(study, fake.make_vehicle())


def interrupting_simulate(scenario, progress=False, log=None):
    """:func:`fake_simulate` until the counter file holds ``FAKE_SIM_INTERRUPT_AFTER`` runs, then
    Ctrl-C (KeyboardInterrupt) in the middle of the next run."""
    counter = Path(os.environ["FAKE_SIM_COUNTER"])
    done = len(counter.read_text().splitlines()) if counter.exists() else 0
    if done >= int(os.environ["FAKE_SIM_INTERRUPT_AFTER"]):
        raise KeyboardInterrupt
    return fake.fake_simulate(scenario, progress, log)


def obstacle_simulate(scenario, progress=False, log=None):
    """Not passed on the widest trenches at low speed, failed in one corner, else :func:`fake_simulate`."""
    width, speed = scenario.terrain.width_m, scenario.speed_kmh
    if width >= 2.45 and speed <= 14.0:
        return RunResult("not_passed", reason="hull stuck in the trench",
                         timeseries=fake._signals(scenario, 0.5 * scenario.drive_time_s))
    if width <= 2.15 and speed >= 27.0:
        return RunResult("failed", reason="contact search failed")
    return fake.fake_simulate(scenario, progress, log)


@pytest.fixture
def counter(tmp_path, monkeypatch) -> Path:
    path = tmp_path / "counter.txt"
    monkeypatch.setenv("FAKE_SIM_COUNTER", str(path))
    monkeypatch.setenv("FAKE_SIM_SLEEP_S", "0")
    return path


def _run(study, out, **kw):
    kw.setdefault("simulate_fn", fake.fake_simulate)
    kw.setdefault("executor", "serial")
    return run_study(study, out, responses_fn=fake.fake_responses, progress=False, **kw)


def _rows(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return [{k: v for k, v in row.items() if k != "wall_time_s"} for row in csv.DictReader(f)]


def _counted(counter: Path) -> list[list[float]]:
    return [json.loads(line) for line in counter.read_text().splitlines()] if counter.exists() else []


def test_an_adaptive_study_runs_its_batches_and_writes_the_curve(tmp_path, counter):
    summary = _run(adaptive_study(), tmp_path)
    assert (summary.training, summary.test, summary.computed, summary.cached) == (12, 2, 14, 0)
    rows = _rows(tmp_path / "table.csv")
    document = json.loads((tmp_path / "adaptive.json").read_text())
    assert [p["batch"] for p in document["points"]] == [0] * 6 + [1, 1, 2, 2, 3, 3]
    assert [(float(r["width_m"]), float(r["speed_kmh"])) for r in rows] == [
        (p["width_m"], p["speed_kmh"]) for p in document["points"]]  # the table is in the order chosen
    assert [r["run_key"] for r in rows] == [p["run_key"] for p in document["points"]]
    assert document["stop_reason"] == "budget" and document["limits"] == {"y5_shock_peak_mps2": LIMIT}
    # the fake peak is a sampled sine's largest value: scatter far below 1 % (its sd of ln y5)
    assert document["noise"]["y5_shock_peak_mps2"]["log"] is True
    assert document["noise"]["y5_shock_peak_mps2"]["sd"] < 0.01
    for level in document["levels"]:  # widths 2.0, 2.3, 2.6
        assert level["threshold"] == pytest.approx(50.0 / level["width_m"], abs=PEAK_TOLERANCE_KMH)
        assert level["low"] <= level["threshold"] <= level["high"]
    assert len(document["curve"]["width_m"]) == 41
    info = json.loads((tmp_path / "study.json").read_text())
    assert info["status"] == "finished" and info["design"]["method"] == "adaptive"
    assert info["runs"]["training"]["completed"] == 12
    # and on through the surrogates, the thresholds and the report
    from study.answers.pipeline import after_study

    written = after_study(tmp_path, log=lambda message: None)
    assert {"fit", "thresholds", "html"} <= set(written)


def test_an_interrupted_adaptive_study_resumes_and_ends_with_the_same_points(tmp_path, counter, monkeypatch):
    _run(adaptive_study(), tmp_path / "straight")
    straight = _counted(counter)
    counter.unlink()
    # killed during its third batch: the initial design (6 runs) and two batches (4 runs) are finished
    monkeypatch.setenv("FAKE_SIM_INTERRUPT_AFTER", "10")
    with pytest.raises(KeyboardInterrupt):
        _run(adaptive_study(), tmp_path / "resumed", simulate_fn=interrupting_simulate)
    info = json.loads((tmp_path / "resumed" / "study.json").read_text())
    assert info["status"] == "interrupted" and info["runs"]["training"]["completed"] == 10
    assert not (tmp_path / "resumed" / "table.csv").exists()
    summary = _run(adaptive_study(), tmp_path / "resumed")
    runs = _counted(counter)
    assert len(runs) == 14 and len({tuple(r) for r in runs}) == 14  # no finished run recomputed
    assert summary.computed == 4 and summary.cached == 10
    assert runs == straight  # the same points, in the same order
    for name in ("table.csv", "test.csv"):
        assert _rows(tmp_path / "resumed" / name) == _rows(tmp_path / "straight" / name)


def test_not_passed_runs_lie_beyond_the_limit_and_failed_runs_do_not_stop_the_design(tmp_path, counter):
    summary = _run(adaptive_study(budget=14), tmp_path, simulate_fn=obstacle_simulate)
    assert summary.training == 14
    document = json.loads((tmp_path / "adaptive.json").read_text())
    outcomes = [p["outcome"] for p in document["points"]]
    assert "not_passed" in outcomes and "failed" in outcomes
    # beyond the limit at the lowest speed on the widest trench: the threshold is the lower bound
    assert document["levels"][-1]["threshold"] == 10.0
    assert document["levels"][0]["threshold"] == pytest.approx(25.0, abs=1.0)


def test_design_values_of_run_records():
    limits = {"y5_shock_peak_mps2": 25.0}
    assert design_value({"outcome": "completed", "responses": {"y5_shock_peak_mps2": 3.0}}, limits) == {
        "y5_shock_peak_mps2": 3.0}
    assert design_value({"outcome": "completed", "responses": {}}, limits) == {"y5_shock_peak_mps2": None}
    assert design_value({"outcome": "not_passed", "responses": {"y5_shock_peak_mps2": 3.0}}, limits) == {
        "y5_shock_peak_mps2": float("inf")}
    assert design_value({"outcome": "failed", "responses": {}}, limits) is None
    assert design_value(None, limits) is None


def test_the_batches_run_through_worker_processes_with_the_same_points(tmp_path, counter):
    _run(adaptive_study(budget=6, initial=4, test_count=0), tmp_path / "serial")
    _run(adaptive_study(budget=6, initial=4, test_count=0), tmp_path / "processes", executor="processes", jobs=2)
    assert _rows(tmp_path / "processes" / "table.csv") == _rows(tmp_path / "serial" / "table.csv")


def test_make_design_refuses_an_adaptive_study():
    from study.design.points import make_design

    with pytest.raises(ValueError, match="an adaptive design has no fixed points"):
        make_design(adaptive_study().study)
