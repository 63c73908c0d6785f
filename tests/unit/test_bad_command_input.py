"""Every command checks its --out and its inputs before any work, and refuses bad values with exit
code 2 and a message naming the file or the argument, never a traceback; compare evaluates the
same driving window on both sides."""
from __future__ import annotations

import json
import os
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from study.cli import main
from study.commands import compare as cmp
from study.run.results import RunResult

REPO = Path(__file__).resolve().parents[2]
VEHICLE = str(REPO / "scenarios" / "vehicles" / "reference.yaml")
FLAT = str(REPO / "scenarios" / "checks" / "flat_30kmh.yaml")
STUDY = str(REPO / "scenarios" / "quick.yaml")


def _cli(args: list[str], capsys) -> tuple[int, str]:
    code = main(args)
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return code, err


def _no_simulation(monkeypatch):
    """Any simulation started fails the test: the checks must come first."""
    import study.run.simulate

    def refuse(*args, **kwargs):
        raise AssertionError("a simulation started before the input was checked")

    monkeypatch.setattr(study.run.simulate, "simulate", refuse)


def _not_a_folder(tmp_path: Path) -> str:
    path = tmp_path / "a_file"
    path.write_text("x")
    return str(path)


@pytest.mark.parametrize("command", [
    lambda out: ["run", STUDY, "--out", out, "--quiet"],
    lambda out: ["simulate", FLAT, "--out", out, "--quiet"],
    lambda out: ["terrain", FLAT, "--out", out],
    lambda out: ["schema", "--out", out],
    lambda out: ["passability", VEHICLE, "--out", out + "/p.json"],
    lambda out: ["compare", "m.csv", "--scenario", FLAT, "--out", out],
], ids=["run", "simulate", "terrain", "schema", "passability", "compare"])
def test_an_out_that_is_a_file_is_refused_before_any_work(tmp_path, capsys, monkeypatch, command):
    _no_simulation(monkeypatch)
    code, err = _cli(command(_not_a_folder(tmp_path)), capsys)
    assert code == 2 and "--out" in err and "a_file" in err, err


def test_fit_out_and_fit_json_are_checked_before_fitting(tmp_path, capsys):
    table = tmp_path / "t.csv"
    table.write_text("a,b,y\n" + "".join(f"{i},{i % 3},{i * i}\n" for i in range(12)))
    code, err = _cli(["fit", str(table), "--inputs", "a,b", "--outputs", "y", "--fit-json", str(tmp_path)], capsys)
    assert code == 2 and "--fit-json" in err and "is a folder" in err


def test_report_out_that_is_a_file_is_refused(tmp_path, capsys):
    code, err = _cli(["report", str(tmp_path), "--out", _not_a_folder(tmp_path)], capsys)
    assert code == 2 and "--out" in err


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_out_is_refused(tmp_path, capsys):
    out = tmp_path / "ro"
    out.mkdir()
    out.chmod(0o555)
    code, err = _cli(["terrain", FLAT, "--out", str(out / "sub")], capsys)
    assert code == 2 and "cannot write" in err


def test_an_out_under_a_file_is_refused(tmp_path, capsys):
    code, err = _cli(["schema", "--out", _not_a_folder(tmp_path) + "/below"], capsys)
    assert code == 2 and "cannot write" in err


@pytest.mark.parametrize("value, message", [
    ("nan", "finite number"), ("-1", "greater than 0"),
    ("1000", "road of 200 m is shorter than the run needs"),
])
def test_simulate_duration_is_checked_like_the_file_value(tmp_path, capsys, monkeypatch, value, message):
    _no_simulation(monkeypatch)
    code, err = _cli(["simulate", FLAT, "--out", str(tmp_path), "--duration-s", value], capsys)
    assert code == 2 and "--duration-s" in err and message in err, err


@pytest.mark.parametrize("args", [["--friction", "nan"], ["--friction", "1e9"], ["--tolerance-m", "nan"],
                                  ["--step-s", "nan"], ["--step-s", "0.01"]])
def test_passability_numbers_are_bounded(capsys, args):
    code, err = _cli(["passability", VEHICLE, *args], capsys)
    assert code == 2 and args[0] in err and "at most" in err


def _write_csv(path: Path, rows: list[list[float]], header: str) -> Path:
    path.write_text(header + "\n" + "".join(",".join(repr(float(v)) for v in row) + "\n" for row in rows))
    return path


def test_metrics_refuses_values_beyond_physics(tmp_path, capsys):
    t = np.arange(2000) / 500.0
    rows = [[x, 0.1, 0.1, 1e300 if i == 10 else 0.2] for i, x in enumerate(t)]
    path = _write_csv(tmp_path / "m.csv", rows, "time_s,ax_mps2,ay_mps2,az_mps2")
    code, err = _cli(["metrics", str(path)], capsys)
    assert code == 2 and f"{path}:12:" in err and "beyond the +-10000" in err, err


def test_fit_refuses_values_beyond_what_a_surrogate_can_fit(tmp_path, capsys):
    rows = [[float(i), float(i % 3), 1e300 if i == 4 else float(i * i)] for i in range(12)]
    path = _write_csv(tmp_path / "t.csv", rows, "a,b,y")
    code, err = _cli(["fit", str(path), "--inputs", "a,b", "--outputs", "y"], capsys)
    assert code == 2 and f"{path}:6:" in err and "beyond the +-1e+12" in err, err


@pytest.mark.parametrize("command", [
    lambda path: ["fit", path, "--inputs", "a,b", "--outputs", "y"],
    lambda path: ["compare", path, "--scenario", FLAT],
    lambda path: ["metrics", path],
], ids=["fit", "compare", "metrics"])
def test_a_binary_file_is_refused(tmp_path, capsys, monkeypatch, command):
    _no_simulation(monkeypatch)
    path = tmp_path / "binary.csv"
    path.write_bytes(b"\x00\x01\xff\xfe\x89PNG\r\n\x1a\n")
    code, err = _cli(command(str(path)), capsys)
    assert code == 2 and str(path) in err, err


def _measured(path: Path, fs_hz: float = 500.0, duration_s: float = 10.0) -> Path:
    t = np.arange(int(duration_s * fs_hz)) / fs_hz
    return _write_csv(path, [[x, np.sin(2 * np.pi * 2 * x)] for x in t], "time_s,az_mps2")


def test_compare_refuses_a_malformed_verification_json_before_simulating(tmp_path, capsys, monkeypatch):
    _no_simulation(monkeypatch)
    measured = _measured(tmp_path / "m.csv")
    (tmp_path / "verification.json").write_text('[{"case": "a"}, ')
    code, err = _cli(["compare", str(measured), "--scenario", FLAT], capsys)
    assert code == 2 and f"{tmp_path / 'verification.json'}:1:" in err and "malformed JSON" in err, err


def test_compare_refuses_a_measured_rate_it_cannot_use_before_simulating(tmp_path, capsys, monkeypatch):
    _no_simulation(monkeypatch)
    measured = _measured(tmp_path / "m.csv", fs_hz=100.0)
    code, err = _cli(["compare", str(measured), "--scenario", FLAT], capsys)
    assert code == 2 and "time_s" in err, err


def test_compare_evaluates_the_simulation_from_the_start_of_driving(tmp_path):
    """The simulation's time_s is 0 when driving starts (settling is not in it): with --start-s 0
    the whole driving record is evaluated, not the part after another settle_s."""
    fs = 500.0
    t = np.arange(int(6.0 * fs)) / fs
    az = np.where(t < 1.0, 0.0, np.sin(2 * np.pi * 2.0 * t))  # quiet for the first second of driving
    scenario = SimpleNamespace(name="flat", settle_s=1.0, terrain=SimpleNamespace(type="flat"))
    simulate = lambda s: RunResult("completed", timeseries={"time_s": t, "driver_az_mps2": az}, summary={})  # noqa: E731
    case = cmp.compare(_measured(tmp_path / "m.csv"), Path("s.yaml"), simulate=simulate,
                       load_scenario=lambda p: scenario)
    expected = float(np.sqrt(np.mean((az - az.mean()) ** 2)))
    assert case["channels"]["az_mps2"]["sim_rms"] == pytest.approx(expected, rel=1e-12)
