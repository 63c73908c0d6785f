"""The first study a new user runs (scenarios/quick.yaml) prints nothing they cannot act on: its
runs use the physical swing-arm inertia at the tested default step, and building its vehicle
prints no Exudyn warning (a scaled arm inertia breaks the triangle inequality, once per arm)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from study.config.loader import load_run_scenario
from study.config.solver import SolverSettings

QUICK_BASE = Path(__file__).resolve().parents[2] / "scenarios" / "quick_base.yaml"


def test_quick_runs_use_the_default_step_and_the_physical_inertia():
    solver = load_run_scenario(str(QUICK_BASE)).solver
    defaults = SolverSettings()
    assert solver.step_size_s == defaults.step_size_s == pytest.approx(1 / 3000)
    assert solver.arm_tilt_inertia_scale == 1.0 and solver.integrator == defaults.integrator


@pytest.mark.parametrize("scale, warned", [(None, False), (4.0, True)])
def test_building_the_quick_vehicle_prints_no_inertia_warning(capfd, scale, warned):
    from study.vehicle.builder import build_vehicle
    from study.terrain.mesh import flat_surface

    scenario = load_run_scenario(str(QUICK_BASE))
    capfd.readouterr()
    build_vehicle(scenario.vehicle, flat_surface(-10.0, 30.0, 4.0), x_range_m=(-10.0, 30.0),
                  arm_tilt_inertia_scale=scale or scenario.solver.arm_tilt_inertia_scale)
    captured = capfd.readouterr()
    assert ("triangle inequality" in captured.out + captured.err) is warned
