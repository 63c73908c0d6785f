"""``run-study compare``: the measured-side statistics, the verification.json it writes (with an
injected simulation: the real model is too slow for unit tests), and the report tables it feeds."""
from __future__ import annotations

import json
import sys
import types
from types import SimpleNamespace

import numpy as np
import pytest
from test_report_data import write_road_study

import study.commands.simulate  # noqa: F401  (imported before a test patches the loader: it binds load_run_scenario)
from study.cli import main
from study.commands import compare as cmp
from study.shared.errors import InputError
from study.report.build import build_report
from study.run.results import RunResult

FS = 500.0


def _write_measured(path, duration_s=20.0, axes=("ax_mps2", "az_mps2")):
    t = np.arange(int(duration_s * FS)) / FS
    signals = {"ax_mps2": 0.5 * np.sin(2 * np.pi * 5.0 * t), "ay_mps2": 0.2 * np.sin(2 * np.pi * 3.0 * t),
               "az_mps2": 1.0 * np.sin(2 * np.pi * 2.0 * t)}
    data = np.column_stack([t, *(signals[a] for a in axes)])
    np.savetxt(path, data, delimiter=",", header=",".join(["time_s", *axes]), comments="", fmt="%.9g")
    return path


def _fake_simulation(settle_s=1.0):
    t = np.arange(int(13.0 * FS)) / FS
    series = {"time_s": t, "driver_ax_mps2": 0.4 * np.sin(2 * np.pi * 5.0 * t),
              "driver_ay_mps2": 0.1 * np.sin(2 * np.pi * 3.0 * t), "driver_az_mps2": 1.2 * np.sin(2 * np.pi * 2.0 * t)}
    scenario = SimpleNamespace(name="road_C_30kmh", settle_s=settle_s, terrain=SimpleNamespace(type="iso8608"))
    calls = []

    def simulate(s):
        calls.append(s)
        return RunResult("completed", timeseries=series, summary={})

    return scenario, simulate, calls


def test_measured_statistics(tmp_path):
    record = cmp.read_measured(_write_measured(tmp_path / "m.csv"))
    assert set(record) == {"time_s", "ax_mps2", "az_mps2"}
    stats = cmp.record_statistics(record["time_s"], {a: record[a] for a in ("ax_mps2", "az_mps2")}, 0.0)
    az, ax = stats["axes"]["az_mps2"], stats["axes"]["ax_mps2"]
    assert az["rms"] == pytest.approx(1 / np.sqrt(2), rel=1e-3) and az["dominant_hz"] == pytest.approx(2.0)
    assert ax["rms"] == pytest.approx(0.5 / np.sqrt(2), rel=1e-3) and ax["dominant_hz"] == pytest.approx(5.0)
    assert max(az["f_hz"]) <= cmp.PSD_MAX_HZ and len(az["f_hz"]) == len(az["psd"])
    # Wk weighs 2 Hz by 0.531 (ISO 2631-1): the index comes from study.metrics
    assert stats["indices"]["awz_mps2"] == pytest.approx(0.5308 / np.sqrt(2), rel=0.03)
    assert "av_mps2" not in stats["indices"]  # a_v needs all three axes; ay was not measured


@pytest.mark.parametrize("text, where", [
    ("t,az_mps2\n0,1\n", (1, 1, "header")),
    ("time_s,az_mps2\n0,1\n\n0.002,x\n", (4, 7, "az_mps2")),
])
def test_bad_measured_file_names_the_cell(tmp_path, text, where):
    path = tmp_path / "m.csv"
    path.write_text(text)
    with pytest.raises(InputError) as exc:
        cmp.read_measured(path)
    p = exc.value.problems[0]
    assert (p.line, p.col, p.field) == where


def test_too_slow_sampling_is_bad_input(tmp_path):
    path = tmp_path / "m.csv"
    path.write_text("time_s,az_mps2\n" + "".join(f"{i * 0.01},{np.sin(i)}\n" for i in range(500)))
    record = cmp.read_measured(path)
    with pytest.raises(InputError):
        cmp.record_statistics(record["time_s"], {"az_mps2": record["az_mps2"]}, 0.0, str(path))


def test_case_pairs_simulation_and_measurement(tmp_path):
    scenario, simulate, calls = _fake_simulation()
    case = cmp.compare(_write_measured(tmp_path / "m.csv"), tmp_path / "s.yaml", simulate=simulate,
                       load_scenario=lambda path: scenario)
    assert calls == [scenario] and case["case"] == "road_C_30kmh" and case["terrain"] == "iso8608"
    az = case["channels"]["az_mps2"]
    assert az["sim_rms"] == pytest.approx(1.2 / np.sqrt(2), rel=1e-3) and az["meas_rms"] == pytest.approx(0.7071, rel=1e-3)
    assert az["sim_dominant_hz"] == pytest.approx(2.0) and az["meas_dominant_hz"] == pytest.approx(2.0)
    ay = case["channels"]["ay_mps2"]
    assert ay["sim_rms"] > 0 and ay["meas_rms"] is None and ay["meas_dominant_hz"] is None  # never invented
    assert case["psd"]["ay_mps2"]["meas"] is None and len(case["psd"]["az_mps2"]["meas"]) == len(case["psd"]["az_mps2"]["f_hz"])
    assert case["indices"]["driver_av_mps2"]["meas"] is None and case["indices"]["driver_av_mps2"]["sim"] > 0


def test_failed_simulation_writes_nothing(tmp_path, capsys):
    scenario, _, _ = _fake_simulation()
    case = cmp.compare(_write_measured(tmp_path / "m.csv"), tmp_path / "s.yaml",
                       simulate=lambda s: RunResult("failed", reason="diverged"), load_scenario=lambda p: scenario)
    assert case is None and "diverged" in capsys.readouterr().err


def test_verification_json_replaces_a_case_of_the_same_name(tmp_path):
    path = cmp.write_verification({"case": "a", "channels": {}}, tmp_path)
    cmp.write_verification({"case": "b", "channels": {}}, tmp_path)
    cmp.write_verification({"case": "a", "channels": {"az_mps2": {}}}, tmp_path)
    cases = json.loads(path.read_text())
    assert [c["case"] for c in cases] == ["b", "a"] and cases[1]["channels"] == {"az_mps2": {}}
    assert [p.name for p in tmp_path.iterdir()] == ["verification.json"]


def test_cli_writes_verification_json_that_the_report_shows(tmp_path, monkeypatch, capsys):
    scenario, simulate, _ = _fake_simulation()
    monkeypatch.setitem(sys.modules, "study.run.simulate", types.SimpleNamespace(simulate=simulate))
    monkeypatch.setattr("study.config.loader.load_run_scenario", lambda path: scenario)
    study = write_road_study(tmp_path)
    (study / "verification.json").unlink()
    measured = _write_measured(tmp_path / "m.csv", axes=("az_mps2",))
    assert main(["compare", str(measured), "--scenario", "s.yaml", "--out", str(study), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["channels"]["ax_mps2"]["meas_rms"] is None
    html = build_report([study], study)["html"].read_text()
    assert 'id="table-11"' in html and f"{printed['channels']['az_mps2']['meas_rms']:.3f}" in html
    assert main(["compare", str(measured), "--scenario", "s.yaml", "--out", str(study), "--case", "again"]) == 0
    summary = capsys.readouterr().out
    assert "ax_mps2: simulated" in summary and "measured not measured" in summary
    assert [c["case"] for c in json.loads((study / "verification.json").read_text())] == ["road_C_30kmh", "again"]
