"""The M113 vehicle file (scenarios/vehicles/m113.yaml) and the layout it needs: a front sprocket and a
rear idler, five road-wheel stations, no support rollers, the torsion bar given by its stiffness.

Validation, sources, the built model's size (no simulation) and the tensioner's direction; the static
loads of a settled M113 are in tests/integration/test_m113_runs.py (slow)."""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
from ruamel.yaml import YAML

from study.answers.passability import vehicle_dimensions, wall_stage1_bound_m, wall_stage2_m
from study.cli import main
from study.config.loader import load_vehicle
from study.config.solver import SolverSettings
from study.config.vehicle import VehicleSpec
from study.vehicle import geometry
from study.vehicle.builder import build_vehicle
from study.terrain.mesh import flat_surface

VEHICLES = Path(__file__).resolve().parents[2] / "scenarios" / "vehicles"
M113 = VEHICLES / "m113.yaml"
REFERENCE = VEHICLES / "reference.yaml"


def _doc(path: Path) -> dict:
    return YAML(typ="safe").load(path.read_text())


def _build(spec: VehicleSpec):
    return build_vehicle(spec, flat_surface(-10.0, 30.0, 4.0), x_range_m=(-10.0, 30.0))


@pytest.fixture(scope="module")
def m113() -> VehicleSpec:
    return load_vehicle(M113)


@pytest.fixture(scope="module")
def model(m113):
    return _build(m113)


def test_validates(capsys):
    assert main(["validate", str(M113)]) == 0
    assert "ok (vehicle file)" in capsys.readouterr().out


def test_every_value_has_a_source_tag():
    text = M113.read_text()
    assert text.splitlines()[0] == "# yaml-language-server: $schema=../../schemas/vehicle.schema.json"
    values = [line for line in text.splitlines() if re.match(r"^\s+\w+: [-\d\[]", line)]
    assert len(values) > 80
    for line in values:
        assert any(tag in line for tag in ("[published: ", "[derived]", "[assumed]")), line


def test_layout_as_published(m113):
    """Five road wheels a side, front sprocket, rear idler, no support rollers, 0.154 m single-pin shoes,
    about 12 t (Chrono's parts, with 63 shoes on both sides: 11.3 t)."""
    assert m113.road_wheels.count == 5 and len(m113.suspension.damper_nmsprad) == 5
    assert m113.sprocket_in_front and m113.support_rollers is None and m113.roller_x_m == []
    assert m113.track.pitch_m == 0.154 and m113.track.shoes == 63
    assert m113.total_mass_kg == pytest.approx(7819.24 + 2 * (5 * (35.56 + 75.26) + 27.68 + 35.76 + 63 * 18.02))
    assert 10_500 <= m113.total_mass_kg <= 12_500
    assert m113.suspension.torsion_stiffness_nmprad == 2.5e4
    # Chrono's torsion preload: 1e4 N m at its assembly (design) position
    twist = math.radians(m113.suspension.installation_angle_deg - m113.suspension.static_arm_angle_deg)
    assert m113.suspension.torsion_stiffness_nmprad * twist == pytest.approx(1e4, rel=1e-3)


def test_loop_closes_near_chronos_idler_position(m113):
    """63 shoes of 0.154 m close round Chrono's wheel positions with the idler 2 cm behind Chrono's."""
    geo = geometry.side_geometry(m113)
    assert geo.idler_x == pytest.approx(m113.idler.x_m, abs=0.03)
    chords = np.linalg.norm(np.roll(geo.pins, -1, axis=0) - geo.pins, axis=1)
    assert np.allclose(chords, m113.track.pitch_m, atol=1e-6)
    assert geo.rollers.shape == (0, 2) and geo.wheels.shape == (5, 2)


def test_built_model_size(model, m113):
    """Hull + per side sprocket, idler, 5 wheels, 5 arms, 63 shoes: 151 rigid bodies, 6 coordinates each."""
    c = model.counts
    assert c["bodies"] == m113.body_count == 1 + 2 * (2 + 2 * 5 + 63) == 151
    assert c["coordinates"] == 6 * c["bodies"] == 906
    for side in model.sides:
        assert len(side.wheels) == len(side.arms) == 5 and side.rollers == [] and len(side.shoes) == 63
        assert side.sprocket.position[0] > max(w.position[0] for w in side.wheels)
        assert side.idler.position[0] < min(w.position[0] for w in side.wheels)
    assert sum(b.mass_kg for b in model.bodies) == pytest.approx(m113.total_mass_kg, rel=1e-12)


def test_the_sprocket_hub_seats_the_track_without_friction(model):
    """The M113's hub (its stand-in for the tooth roots) takes the pin/tooth law's zero friction; its road
    wheels and idler keep the rubber's 0.4 for pads and horns."""
    a = model.contact.arrays
    sprockets = {int(b) for b in a["sprocket_body"]}
    for body, geom in zip(a["rim_body"], a["rim_geom"]):
        assert tuple(geom[4:]) == ((0.0, 0.0) if int(body) in sprockets else (0.4, 0.4))


@pytest.mark.parametrize("path", [REFERENCE, M113], ids=["reference", "m113"])
def test_each_tensioner_pushes_its_idler_away_from_the_sprocket(path):
    """One explicit step from the built state: the idler accelerates along hull x away from the sprocket
    (forward for the reference's front idler, backward for the M113's rear one). On the M113's carrier,
    which slides along x, at about the tensioner's preload over its mass: the pads rest on the rim
    without penetration in the design position, and velocity Verlet averages the accelerations at the
    step's start and end, by when the spring has relaxed and the tensioner damping acts (15 %). On the
    reference's crank, the crank's inertia shares the push, which has a downward part: the sign only."""
    from study.vehicle.solver import phase_settings, solver_type

    spec = load_vehicle(path)
    m = _build(spec)
    sol = SolverSettings()
    m.mbs.SolveDynamic(phase_settings(sol, 0.0, 1), solverType=solver_type(sol))
    idler, hull = m.sides[0].idler, m.hull
    v = m.mbs.systemData.GetODE2Coordinates_t()
    dv = v[idler.ode2] - v[hull.ode2]
    away = 1.0 if spec.idler.x_m > spec.sprocket.x_m else -1.0
    assert away * dv > 0.0
    if spec.idler.mount == "carrier":
        expected = spec.idler.tensioner_preload_n / spec.idler.mass_kg * sol.step_size_s
        assert away * dv == pytest.approx(expected, rel=0.15)


def test_front_wheel_of_the_formulas_is_the_sprocket(m113):
    """Wall stage 1 climbs on the front wheel (the M113's sprocket: the track over its pitch circle plus a
    pad), stage 2 pivots on the rear one (the idler and its pin circle)."""
    d = vehicle_dimensions(m113)
    assert d.front_wheel == "sprocket"
    assert d.front() == (d.com_to_sprocket_m, d.sprocket_axle_height_m,
                         m113.sprocket_pitch_radius_m + m113.track.pad_radius_m)
    assert wall_stage1_bound_m(d) == pytest.approx(
        d.sprocket_axle_height_m + d.sprocket_outer_radius_m * math.sin(math.atan(d.ground_friction)), rel=1e-12)
    a, r = math.radians(30.0), geometry.wrap_radius(m113.idler.radius_m, m113.track.pad_radius_m, m113.track.pitch_m)
    h_g = d.com_height_m - d.idler_axle_height_m
    assert wall_stage2_m(d) == pytest.approx((d.com_to_idler_m - (h_g + r) * math.tan(a)) * math.sin(a)
                                             + r * (1 - math.cos(a)), rel=1e-12)


def test_sprocket_and_idler_must_be_at_opposite_ends():
    doc = _doc(M113)
    doc["idler"]["x_m"] = 1.8  # ahead of the road wheels, like the sprocket
    with pytest.raises(ValueError, match="at the two ends of the track"):
        VehicleSpec.model_validate(doc)


def test_torsion_bar_by_stiffness_or_by_bar_not_both():
    doc = _doc(M113)
    doc["suspension"].update(torsion_bar_diameter_m=0.05, torsion_bar_length_m=2.0, shear_modulus_pa=8e10)
    with pytest.raises(ValueError, match="not both"):
        VehicleSpec.model_validate(doc)
    del doc["suspension"]["torsion_bar_stiffness_nmprad"], doc["suspension"]["shear_modulus_pa"]
    with pytest.raises(ValueError, match="needs torsion_bar_diameter_m"):
        VehicleSpec.model_validate(doc)


def test_an_empty_roller_list_is_refused_with_the_way_to_say_none():
    doc = _doc(REFERENCE)
    doc["support_rollers"]["x_m"] = []
    with pytest.raises(ValueError, match="leave the support_rollers block out"):
        VehicleSpec.model_validate(doc)
    with_rollers = VehicleSpec.model_validate(_doc(REFERENCE)).body_count
    del doc["support_rollers"]
    assert VehicleSpec.model_validate(doc).body_count == with_rollers - 2 * 3


def test_a_station_without_a_damper_is_allowed_a_negative_damper_is_not():
    doc = _doc(M113)
    doc["suspension"]["damper_nmsprad"] = [500.0, 500.0, 0.0, 0.0, 500.0]
    assert VehicleSpec.model_validate(doc).suspension.damper_at(2) == 0.0
    doc["suspension"]["damper_nmsprad"][2] = -1.0
    with pytest.raises(ValueError, match="0 or more"):
        VehicleSpec.model_validate(doc)


def test_bad_m113_value_is_reported_with_file_line_and_field(tmp_path, capsys):
    bad = tmp_path / "m113_bad.yaml"
    bad.write_text(M113.read_text().replace("  count: 5 ", "  count: 1 "))
    assert main(["validate", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "m113_bad.yaml:" in err and "road_wheels.count" in err
