"""Study runner with worker processes and Dask: same tables, Ctrl-C and resume, a dying worker."""
from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
import test_runner_support as fake  # noqa: E402

from study.execution.runner import run_study  # noqa: E402

pytest.importorskip("distributed")


def _without_wall_time(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return [{k: v for k, v in row.items() if k != "wall_time_s"} for row in csv.DictReader(f)]


def _finished_ids(out: Path) -> list[list[float]]:
    """[speed, width] of every run folder holding a finished-run record."""
    return [fake.run_id(json.loads((d / "scenario.json").read_text()))
            for d in sorted((out / "runs").glob("*")) if (d / "responses.json").is_file()]


def _counted(counter: Path) -> list[list[float]]:
    return [json.loads(line) for line in counter.read_text().splitlines()] if counter.exists() else []


def test_processes_and_a_dask_local_cluster_give_the_serial_table(tmp_path):
    common = dict(simulate_fn=fake.fake_simulate, responses_fn=fake.fake_responses, progress=False)
    run_study(fake.fake_study(), tmp_path / "serial", executor="serial", **common)
    run_study(fake.fake_study(), tmp_path / "processes", executor="processes", jobs=2, **common)
    summary = run_study(fake.fake_study(), tmp_path / "dask", executor="dask", dask_address="local:2", **common)
    assert summary.outcomes["completed"] == 12
    for name in ("table.csv", "test.csv"):
        serial = _without_wall_time(tmp_path / "serial" / name)
        assert _without_wall_time(tmp_path / "processes" / name) == serial
        assert _without_wall_time(tmp_path / "dask" / name) == serial
    assert json.loads((tmp_path / "dask" / "study.json").read_text())["executor"]["workers"] == 2


@pytest.mark.parametrize("target", ["process group", "driver only"])
def test_an_interrupted_study_resumes_without_recomputing_finished_runs(tmp_path, monkeypatch, target):
    out, counter = tmp_path / "study", tmp_path / "counter.txt"
    # runs after the third wait at a gate that is never opened: the study is surely running when interrupted
    env = dict(os.environ, FAKE_SIM_COUNTER=str(counter), FAKE_SIM_GATE=str(tmp_path / "gate"), FAKE_SIM_GATE_AFTER="3")
    code = (f"import sys; sys.path.insert(0, {str(Path(__file__).parent)!r}); "
            f"import test_runner_support as s; s.interrupted_main({str(out)!r})")
    proc = subprocess.Popen([sys.executable, "-c", code], env=env, start_new_session=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    while len(_finished_ids(out)) < 3:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "the fake study did not start"
        time.sleep(0.02)
    if target == "process group":  # Ctrl-C at a terminal
        os.killpg(proc.pid, signal.SIGINT)
    else:  # kill -INT <driver>: the driver must stop its workers
        proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err.decode()
    _assert_group_gone(proc.pid)
    finished = _finished_ids(out)
    assert 3 <= len(finished) < 12
    assert json.loads((out / "study.json").read_text())["status"] == "interrupted"

    before = len(_counted(counter))
    monkeypatch.setenv("FAKE_SIM_COUNTER", str(counter))
    monkeypatch.setenv("FAKE_SIM_SLEEP_S", "0")
    summary = run_study(fake.fake_study(), out, executor="serial", simulate_fn=fake.fake_simulate,
                        responses_fn=fake.fake_responses, progress=False)
    recomputed = _counted(counter)[before:]
    assert not [run for run in recomputed if run in finished]
    assert summary.cached == len(finished) and summary.computed == 12 - len(finished) == len(recomputed)
    rows = _without_wall_time(out / "table.csv") + _without_wall_time(out / "test.csv")
    assert len(rows) == 12 and all(r["outcome"] == "completed" and r["y5_shock_peak_mps2"] for r in rows)


def test_a_worker_that_dies_fails_its_own_run_only(tmp_path):
    summary = run_study(fake.fake_study(), tmp_path, executor="processes", jobs=2, simulate_fn=fake.crashing_simulate,
                        responses_fn=fake.fake_responses, progress=False)
    rows = _without_wall_time(tmp_path / "table.csv")
    crashed = [r for r in rows if r["outcome"] != "completed"]
    assert [(r["width_m"], r["speed_kmh"], r["outcome"]) for r in crashed] == [("2.3", "20.0", "failed")]
    assert "worker process died" in crashed[0]["reason"] and crashed[0]["y5_shock_peak_mps2"] == ""
    assert summary.outcomes == {"completed": 11, "failed": 1, "not_passed": 0}


def _assert_group_gone(pgid: int, timeout_s: float = 10.0) -> None:
    """No process of the interrupted study (driver or worker) is left."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.05)
    os.killpg(pgid, signal.SIGKILL)
    pytest.fail("worker processes outlived the interrupted study")
