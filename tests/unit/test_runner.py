"""Study runner in this process: run cache, worker function, tables, failures, the command line."""
from __future__ import annotations

import csv
import hashlib
import json
import platform
import sys
import types
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
import test_runner_support as fake  # noqa: E402

from study import MODEL_VERSION  # noqa: E402
from study.cli import main  # noqa: E402
from study.execution import cache  # noqa: E402
from study.execution.executors import SerialExecutor, make_backend, parse_dask_address  # noqa: E402
from study.execution.runner import StudyRunError, execute_run, processor_name, run_study  # noqa: E402


def _run(study, out, **kw):
    kw.setdefault("simulate_fn", fake.fake_simulate)
    kw.setdefault("responses_fn", fake.fake_responses)
    return run_study(study, out, executor="serial", progress=False, **kw)


def _rows(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _without_wall_time(path: Path) -> list[dict]:
    return [{k: v for k, v in row.items() if k != "wall_time_s"} for row in _rows(path)]


def _counted(counter: Path) -> list[list[float]]:
    return [json.loads(line) for line in counter.read_text().splitlines()] if counter.exists() else []


@pytest.fixture
def counter(tmp_path, monkeypatch) -> Path:
    path = tmp_path / "counter.txt"
    monkeypatch.setenv("FAKE_SIM_COUNTER", str(path))
    monkeypatch.setenv("FAKE_SIM_SLEEP_S", "0")
    return path


# -- cache -------------------------------------------------------------------------------------

def test_run_key_is_canonical_and_covers_scenario_evaluation_and_model_version():
    scenario = {"speed_kmh": 10.0, "terrain": {"type": "wall", "height_m": 0.4}}
    reordered = {"terrain": {"height_m": 0.4, "type": "wall"}, "speed_kmh": 10.0}
    key = cache.run_key(scenario, {"start_s": 0.0})
    assert len(key) == 64 and key == cache.run_key(reordered, {"start_s": 0.0}, MODEL_VERSION)
    assert key != cache.run_key(scenario, {"start_s": 0.5})
    assert key != cache.run_key(scenario, {"start_s": 0.0}, "another model")
    assert key != cache.run_key(dict(scenario, speed_kmh=10.000000001), {"start_s": 0.0})
    assert cache.run_folder("runs", key) == Path("runs") / key[:16]


def test_a_record_counts_only_for_its_own_key_and_needs_run_rules(tmp_path):
    assert cache.read_record(tmp_path, "k" * 64) is None
    cache.write_record(tmp_path, {"run_key": "k" * 64, "outcome": "failed"})
    assert cache.read_record(tmp_path, "k" * 64)["outcome"] == "failed"
    assert cache.read_record(tmp_path, "j" * 64) is None
    (tmp_path / cache.RECORD_FILE).write_text("{half a file")
    assert cache.read_record(tmp_path, "k" * 64) is None
    failed, done = {"outcome": "failed"}, {"outcome": "not_passed"}
    assert cache.needs_run(None) and cache.needs_run(done, force=True)
    assert not cache.needs_run(failed) and cache.needs_run(failed, retry_failed=True)
    assert not cache.needs_run(done, retry_failed=True)


# -- worker ------------------------------------------------------------------------------------

def test_worker_writes_the_run_folder_with_responses_last(tmp_path):
    study = fake.fake_study()
    scenario = study.scenario_for({"width_m": 2.3, "speed_kmh": 20.0})
    folder = tmp_path / "run"
    record = execute_run(scenario, "a" * 64, str(folder), {"start_s": 0.2}, fake.fake_simulate, fake.fake_responses)
    assert record == json.loads((folder / "responses.json").read_text())
    assert record["outcome"] == "completed" and record["reason"] == ""
    assert set(record["responses"]) == {
        "y1_driver_av_mps2", "y2_driver_awz_mps2", "y3_travel_rms_m", "y4_gunner_av_mps2",
        "y5_shock_peak_mps2", "driver_absorbed_power_w"}  # the NaN response is dropped
    assert json.loads((folder / "scenario.json").read_text()) == scenario.model_dump(mode="json")
    for name in ("timeseries.csv", "summary.json"):
        assert (folder / name).stat().st_mtime_ns <= (folder / "responses.json").stat().st_mtime_ns
    log = (folder / "run.log").read_text()
    assert "fake run at 20.0 km/h" in log and "finished: completed" in log


def test_worker_records_failures_and_keeps_only_the_shock_peak_of_not_passed(tmp_path):
    study = fake.fake_study()
    args = ({"start_s": 0.0}, fake.mixed_simulate, fake.fake_responses)
    raised = execute_run(study.scenario_for({"width_m": 2.6, "speed_kmh": 30.0}), "r" * 64, str(tmp_path / "r"), *args)
    assert raised["outcome"] == "failed" and raised["responses"] == {}
    assert "RuntimeError: solver diverged" in raised["reason"]
    assert "Traceback" in (tmp_path / "r" / "run.log").read_text()
    stuck = execute_run(study.scenario_for({"width_m": 2.6, "speed_kmh": 10.0}), "s" * 64, str(tmp_path / "s"), *args)
    assert stuck["outcome"] == "not_passed" and list(stuck["responses"]) == ["y5_shock_peak_mps2"]
    assert stuck["reason"] == "hull stuck in the trench"
    failed = execute_run(study.scenario_for({"width_m": 2.0, "speed_kmh": 10.0}), "f" * 64, str(tmp_path / "f"), *args)
    assert failed == dict(failed, outcome="failed", reason="contact search failed", responses={})


def test_a_response_evaluation_error_fails_the_run(tmp_path):
    scenario = fake.fake_study().scenario_for({"width_m": 2.0, "speed_kmh": 20.0})
    record = execute_run(scenario, "e" * 64, str(tmp_path), {"wrong": 1}, fake.fake_simulate, fake.fake_responses)
    assert record["outcome"] == "failed" and record["responses"] == {}
    assert record["reason"].startswith("response evaluation raised KeyError")


# -- study -------------------------------------------------------------------------------------

def test_table_layout_design_order_and_study_json(tmp_path, counter):
    summary = _run(fake.fake_study(), tmp_path)
    rows = _rows(tmp_path / "table.csv")
    assert list(rows[0]) == ["point", "width_m", "speed_kmh", "y1_driver_av_mps2", "y2_driver_awz_mps2",
                             "y3_travel_rms_m", "y4_gunner_av_mps2", "y5_shock_peak_mps2",
                             "driver_absorbed_power_w", "outcome", "reason", "wall_time_s", "run_key"]
    assert [(r["point"], r["width_m"], r["speed_kmh"]) for r in rows[:4]] == [
        ("1", "2.0", "10.0"), ("2", "2.0", "20.0"), ("3", "2.0", "30.0"), ("4", "2.3", "10.0")]
    assert all(r["outcome"] == "completed" and r["y1_driver_av_mps2"] for r in rows)
    assert float(rows[2]["y1_driver_av_mps2"]) == pytest.approx(3 * float(rows[0]["y1_driver_av_mps2"]))
    for row in rows:
        assert (tmp_path / "runs" / row["run_key"] / "responses.json").is_file()
    assert len(_rows(tmp_path / "test.csv")) == 3
    info = json.loads((tmp_path / "study.json").read_text())
    assert info["status"] == "finished" and info["model_version"] == MODEL_VERSION
    assert info["runs"]["training"]["completed"] == 9 and info["runs"]["test"]["completed"] == 3
    assert info["seeds"] == {"design": 0, "test_points": 7} and info["evaluation"] == {"start_s": 0.2}
    assert {"numpy", "scipy", "pydantic", "python", "exudyn", "scikit-learn"} <= set(info["package_versions"])
    assert info["processor"] == processor_name() and info["processor"]
    assert info["study_file"] is None and "created" in info and "finished" in info
    assert info["study_type"] == "trench" and info["variables"][0]["name"] == "width_m"
    assert (summary.training, summary.test, summary.computed, summary.cached) == (9, 3, 12, 0)
    assert "12 completed" in summary.text()


def test_the_same_study_twice_gives_identical_tables_and_computes_nothing(tmp_path, counter):
    _run(fake.fake_study(), tmp_path / "a")
    first = {name: (tmp_path / "a" / name).read_bytes() for name in ("table.csv", "test.csv")}
    again = _run(fake.fake_study(), tmp_path / "a")
    assert again.computed == 0 and again.cached == 12 and len(_counted(counter)) == 12
    assert {name: (tmp_path / "a" / name).read_bytes() for name in first} == first
    _run(fake.fake_study(), tmp_path / "b")  # recomputed from scratch elsewhere
    for name in first:
        assert _without_wall_time(tmp_path / "a" / name) == _without_wall_time(tmp_path / "b" / name)


def test_changing_one_maximum_recomputes_only_the_changed_points(tmp_path, counter):
    _run(fake.fake_study(), tmp_path)
    before = {r["run_key"]: r for r in _rows(tmp_path / "table.csv") + _rows(tmp_path / "test.csv")}
    done = len(_counted(counter))
    summary = _run(fake.fake_study(speed_max=40.0), tmp_path)
    after = _rows(tmp_path / "table.csv") + _rows(tmp_path / "test.csv")
    new = [r for r in after if r["run_key"] not in before]
    kept = [r for r in after if r["run_key"] in before]
    # speeds 10, 25, 40 instead of 10, 20, 30: the 3 lowest-speed grid rows stay; test points move
    assert [(r["width_m"], r["speed_kmh"]) for r in kept] == [("2.0", "10.0"), ("2.3", "10.0"), ("2.6", "10.0")]
    assert summary.computed == len(new) == len(_counted(counter)) - done == 9
    for row in kept:
        assert row == before[row["run_key"]] | {"point": row["point"]}


def test_failing_runs_are_recorded_and_the_study_finishes(tmp_path, counter):
    summary = _run(fake.fake_study(), tmp_path, simulate_fn=fake.mixed_simulate)
    rows = {(r["width_m"], r["speed_kmh"]): r for r in _rows(tmp_path / "table.csv")}
    raised, stuck, failed = rows[("2.6", "30.0")], rows[("2.6", "10.0")], rows[("2.0", "10.0")]
    assert raised["outcome"] == "failed" and "solver diverged" in raised["reason"]
    assert failed["outcome"] == "failed" and failed["reason"] == "contact search failed"
    assert stuck["outcome"] == "not_passed" and stuck["reason"] == "hull stuck in the trench"
    assert stuck["y5_shock_peak_mps2"] and not stuck["y1_driver_av_mps2"]
    responses = [c for c in raised if c.startswith("y") or c == "driver_absorbed_power_w"]
    assert all(raised[c] == "" and failed[c] == "" for c in responses)
    assert summary.outcomes == {"completed": 5 + 3, "failed": 2, "not_passed": 2}
    assert any("solver diverged" in line for line in summary.failures)
    # failed runs stay failed until asked; --retry-failed reruns those two only, --force all
    assert _run(fake.fake_study(), tmp_path, simulate_fn=fake.mixed_simulate).computed == 0
    assert _run(fake.fake_study(), tmp_path, simulate_fn=fake.mixed_simulate, retry_failed=True).computed == 2
    assert _run(fake.fake_study(), tmp_path, force=True).computed == 12
    assert {r["outcome"] for r in _rows(tmp_path / "table.csv")} == {"completed"}


def test_the_default_responses_are_the_metrics_indices(tmp_path, counter):
    pytest.importorskip("study.metrics.indices")
    run_study(fake.fake_study(test_count=0), tmp_path, executor="serial", simulate_fn=fake.fake_simulate,
              progress=False)
    rows = _rows(tmp_path / "table.csv")
    for row in rows:
        assert all(float(row[name]) > 0 for name in ("y1_driver_av_mps2", "y2_driver_awz_mps2", "y3_travel_rms_m",
                                                     "y4_gunner_av_mps2", "y5_shock_peak_mps2"))
    y1 = [float(r["y1_driver_av_mps2"]) for r in rows[:3]]  # narrowest trench, 10 -> 30 km/h
    assert y1 == sorted(y1) and y1[0] < y1[-1]


def test_an_unfinished_run_folder_is_rerun(tmp_path, counter):
    _run(fake.fake_study(), tmp_path)
    row = _rows(tmp_path / "table.csv")[4]
    (tmp_path / "runs" / row["run_key"] / "responses.json").unlink()  # as after a kill mid-run
    assert _run(fake.fake_study(), tmp_path).computed == 1
    assert _counted(counter)[-1] == [float(row["speed_kmh"]), float(row["width_m"])]


def test_a_missing_simulation_is_a_runtime_error(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "study.run.simulate", None)
    with pytest.raises(StudyRunError, match="study.run.simulate"):
        run_study(fake.fake_study(), tmp_path, executor="serial", responses_fn=fake.fake_responses)


# -- executors ---------------------------------------------------------------------------------

def test_serial_executor_and_backend_arguments():
    assert SerialExecutor().submit(divmod, 7, 2).result() == (3, 1)
    assert isinstance(SerialExecutor().submit(divmod, 1, 0).exception(), ZeroDivisionError)
    assert parse_dask_address("local:3") == 3 and parse_dask_address("tcp://10.1.2.3:8786") is None
    for bad in ("local:0", "local:x", ""):
        with pytest.raises(ValueError):
            parse_dask_address(bad)
    with pytest.raises(ValueError, match="unknown executor"):
        make_backend("threads")
    assert make_backend("processes", jobs=3).workers == 3


# -- command line ------------------------------------------------------------------------------

@pytest.fixture
def fake_cli(monkeypatch, counter):
    """`run-study run` on the fake study, in this process, with a recording after_study."""
    import study.config.loader
    import study.execution.runner as runner

    real = runner.run_study
    monkeypatch.setattr(study.config.loader, "load_study", lambda path: fake.fake_study())
    monkeypatch.setattr(runner, "run_study", lambda loaded, out, **kw: real(
        loaded, out, **dict(kw, executor="serial", simulate_fn=fake.fake_simulate, responses_fn=fake.fake_responses)))
    calls = []

    def after_study(study_dir):
        calls.append(study_dir)
        return {"html": study_dir / "report.html", "excel": study_dir / "report.xlsx"}
    monkeypatch.setitem(sys.modules, "study.answers.pipeline", types.SimpleNamespace(after_study=after_study))
    return calls


def test_cli_runs_the_study_then_the_report_step(tmp_path, fake_cli, capsys):
    assert main(["run", "fake.yaml", "--out", str(tmp_path), "--quiet"]) == 0
    assert fake_cli == [tmp_path]
    out = capsys.readouterr().out
    assert "study fake: 9 training + 3 test points: 12 completed" in out
    assert out.splitlines()[-1] == f"report: {tmp_path / 'report.html'} and {tmp_path / 'report.xlsx'}"
    assert main(["run", "fake.yaml", "--out", str(tmp_path), "--no-report", "--quiet"]) == 0
    assert fake_cli == [tmp_path]


def test_cli_not_on_a_terminal_prints_one_line_per_finished_run(tmp_path, fake_cli, capsys):
    """Piped output (pytest's capture is no terminal): n of N, the outcome, the run's time and which
    point it was, as each run finishes; runs from the cache count in n and print nothing."""
    import re

    assert main(["run", "fake.yaml", "--out", str(tmp_path), "--no-report"]) == 0
    lines = [line for line in capsys.readouterr().out.splitlines() if line.startswith("fake: run ")]
    assert [int(re.match(r"fake: run (\d+) of 12 ", line).group(1)) for line in lines] == list(range(1, 13))
    assert all(re.search(r" of 12 completed in \d+\.\d s \((training|test) point \d+: width_m ", line)
               for line in lines), lines
    assert sum("(training point" in line for line in lines) == 9
    (tmp_path / "runs" / sorted(p.name for p in (tmp_path / "runs").iterdir())[0] / "responses.json").unlink()
    assert main(["run", "fake.yaml", "--out", str(tmp_path), "--no-report"]) == 0
    lines = [line for line in capsys.readouterr().out.splitlines() if line.startswith("fake: run ")]
    assert len(lines) == 1 and lines[0].startswith("fake: run 12 of 12 completed in ")


def test_quiet_prints_no_run_lines_and_a_terminal_gets_the_bar_instead(tmp_path, fake_cli, capsys):
    from study.execution.progress import StudyProgress

    assert main(["run", "fake.yaml", "--out", str(tmp_path), "--no-report", "--quiet"]) == 0
    assert "fake: run " not in capsys.readouterr().out
    record = {"outcome": "failed", "reason": "solver diverged", "wall_time_s": 3.25}
    import io

    lines = io.StringIO()
    with StudyProgress("s", 4, {"a": record, "b": None}, enabled=True, stream=lines, interactive=False) as progress:
        progress.update(record, "test point 1: speed_kmh 10")
    assert lines.getvalue() == "s: run 2 of 4 failed in 3.2 s: solver diverged (test point 1: speed_kmh 10)\n"
    lines = io.StringIO()
    with StudyProgress("s", 4, {}, enabled=True, stream=lines, interactive=True) as progress:
        progress.update(record)
    assert lines.getvalue() == "" and progress.bar.n == 1


def test_cli_reports_a_failing_report_step_as_a_runtime_failure(tmp_path, fake_cli, monkeypatch, capsys):
    def broken(study_dir):
        raise RuntimeError("no fit")
    monkeypatch.setitem(sys.modules, "study.answers.pipeline", types.SimpleNamespace(after_study=broken))
    assert main(["run", "fake.yaml", "--out", str(tmp_path), "--quiet"]) == 1
    assert "fitting or reporting failed" in capsys.readouterr().err


def test_cli_bad_input_exits_2(tmp_path, capsys):
    study = tmp_path / "s.yaml"
    study.write_text("kind: study\nname: s\nbase: missing.yaml\nvariables:\n"
                     "  - {name: speed_kmh, path: speed_kmh, min: 1, max: 2, levels: 2}\ndesign: {method: grid}\n")
    assert main(["run", str(study), "--out", str(tmp_path / "o")]) == 2
    assert "base run scenario not found" in capsys.readouterr().err
    assert main(["run", str(study), "--dask", "local:none"]) == 2
    assert main(["run", str(study), "--jobs", "0"]) == 2
    with pytest.raises(SystemExit):
        main(["run", str(study), "--jobs", "2", "--dask", "local:2"])


def test_cli_without_the_simulation_exits_1(tmp_path, monkeypatch, capsys):
    import study.config.loader

    monkeypatch.setattr(study.config.loader, "load_study", lambda path: fake.fake_study())
    monkeypatch.setitem(sys.modules, "study.run.simulate", None)
    assert main(["run", "fake.yaml", "--out", str(tmp_path), "--quiet"]) == 1
    assert "simulation is not available" in capsys.readouterr().err


def test_test_points_that_cannot_be_placed_are_bad_input(tmp_path):
    from study.shared.errors import InputError

    study = fake.fake_study(test_count=0)
    study.study.variables[0].levels = 100
    study.study.variables[1].levels = 100
    study.study.test_points.count = 1
    with pytest.raises(InputError, match="test_points.count"):
        _run(study, tmp_path)


def test_a_study_file_through_the_loader_records_its_sources(tmp_path, counter):
    from study.config.loader import load_study

    (tmp_path / "base.yaml").write_text(
        f"kind: run\nvehicle: {Path(fake.REFERENCE_VEHICLE).resolve()}\n"
        "terrain: {type: wall, height_m: 0.4, position_m: 12.0, length_m: 40.0}\n"
        "speed_kmh: 3.6\nduration_s: 1.0\nsettle_s: 0.2\n")
    (tmp_path / "study.yaml").write_text(
        "kind: study\nname: walls\nstudy_type: wall\nbase: base.yaml\nvariables:\n"
        "  - {name: height_m, path: terrain.height_m, min: 0.4, max: 0.9, levels: 2}\n"
        "  - {name: speed_kmh, path: speed_kmh, min: 3.6, max: 28.8, levels: 2}\n"
        "design: {method: grid}\ntest_points: {count: 1, seed: 4}\n")
    loaded = load_study(tmp_path / "study.yaml")
    summary = _run(loaded, tmp_path / "out")
    assert summary.outcomes["completed"] == 5
    info = json.loads((tmp_path / "out" / "study.json").read_text())
    assert info["study_file"] == str((tmp_path / "study.yaml").resolve())
    assert info["study_sha256"] == hashlib.sha256((tmp_path / "study.yaml").read_bytes()).hexdigest()
    assert info["base_file"] == str((tmp_path / "base.yaml").resolve()) and info["base_sha256"]
    rows = _rows(tmp_path / "out" / "table.csv")
    assert [(r["height_m"], r["speed_kmh"]) for r in rows] == [("0.4", "3.6"), ("0.4", "28.8"),
                                                               ("0.9", "3.6"), ("0.9", "28.8")]


def test_the_processor_is_the_first_model_name_of_cpuinfo_or_what_platform_says(tmp_path):
    cpuinfo = tmp_path / "cpuinfo"
    cpuinfo.write_text("processor\t: 0\nvendor_id\t: AuthenticAMD\nmodel name\t: AMD EPYC 7B13\n\n"
                       "processor\t: 1\nmodel name\t: AMD EPYC 7B13\n")
    assert processor_name(str(cpuinfo)) == "AMD EPYC 7B13"
    assert processor_name(str(tmp_path / "missing")) == (platform.processor() or platform.machine())
