"""A study folder's files are never trusted blindly and never lost: a settled state that does not
load is settled again, a report folder belongs to its study, a study.json that is null, binary or
of the wrong shape is bad input, short runs have a report, and a disk that fills up while a study
writes is one line and exit 1 with every finished run kept (the same command then resumes)."""
from __future__ import annotations

import errno
import json
import os
import sys
from pathlib import Path

import numpy as np
import pytest
from test_report_data import write_road_study, write_timeseries, write_wall_study

sys.path.insert(0, str(Path(__file__).parent))
import test_runner_support as fake  # noqa: E402

from study.cli import main  # noqa: E402
from study.shared.errors import InputError  # noqa: E402
from study.execution import runner  # noqa: E402
from study.answers.pipeline import after_study  # noqa: E402
from study.vehicle.settled import SettledStore  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
#: The settling key of :func:`settling_simulate` (every fake run shares it, as a study's runs do).
SETTLE_KEY = "5e" * 32


def settling_simulate(scenario, progress=False, log=None, settled_dir=None):
    """A fake run that, like study.run.simulate, starts from the stored settled state of its key or
    settles and stores it (study.vehicle.settled, the real store)."""
    store = SettledStore(settled_dir)
    if store.load(SETTLE_KEY) is None:
        store.save(SETTLE_KEY, np.zeros(6), {"integral": 0.0}, {"wheel_load_sum_over_weight": 1.0})
    return fake.fake_simulate(scenario, progress, log)


def _cli(args: list[str], capsys) -> tuple[int, str, str]:
    code = main(args)
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return code, out, err


def _valid_npz(path: Path) -> bytes:
    store = SettledStore(path.parent)
    store.save(SETTLE_KEY, np.arange(600.0), {"integral": 0.0}, {"wheel_load_sum_over_weight": 1.0})
    return store.path(SETTLE_KEY).read_bytes()


@pytest.mark.parametrize("damage", ["truncated", "random bytes", "another key"])
def test_a_settled_state_that_does_not_load_is_settled_again(tmp_path, capsys, monkeypatch, damage):
    """A truncated or random settled/*.npz failed every run that needed it (BadZipFile), still after
    --retry-failed, and nothing pointed at settled/."""
    import study.run.simulate

    monkeypatch.setattr(study.run.simulate, "simulate", settling_simulate)
    out = tmp_path / "study"
    settled = out / runner.SETTLED_DIR
    settled.mkdir(parents=True)
    path = SettledStore(settled).path(SETTLE_KEY)
    whole = _valid_npz(tmp_path / "elsewhere" / "x.npz")
    if damage == "another key":
        other = SettledStore(tmp_path / "other")
        other.save("77" * 32, np.zeros(3), {}, {})
        path.write_bytes(other.path("77" * 32).read_bytes())
    else:
        path.write_bytes(whole[: len(whole) // 2] if damage == "truncated" else np.random.default_rng(3).bytes(4000))
    summary = runner.run_study(fake.fake_study(), out, executor="serial", responses_fn=fake.fake_responses,
                               progress=False)
    assert summary.outcomes["completed"] == summary.training + summary.test == 12, summary.text()
    assert SettledStore(settled).load(SETTLE_KEY) is not None  # settled again and stored
    err = capsys.readouterr().err
    assert f"{path}: " in err and "discarded: the runs that need it settle again" in err, err


def test_a_settled_state_damaged_during_a_study_is_discarded_by_the_run_that_meets_it(tmp_path):
    settled = tmp_path / "settled"
    settled.mkdir()
    path = SettledStore(settled).path(SETTLE_KEY)
    path.write_bytes(b"PK\x03\x04 not a zip")
    messages = []

    class Log:
        def warning(self, message):
            messages.append(message)

        def info(self, *args):
            pass

    import study.run.simulate

    original = study.run.simulate.simulate
    study.run.simulate.simulate = settling_simulate
    try:
        result = runner.simulate_sharing_settled(fake.fake_study().scenario_for({"width_m": 2.0, "speed_kmh": 10.0}),
                                                 log=Log(), settled_dir=str(settled))
    finally:
        study.run.simulate.simulate = original
    assert result.outcome == "completed" and SettledStore(settled).load(SETTLE_KEY) is not None
    assert len(messages) == 1 and path.name in messages[0] and "discarded, settling again" in messages[0]


def test_a_report_never_replaces_another_studys_report(tmp_path, capsys):
    """``report A B --out A`` overwrote A's report.html with the combined report, and A showed it
    as its own after its next ``run --no-report``."""
    wall, road = write_wall_study(tmp_path), write_road_study(tmp_path)
    assert _cli(["report", str(wall)], capsys)[0] == 0
    own = (wall / "report.html").read_bytes()
    for args in (["report", str(wall), str(road), "--out", str(wall)], ["report", str(road), "--out", str(wall)]):
        code, _, err = _cli(args, capsys)
        assert code == 2 and f"{wall} holds a study of its own" in err, err
        assert (wall / "report.html").read_bytes() == own
    assert _cli(["report", str(wall), "--out", str(wall)], capsys)[0] == 0
    assert _cli(["report", str(wall), str(road), "--out", str(tmp_path / "combined")], capsys)[0] == 0


@pytest.mark.parametrize("content, message", [
    (b"null", "must be a JSON object (the study's provenance), not null"),
    (b"[1, 2]", "must be a JSON object (the study's provenance), not a list"),
    (b"\x89PNG\r\n\x1a\n\x00\xff", "not a UTF-8 JSON file"),
    (json.dumps({"name": "wall", "study_type": "wall", "variables": [{"name": "height_m"}],
                 "responses": ["y5_shock_peak_mps2"]}).encode(), "(height_m) needs finite numbers 'min' below 'max'"),
    (json.dumps({"name": "wall", "study_type": "wall", "variables": [], "responses": [],
                 "thresholds": [25.0]}).encode(), "thresholds: must be a JSON object (or absent), not a list"),
    (json.dumps({"name": "wall", "study_type": "wall", "variables": [], "responses": [],
                 "report": "text"}).encode(), "report: must be a JSON object (or absent), not a string"),
], ids=["null", "list", "binary", "variable without range", "thresholds list", "report text"])
def test_a_study_json_of_the_wrong_shape_is_bad_input(tmp_path, capsys, content, message):
    """A null study.json gave a report titled "Combined study report: " (exit 0); a binary one a
    UnicodeDecodeError traceback."""
    study = write_wall_study(tmp_path)
    (study / "study.json").write_bytes(content)
    code, _, err = _cli(["report", str(study)], capsys)
    assert code == 2 and str(study / "study.json") in err and message in err, err
    assert not (study / "report.html").exists()
    with pytest.raises(InputError) as refused:
        after_study(study, log=lambda m: None)
    assert message in str(refused.value)


@pytest.mark.parametrize("content", [b"null", b"[1]", b"\x89\xff\x00", b'{"solver": 2, "terrain": 5}',
                                     b'{"settle_s": [1], "responses": [1]}', b'{"terrain": {"type": {}, "seed": []}}'],
                         ids=["null", "list", "binary", "numbers for objects", "lists", "objects for values"])
def test_run_files_of_the_wrong_shape_are_noted_not_used(tmp_path, capsys, content):
    """A run's summary.json, scenario.json or responses.json that is not the object the report reads
    (null, binary, a number where the solver block should be) raised TypeError or AttributeError
    tracebacks in the report; such a file is now named in the report's notes and left out."""
    from test_report_data import rows_written

    study = write_wall_study(tmp_path)
    run = study / "runs" / rows_written(study)[0]["run_key"]
    run.mkdir(parents=True, exist_ok=True)
    for name in ("summary.json", "scenario.json", "responses.json"):
        (run / name).write_bytes(content)
    code, _, _ = _cli(["report", str(study)], capsys)
    html = (study / "report.html").read_text()
    assert code == 0 and f"{run}/" in html and "not used" in html


def test_the_report_of_a_short_run(tmp_path, capsys):
    """A valid ``duration_s: 0.3`` run: its report raised "x and y must have same first dimension"
    (the absorbed power's 0.5 s moving average was longer than the record)."""
    run = tmp_path / "run"
    run.mkdir()
    write_timeseries(run / "timeseries.csv", seed=2, duration_s=0.3)
    code, out, _ = _cli(["report", "--run", str(run)], capsys)
    html = (run / "run_report.html").read_text()
    assert code == 0 and "run_report.html" in out
    for what in ("seat", "psd", "wheel-loads", "absorbed-power"):
        assert f'id="figure-run-{what}-run"' in html, what
    assert "averaged over 0.3 s" in html  # the window the figure used, not the 0.5 s it could not


def test_a_study_of_short_runs_has_a_report(tmp_path, monkeypatch):
    monkeypatch.setitem(fake.BASE, "duration_s", 0.3)
    out = tmp_path / "study"
    runner.run_study(fake.fake_study(), out, executor="serial", simulate_fn=fake.fake_simulate,
                     responses_fn=fake.fake_responses, progress=False)
    written = after_study(out, log=lambda m: None)
    assert 'id="figure-run-absorbed-power-fake-point-' in written["html"].read_text()


def _study_files(root: Path) -> Path:
    """A 2 x 2 trench study file (and its base run) for the fake simulation."""
    (root / "base.yaml").write_text(
        f"kind: run\nname: base\nvehicle: {REPO / 'scenarios' / 'vehicles' / 'reference.yaml'}\n"
        "terrain: {type: trench, width_m: 2.0, depth_m: 2.0, position_m: 12.0, length_m: 40.0}\n"
        "speed_kmh: 10.0\nduration_s: 1.0\nsettle_s: 0.2\nsample_rate_hz: 250.0\n")
    (root / "study.yaml").write_text(
        "kind: study\nname: full_disk\nstudy_type: trench\nbase: base.yaml\nvariables:\n"
        "  - {name: width_m, path: terrain.width_m, min: 2.0, max: 2.6, levels: 2}\n"
        "  - {name: speed_kmh, path: speed_kmh, min: 10.0, max: 30.0, levels: 2}\n"
        "design: {method: grid}\ntest_points: {count: 0}\nresponses: [y5_shock_peak_mps2]\n")
    return root / "study.yaml"


def test_a_full_disk_is_one_line_exit_1_and_the_study_resumes(tmp_path, capsys, monkeypatch):
    """A disk that filled while a study wrote its tables gave an ENOSPC traceback."""
    from study.execution.executors import SerialBackend

    monkeypatch.setattr(runner, "_default_simulate", lambda settled_dir: fake.fake_simulate)
    monkeypatch.setattr(runner, "_default_responses", lambda: fake.fake_responses)
    monkeypatch.setattr(runner, "make_backend", lambda *a, **k: SerialBackend())
    study, out = _study_files(tmp_path), tmp_path / "out"
    write_text = runner.write_text

    def disk_full(path, text):
        if Path(path).name == runner.TABLE_FILE:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
        write_text(path, text)

    monkeypatch.setattr(runner, "write_text", disk_full)
    code, _, err = _cli(["run", str(study), "--out", str(out), "--no-report", "--quiet"], capsys)
    assert code == 1 and f"{out / 'table.csv'}: No space left on device" in err, err
    assert len(err.strip().splitlines()) == 1, err
    finished = [d for d in (out / "runs").iterdir() if (d / "responses.json").is_file()]
    assert len(finished) == 4 and not (out / "study.lock").exists()
    assert json.loads((out / "study.json").read_text())["status"] == "stopped"
    monkeypatch.setattr(runner, "write_text", write_text)  # space again: the same command resumes
    code, out_text, _ = _cli(["run", str(study), "--out", str(out), "--no-report", "--quiet"], capsys)
    assert code == 0 and "0 runs computed, 4 from cache" in out_text and (out / "table.csv").is_file()
