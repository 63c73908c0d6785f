"""Fixtures of the vehicle unit tests: the reference vehicle file and its design geometry."""
from pathlib import Path

import pytest
from ruamel.yaml import YAML

from study.config.vehicle import VehicleSpec
from study.vehicle import geometry

REFERENCE = Path(__file__).resolve().parents[2] / "scenarios" / "vehicles" / "reference.yaml"


@pytest.fixture(scope="module")
def spec() -> VehicleSpec:
    """The reference vehicle (scenarios/vehicles/reference.yaml)."""
    return VehicleSpec.model_validate(YAML(typ="safe").load(REFERENCE.read_text()))


@pytest.fixture(scope="module")
def geo(spec):
    """The reference vehicle's side geometry (loop closed)."""
    return geometry.side_geometry(spec)
