"""The shortest runs the schema allows, with the real model: a 0.3 s drive is simulated, recorded and
reported (its report raised "x and y must have same first dimension" before the absorbed power's
moving average was cut to the record), and a drive shorter than two samples is refused before the
model is built."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from study.cli import main

VEHICLE = Path(__file__).resolve().parents[2] / "scenarios" / "vehicles" / "reference.yaml"

RUN = f"""kind: run
name: short
vehicle: {VEHICLE}
terrain: {{type: flat, length_m: 60.0}}
speed_kmh: 20.0
duration_s: 0.3
settle_s: 0.2
sample_rate_hz: 500.0
"""


@pytest.mark.slow
def test_a_run_of_0p3_s_and_its_report(tmp_path, capsys):
    run = tmp_path / "short.yaml"
    run.write_text(RUN)
    out = tmp_path / "out"
    assert main(["simulate", str(run), "--out", str(out), "--quiet"]) == 0, capsys.readouterr().err
    assert "timeseries.csv" in capsys.readouterr().out
    assert main(["report", "--run", str(out)]) == 0, capsys.readouterr().err
    html = (out / "run_report.html").read_text()
    for what in ("seat", "psd", "wheel-loads", "absorbed-power"):
        assert f'id="figure-run-{what}-out"' in html, what
    assert "averaged over 0.3 s" in html


def test_a_drive_of_one_sample_is_refused_before_the_model_is_built(tmp_path, capsys):
    run = tmp_path / "short.yaml"
    run.write_text(RUN.replace("duration_s: 0.3", "duration_s: 0.003"))
    assert main(["simulate", str(run), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "duration_s: a drive of 0.003 s, shorter than the 2 samples a run must record (0.004 s at 500 Hz)" in err
    assert not (tmp_path / "out" / "summary.json").exists()


def test_an_observer_sees_every_driving_step_and_changes_nothing(tmp_path):
    """simulate's diagnostic hook (benchmarks/stop_chatter.py records the bump stops with it): called
    once at the start of each driving step with the drive time [s] and the model; the run's record is
    the same with and without it."""
    from study.config.loader import load_run_scenario
    from study.run.simulate import simulate

    run = tmp_path / "short.yaml"
    run.write_text(RUN.replace("duration_s: 0.3", "duration_s: 0.05").replace("settle_s: 0.2", "settle_s: 0.1"))
    sc = load_run_scenario(run)
    seen = []
    observed = simulate(sc, observer=lambda t, model: seen.append((t, float(model.contact.stats.sum()))))
    plain = simulate(sc)
    h = sc.solver.step_size_s
    assert observed.outcome == plain.outcome == "completed"
    assert len(seen) == round(0.05 / h)
    assert [t for t, _ in seen] == pytest.approx([k * h for k in range(len(seen))], abs=1e-9)
    assert all(total > 0 for _, total in seen)       # the contact forces of the last evaluation: the vehicle stands on them
    assert observed.timeseries.keys() == plain.timeseries.keys()
    for name in plain.timeseries:
        assert np.array_equal(observed.timeseries[name], plain.timeseries[name]), name
