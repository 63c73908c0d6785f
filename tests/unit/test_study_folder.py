"""A study folder owned by one process: a second study on it is refused naming the owner, a stale
lock is taken over, finished runs are never deleted by a run that did not compute them, a folder
of another study is refused unless forced, derived files never outlive their inputs, and the
local workers die with their driver."""
from __future__ import annotations

import csv
import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
import test_runner_support as fake  # noqa: E402

from study.shared.errors import InputError  # noqa: E402
from study.execution.runner import execute_run, run_study  # noqa: E402
from study.answers.pipeline import after_study  # noqa: E402

HERE = str(Path(__file__).parent)
LOCK_FILE = "study.lock"
COMMON = dict(simulate_fn=fake.fake_simulate, responses_fn=fake.fake_responses, progress=False)

#: A driver running the fake study in ``out`` with 1 worker process, then fit and report; exit code
#: 2 and the problems on stderr for bad input, as the command line does.
DRIVER = """
import sys
sys.path.insert(0, {here!r})
import test_runner_support as fake
from study.shared.errors import InputError
from study.execution.runner import run_study
from study.answers.pipeline import after_study
try:
    run_study(fake.fake_study(), {out!r}, executor="processes", jobs={jobs}, simulate_fn=fake.fake_simulate,
              responses_fn=fake.fake_responses, progress=False)
    after_study({out!r}, log=lambda m: None)
except InputError as exc:
    print(exc, file=sys.stderr)
    sys.exit(2)
"""


def _driver(out: Path, env: dict, jobs: int = 1) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", DRIVER.format(here=HERE, out=str(out), jobs=jobs)],
                            env=dict(os.environ, **env), start_new_session=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def _finished(out: Path) -> list[Path]:
    return [d for d in sorted((out / "runs").glob("*")) if (d / "responses.json").is_file()]


def _wait_for(condition, proc: subprocess.Popen, timeout_s: float = 60.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.02)


def _rows(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return [{k: v for k, v in row.items() if k != "wall_time_s"} for row in csv.DictReader(f)]


def test_a_second_study_on_a_running_folder_exits_2_and_every_run_stays_whole(tmp_path):
    out, counter, gate = tmp_path / "study", tmp_path / "counter.txt", tmp_path / "gate"
    # the first study's third run waits at the gate until the second study has been refused
    env = {"FAKE_SIM_COUNTER": str(counter), "FAKE_SIM_GATE": str(gate), "FAKE_SIM_GATE_AFTER": "2"}
    first = _driver(out, env)
    try:
        _wait_for(lambda: len(_finished(out)) >= 2, first)
        second = _driver(out, env)
        _, err = second.communicate(timeout=60)
        assert second.returncode == 2, err.decode()
        assert f"pid {first.pid} on host {socket.gethostname()}" in err.decode()
    finally:
        gate.touch()  # also when an assertion failed: the first study must not wait out its gated runs
    _, err = first.communicate(timeout=120)
    assert first.returncode == 0, err.decode()

    computed = [tuple(json.loads(line)) for line in counter.read_text().splitlines()]
    assert len(computed) == len(set(computed)) == 12  # every run computed once, by the first study
    runs = sorted((out / "runs").glob("*"))
    assert len(runs) == 12
    for run in runs:
        assert {"responses.json", "timeseries.csv", "summary.json", "scenario.json"} <= {p.name for p in run.iterdir()}
        assert "finished: completed" in (run / "run.log").read_text()
    assert not (out / LOCK_FILE).exists()

    single = tmp_path / "single"
    run_study(fake.fake_study(), single, executor="serial", **COMMON)
    after_study(single, log=lambda m: None)
    for name in ("table.csv", "test.csv"):
        assert _rows(out / name) == _rows(single / name)
    for name in ("fit.json", "thresholds.json"):
        assert json.loads((out / name).read_text()) == json.loads((single / name).read_text())


def _hold_lock(folder: Path, then: str) -> subprocess.Popen:
    """A process that takes the folder's lock, prints 'locked', then sleeps or dies by SIGKILL."""
    code = (f"import os, signal, sys, time; from study.execution.folder import FolderLock; "
            f"FolderLock({str(folder)!r}).acquire(); print('locked', flush=True); "
            + ("os.kill(os.getpid(), signal.SIGKILL)" if then == "die" else "time.sleep(60)"))
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdout.readline().strip() == b"locked"
    return proc


def test_a_live_owner_is_named_and_a_dead_one_is_taken_over(tmp_path):
    out = tmp_path / "study"
    owner = _hold_lock(out, "sleep")
    try:
        with pytest.raises(InputError, match=f"in use by pid {owner.pid} on host {socket.gethostname()}"):
            run_study(fake.fake_study(), out, executor="serial", **COMMON)
        assert not (out / "runs").exists()  # refused before any run
    finally:
        owner.kill()
        owner.wait()
    dead = _hold_lock(tmp_path / "stale", "die")
    dead.wait()
    assert json.loads((tmp_path / "stale" / LOCK_FILE).read_text())["pid"] == dead.pid
    summary = run_study(fake.fake_study(), tmp_path / "stale", executor="serial", **COMMON)
    assert summary.outcomes["completed"] == 12
    assert not (tmp_path / "stale" / LOCK_FILE).exists()


def test_the_lock_is_reentrant_in_one_process(tmp_path):
    from study.execution.folder import FolderLock

    with FolderLock(tmp_path) as outer:
        with FolderLock(tmp_path):
            assert (tmp_path / LOCK_FILE).exists()
        assert (tmp_path / LOCK_FILE).exists() and outer.depth == 1
    assert not (tmp_path / LOCK_FILE).exists()


def test_a_finished_run_is_never_cleared_by_a_run_that_did_not_compute_it(tmp_path):
    study = fake.fake_study()
    run_study(study, tmp_path, executor="serial", **COMMON)
    folder = sorted((tmp_path / "runs").glob("*"))[0]
    scenario = fake.FakeStudy(study.study, study.vehicle).scenario_for(
        {"width_m": 2.0, "speed_kmh": 10.0})
    from study.execution.cache import run_key

    key = run_key(scenario.model_dump(mode="json"), {"start_s": 0.2})
    folder = tmp_path / "runs" / key[:16]
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    record = execute_run(scenario, key, str(folder), {"start_s": 0.2}, fake.fake_simulate, fake.fake_responses)
    assert record == json.loads(before["responses.json"])
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before


def test_run_log_is_not_written_through_a_planted_symlink(tmp_path):
    study = fake.fake_study()
    scenario = study.scenario_for({"width_m": 2.0, "speed_kmh": 10.0})
    folder = tmp_path / "runs" / "planted"
    folder.mkdir(parents=True)
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    (folder / "run.log").symlink_to(victim)
    with pytest.raises(OSError):
        execute_run(scenario, "k" * 64, str(folder), {"start_s": 0.2}, fake.fake_simulate, fake.fake_responses)
    assert victim.read_text() == "precious\n"


def test_a_folder_of_another_study_is_refused_unless_forced(tmp_path):
    run_study(fake.fake_study(), tmp_path, executor="serial", **COMMON)
    other = fake.fake_study()
    other.study.name = "another"
    with pytest.raises(InputError, match="holds another study \\('fake', not 'another'\\)"):
        run_study(other, tmp_path, executor="serial", **COMMON)
    summary = run_study(other, tmp_path, executor="serial", force=True, **COMMON)
    assert summary.computed == 12
    assert json.loads((tmp_path / "study.json").read_text())["name"] == "another"


def test_a_smaller_second_study_leaves_no_surface_threshold_or_passability_of_the_first(tmp_path):
    from study.answers.passability import passability

    run_study(fake.fake_study(), tmp_path, executor="serial", **COMMON)
    after_study(tmp_path, log=lambda m: None)
    assert (tmp_path / "fit.json").is_file() and (tmp_path / "thresholds.json").is_file()
    heavier = fake.make_vehicle().model_copy(deep=True)
    heavier.hull.mass_kg *= 1.5
    (tmp_path / "passability.json").write_text(json.dumps(passability(heavier)))

    messages = []
    run_study(fake.fake_study(method="random", test_count=0), tmp_path, executor="serial", **COMMON)
    after_study(tmp_path, log=messages.append)
    assert any("at least 8 needed" in m for m in messages)
    assert not (tmp_path / "fit.json").exists() and not (tmp_path / "thresholds.json").exists()
    assert not (tmp_path / "passability.json").exists()  # it was another vehicle's
    fresh = tmp_path.parent / (tmp_path.name + "-fresh")
    run_study(fake.fake_study(method="random", test_count=0), fresh, executor="serial", **COMMON)
    after_study(fresh, log=lambda m: None)
    assert _report_text(tmp_path) == _report_text(fresh)  # as if the first study had never been there


def _report_text(folder: Path) -> str:
    """report.html without what differs between two folders of the same runs: the folder's name,
    times and wall times, and the hashes of files that hold them."""
    import re

    text = (folder / "report.html").read_text().replace(str(folder), "DIR")
    text = re.sub(r"[0-9a-f]{64}", "SHA", text)
    text = re.sub(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\+00:00", "TIME", text)
    # the study's (study.json) and the sum of its runs' (model summary)
    walls = r"<td[^>]*>(Wall time of the study \[s\]|Total wall time of the runs)</td>\s*<td class=\"num\">[0-9.,]+</td>"
    text = re.sub(walls, "WALL", text)
    return re.sub(r">0\.0\d+<", ">WALL<", text)  # the runs' (fake runs take milliseconds)


def test_a_passability_of_the_same_vehicle_is_kept(tmp_path):
    from study.answers.passability import passability

    run_study(fake.fake_study(), tmp_path, executor="serial", **COMMON)
    verified = passability(fake.make_vehicle())
    verified["trench"]["simulated_limit_m"] = 2.76  # as run-study passability --verify --out writes it
    (tmp_path / "passability.json").write_text(json.dumps(verified))
    run_study(fake.fake_study(method="random"), tmp_path, executor="serial", **COMMON)
    assert json.loads((tmp_path / "passability.json").read_text())["trench"]["simulated_limit_m"] == 2.76


def _session_pids(sid: int) -> list[int]:
    pids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) == sid and fields[0] != "Z":
            pids.append(int(stat.parent.name))
    return pids


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
def test_workers_die_with_a_killed_driver(tmp_path):
    out = tmp_path / "study"
    driver = _driver(out, {"FAKE_SIM_SLEEP_S": "30"}, jobs=2)
    _wait_for(lambda: len(list((out / "runs").glob("*/run.log"))) >= 2, driver)
    workers = [pid for pid in _session_pids(driver.pid) if pid != driver.pid]
    assert len(workers) >= 2
    driver.send_signal(signal.SIGKILL)
    driver.wait()
    deadline = time.monotonic() + 10.0
    while _session_pids(driver.pid) and time.monotonic() < deadline:
        time.sleep(0.1)
    left = _session_pids(driver.pid)
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    assert not left, "worker processes outlived their killed driver"


def test_result_files_honour_the_umask(tmp_path):
    from study.shared.files import write_json

    previous = os.umask(0o027)
    try:
        write_json(tmp_path / "a.json", {"x": 1})
    finally:
        os.umask(previous)
    assert (tmp_path / "a.json").stat().st_mode & 0o777 == 0o640


def _interrupting_simulate(scenario, progress=False, log=None):
    raise KeyboardInterrupt  # Ctrl-C during the first run


def test_an_interrupted_takeover_leaves_no_table_of_the_study_before(tmp_path):
    run_study(fake.fake_study(), tmp_path, executor="serial", **COMMON)
    after_study(tmp_path, log=lambda m: None)
    other = fake.fake_study(method="random")
    other.study.name = "another"
    with pytest.raises(KeyboardInterrupt):
        run_study(other, tmp_path, executor="serial", force=True, simulate_fn=_interrupting_simulate,
                  responses_fn=fake.fake_responses, progress=False)
    assert json.loads((tmp_path / "study.json").read_text())["name"] == "another"
    left = {p.name for p in tmp_path.iterdir()}
    assert not left & {"table.csv", "test.csv", "fit.json", "thresholds.json", "report.html", "report.xlsx"}


def test_run_study_run_on_a_folder_in_use_exits_2_naming_the_owner(tmp_path, capsys):
    from study.cli import main

    owner = _hold_lock(tmp_path / "study", "sleep")
    try:
        code = main(["run", str(Path(__file__).resolve().parents[2] / "scenarios" / "quick.yaml"),
                     "--out", str(tmp_path / "study"), "--quiet"])
    finally:
        owner.kill()
        owner.wait()
    err = capsys.readouterr().err
    assert code == 2 and f"in use by pid {owner.pid} on host {socket.gethostname()}" in err, err
    assert not (tmp_path / "study" / "runs").exists()
