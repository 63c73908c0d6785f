"""Reference vehicle file: validates, and is consistent with the paper's surviving numbers."""
import math
import re
from pathlib import Path

import pytest

from study.config.solver import SolverSettings
from study.config.vehicle import VehicleSpec
from study.vehicle import geometry

REFERENCE = Path(__file__).resolve().parents[2] / "scenarios" / "vehicles" / "reference.yaml"


# fixtures `spec` (the reference vehicle) and `geo` (its side geometry): tests/unit/conftest.py


def test_schema_comment_first_line():
    assert REFERENCE.read_text().splitlines()[0] == "# yaml-language-server: $schema=../../schemas/vehicle.schema.json"


def test_every_value_has_a_source_comment():
    values = [line for line in REFERENCE.read_text().splitlines() if re.match(r"^\s+\w+: [-\d\[]", line)]
    assert len(values) > 80
    for line in values:
        assert any(tag in line for tag in ("[paper]", "[derived]", "[assumed]")), line


def test_mass_and_layout(spec):
    assert 40_000 <= spec.total_mass_kg <= 45_000
    assert spec.road_wheels.count == 6
    assert spec.body_count >= 220
    assert spec.suspension.design_travel_m == 0.36


def test_idler_axle_height(spec):
    height = spec.idler.z_m + geometry.ground_clearance_height(spec)
    assert height == pytest.approx(0.74, abs=1e-9)


def test_static_trench_width(spec, geo):
    assert geometry.static_trench_width(spec, geo) == pytest.approx(2.68, abs=0.01)


def test_torsion_bar_formula(spec):
    s = spec.suspension
    assert s.torsion_stiffness_nmprad == pytest.approx(math.pi * s.torsion_bar_diameter_m ** 4
                                                        * s.shear_modulus_pa / (32 * s.torsion_bar_length_m))


def test_installation_angle_carries_the_static_load(spec):
    """Preload torque = static load x lever at the design arm angle (within 1.5 deg of bar twist)."""
    s, rw = spec.suspension, spec.road_wheels
    sprung = spec.total_mass_kg - 2 * rw.count * (rw.mass_kg + 0.5 * s.arm_mass_kg) - spec.track.shoes * spec.track.mass_kg
    load = sprung * 9.81 / (2 * rw.count)
    lever = s.arm_length_m * math.cos(math.radians(s.static_arm_angle_deg))
    twist = math.degrees(load * lever / s.torsion_stiffness_nmprad)
    assert s.installation_angle_deg - s.static_arm_angle_deg == pytest.approx(twist, abs=1.5)


def test_bump_stop_within_arm_reach(spec):
    s = spec.suspension
    assert s.arm_length_m * math.sin(math.radians(s.static_arm_angle_deg)) < s.design_travel_m < 2 * s.arm_length_m


def test_unknown_key_rejected(spec):
    data = spec.model_dump()
    data["hull"]["mass_lbs"] = 1.0
    with pytest.raises(Exception):
        VehicleSpec.model_validate(data)


def test_solver_defaults():
    s = SolverSettings()
    assert s.integrator == "velocity_verlet" and abs(s.step_size_s - 1 / 3000) < 1e-12 and s.threads == 1


def test_the_papers_slip_law_constant_is_refused_where_it_cannot_act(tmp_path):
    """mu(v) = mu_s exp(-c v) acts in the compiled contact path; Exudyn's GeneralContact has one Coulomb
    coefficient per pair, so a run on it with a non-zero c is refused, naming the field, rather than
    silently ignoring it."""
    from ruamel.yaml import YAML

    from study.config.loader import load_run_scenario
    from study.shared.errors import InputError

    yaml = YAML(typ="safe")
    doc = yaml.load(REFERENCE.read_text())
    doc["contact"]["ground_friction_decay_spm"] = 0.5
    assert VehicleSpec.model_validate(doc).contact.ground_friction_decay_spm == 0.5
    with open(tmp_path / "vehicle.yaml", "w") as fh:
        yaml.dump(doc, fh)
    for path, ok in (("vehicle", True), ("general", False)):
        run = tmp_path / f"run_{path}.yaml"
        run.write_text("kind: run\nvehicle: vehicle.yaml\nterrain: {type: flat, length_m: 60}\nspeed_kmh: 10\n"
                       f"duration_s: 1\nsolver: {{contact: {path}}}\n")
        if ok:
            assert load_run_scenario(run).solver.contact == "vehicle"
        else:
            with pytest.raises(InputError, match="ground_friction_decay_spm"):
                load_run_scenario(run)

def belly_dip_m(hull) -> float:
    """How far a straight edge across the belly may reach up between the rows of belly spheres [m]: the
    highest, over x from the rear row to the glacis foot, of the lowest sphere surface above x, measured
    from the belly's plane (``belly_z_m``)."""
    import numpy as np

    centres, r = geometry.hull_contact_spheres(hull), hull.contact_sphere_radius_m
    belly = centres[np.isclose(centres[:, 2], hull.belly_z_m + r)]
    xs = np.linspace(belly[:, 0].min(), belly[:, 0].max(), 4001)
    dx = np.abs(xs[:, None] - np.unique(belly[:, 0])[None, :])
    bottom = np.where(dx < r, hull.belly_z_m + r - np.sqrt(np.clip(r * r - dx * dx, 0.0, None)), np.inf)
    return float(bottom.min(axis=1).max() - hull.belly_z_m)


def test_an_edge_across_the_belly_meets_it_wherever_it_lies(spec):
    """The belly's rows overlap (``belly_row_spacing_m`` 0.1 m at radius 0.1 m): an edge under the belly
    reaches at most 1.3 cm (r - sqrt(r^2 - (s/2)^2)) up between two rows; at 0.5 m spacing it met a row
    or passed between two (0.3 m of open belly) by where the wall stood."""
    hull = spec.hull
    assert belly_dip_m(hull) == pytest.approx(0.1 - math.sqrt(0.1 ** 2 - 0.05 ** 2), abs=1e-3)
    assert belly_dip_m(hull.model_copy(update={"belly_row_spacing_m": 0.5})) > 0.09
