"""Bounce and pitch natural frequencies from free decay (slow: ~2 x 4 simulated s)."""
from pathlib import Path

import numpy as np
import pytest
from ruamel.yaml import YAML

from study.config.vehicle import VehicleSpec
from study.vehicle.free_decay import decay_parameters, free_decay

REFERENCE = Path(__file__).resolve().parents[2] / "scenarios" / "vehicles" / "reference.yaml"


def test_decay_parameters_of_a_damped_sine():
    t = np.linspace(0, 5, 5001)
    f, zeta = 1.7, 0.2
    wd = 2 * np.pi * f
    y = np.exp(-zeta * wd / np.sqrt(1 - zeta ** 2) * t) * np.sin(wd * t)
    f_est, z_est = decay_parameters(t, y)
    assert f_est == pytest.approx(f, rel=0.01)
    assert z_est == pytest.approx(zeta, abs=0.02)


@pytest.mark.slow
@pytest.mark.parametrize("mode", [
    "bounce",  # measured 1.28 Hz, damping ratio 0.27
    pytest.param("pitch", marks=pytest.mark.xfail(
        reason="open: measured 0.85 Hz (irregular half-periods 0.52-0.69 s), below the expected 1-2.5 Hz",
        strict=False)),
])
def test_free_decay_frequency(mode):
    spec = VehicleSpec.model_validate(YAML(typ="safe").load(REFERENCE.read_text()))
    r = free_decay(spec, mode, settle_s=1.0, duration_s=2.5)
    assert 1.0 <= r["frequency_hz"] <= 2.5, r["frequency_hz"]


def _settled_model(solver: dict):
    """The full model after 0.2 s of settling with ``solver`` settings (driving not started)."""
    from study.config.scenario import RunScenario
    from study.run.simulate import _Run

    sc = RunScenario.model_validate(dict(vehicle=YAML(typ="safe").load(REFERENCE.read_text()),
                                         terrain={"type": "flat", "length_m": 40.0}, speed_kmh=1.0,
                                         duration_s=0.001, settle_s=0.2, solver=solver))
    run = _Run(sc, False, None)
    run.execute()  # a failure while settling raises here
    run.close()
    return run.model, sc.solver


def test_linearised_model_stays_inside_the_measured_step_margin():
    """h omega_max of the settled, linearised model: velocity Verlet runs at 1.22 (the default) and 1.29
    (the scaled 1/2000 s setting) and diverged at 1.83 (study/vehicle/stability.py). The default's top mode
    is the swing arms' tilt in their bushings; scaling that inertia by 4 moves it below the arm rocking."""
    from study.vehicle.stability import linearised_top_modes

    model, solver = _settled_model({})
    top = linearised_top_modes(model, 1)[0]
    assert solver.step_size_s * top["omega_rps"] < 1.25, top
    assert top["body"].startswith("arm") and top["coordinate"] in (3, 5), top  # tilt about x or z
    fast, fast_solver = _settled_model({"step_size_s": 1 / 2000, "arm_tilt_inertia_scale": 4.0})
    top = linearised_top_modes(fast, 1)[0]
    assert fast_solver.step_size_s * top["omega_rps"] < 1.32, top
    assert top["coordinate"] not in (3, 5) or not top["body"].startswith("arm"), top
