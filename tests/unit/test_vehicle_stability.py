"""Explicit step limit estimate and attitude angles."""
import math
from pathlib import Path

import numpy as np
from ruamel.yaml import YAML

from study.config.solver import SolverSettings
from study.config.vehicle import VehicleSpec
from study.vehicle.probe import Probe
from study.vehicle.stability import step_limits

REFERENCE = Path(__file__).resolve().parents[2] / "scenarios" / "vehicles" / "reference.yaml"


def test_single_element_estimates_at_the_default_step():
    """The estimates put the swing arms on top, as the linearised model does (test_vehicle_modes.py),
    inside velocity Verlet's bound of 2; six times the step would be beyond even RK44's 2.8."""
    spec = VehicleSpec.model_validate(YAML(typ="safe").load(REFERENCE.read_text()))
    limits = step_limits(spec, SolverSettings().step_size_s)
    top = next(iter(limits))
    assert top.startswith("arm"), top
    assert limits[top] < 2.0
    assert max(step_limits(spec, 2e-3).values()) > 2.8


def test_angles_iso8855():
    a = 0.1
    nose_down = np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
    roll, pitch, yaw = Probe.angles(nose_down)
    assert abs(pitch - a) < 1e-12
    assert abs(roll) < 1e-12 and abs(yaw) < 1e-12
    left = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
    assert abs(Probe.angles(left)[2] - a) < 1e-12
