"""Contact laws (study.vehicle.contact): the reference path's damping from restitution against an
integrated impact, every pair of the reference vehicle at its file's restitution, the compiled path's
Hunt-Crossley and Hertz laws, and the explicit step."""
import math
from pathlib import Path

import numpy as np
import pytest
from ruamel.yaml import YAML
from scipy.integrate import solve_ivp

from study.config.solver import SolverSettings
from study.config.vehicle import VehicleSpec
from study.vehicle.contact import (damping_nspm, damping_ratio, hertz_coefficient, hull_contacts_per_row,
                                   hunt_crossley_restitution, linear_laws, pair_laws, reduced_mass_kg, restitution,
                                   static_pad_load_n)

REFERENCE = Path(__file__).resolve().parents[2] / "scenarios" / "vehicles" / "reference.yaml"


@pytest.fixture(scope="module")
def spec():
    return VehicleSpec.model_validate(YAML(typ="safe").load(REFERENCE.read_text()))


def rebound_ratio(k: float, c: float, m: float, v0: float = 3.0) -> float:
    """Integrate a mass hitting a linear spring-damper wall at v0; the exit speed over v0."""
    def rhs(_, y):
        x, v = y  # x penetration (positive in), v its rate
        return [v, -(k * x + c * v) / m]

    def out(_, y):
        return y[0]
    out.terminal, out.direction = True, -1
    sol = solve_ivp(rhs, (0.0, 10.0 * math.sqrt(m / k)), [1e-12, v0], events=out, rtol=1e-10, atol=1e-14)
    return -float(sol.y_events[0][0][1]) / v0


@pytest.mark.parametrize("e", [0.2, 0.3, 0.5, 0.8, 0.95])
def test_damping_from_restitution_reproduces_the_rebound_of_an_integrated_impact(e):
    k, m = 2e7, 5.5
    c = damping_nspm(k, m, damping_ratio(e))
    assert rebound_ratio(k, c, m) == pytest.approx(e, rel=1e-5)  # integration error far below this
    assert restitution(damping_ratio(e)) == pytest.approx(e, rel=1e-12)


def test_damping_ratio_known_values():
    assert damping_ratio(0.3) == pytest.approx(0.358, abs=1e-3)  # textbook table (reference notes)
    assert damping_ratio(0.9) == pytest.approx(0.0335, abs=1e-4)
    assert damping_ratio(1.0) == 0.0
    with pytest.raises(ValueError):
        damping_ratio(0.0)


def test_reduced_mass():
    assert reduced_mass_kg(10.0) == 10.0
    assert reduced_mass_kg(10.0, 10.0) == 5.0


def test_every_pair_has_its_files_restitution_against_its_effective_mass(spec):
    laws = linear_laws(spec)
    c = spec.contact
    expected = {"pad/ground": c.ground_restitution, "pad/wheel": c.wheel_restitution,
                "pin/tooth": c.tooth_restitution, "hull/ground": c.hull_restitution,
                "bump stop": spec.suspension.bump_stop_restitution}
    rows = {r["pair"]: r for r in laws.table()}
    for pair, e in expected.items():
        assert restitution(rows[pair]["damping_ratio"]) == pytest.approx(e, rel=1e-9), pair
    # the series stiffness of each pair is the file's value
    assert rows["pad/ground"]["stiffness_npm"] == pytest.approx(c.ground_stiffness_npm)
    assert rows["pad/wheel"]["stiffness_npm"] == pytest.approx(c.wheel_stiffness_npm)
    assert rows["hull/ground"]["stiffness_npm"] == pytest.approx(c.hull_stiffness_npm)
    # a hull row shares the vehicle's mass: n spheres with the damping of M / n damp M at the same ratio
    n = hull_contacts_per_row(spec)
    assert n == 5
    zeta_vehicle = math.sqrt(n) * rows["hull/ground"]["damping_nspm"] / (
        2.0 * math.sqrt(c.hull_stiffness_npm * spec.total_mass_kg))
    assert zeta_vehicle == pytest.approx(damping_ratio(c.hull_restitution), rel=1e-9)


def test_dampings_keep_the_explicit_step_stable_on_the_lightest_body(spec):
    """Velocity Verlet treats damping explicitly: h c / m must stay well below 2 for each element on the
    lightest body it acts on (pad on a shoe's share, pin on half a shoe, the tensioner on the idler)."""
    h = SolverSettings().step_size_s
    laws = linear_laws(spec)
    t = spec.track
    pad_share = t.mass_kg / (2 * t.pads_per_lane)
    assert h * laws.ground_triangles_d / pad_share < 0.5
    assert h * laws.rim_triangles_d / pad_share < 0.5
    assert h * 2 * laws.tooth_sphere_d / (0.5 * t.mass_kg) < 0.5
    assert h * spec.idler.tensioner_damping_nspm / spec.idler.mass_kg < 0.5
    assert np.all(np.array([laws.hull_sphere_d, laws.stop_sphere_d]) > 0)


def test_the_compiled_paths_laws_are_the_files_properties(spec):
    """Each pair returns its file restitution at the stated impact speed; the Hertz rims have the file's
    stiffness as their tangent at a pad's static share of a wheel load; friction as the file says."""
    c, laws = spec.contact, pair_laws(spec)
    v = c.restitution_impact_speed_mps
    for name, e in (("pad/ground", c.ground_restitution), ("pad/wheel", c.wheel_restitution),
                    ("horn/wheel", c.wheel_restitution), ("pin/tooth", c.tooth_restitution),
                    ("hull/ground", c.hull_restitution), ("bump stop", spec.suspension.bump_stop_restitution)):
        assert hunt_crossley_restitution(laws[name].alpha * v) == pytest.approx(e, abs=1e-9), name
    rim = laws["pad/wheel"]
    load = static_pad_load_n(spec)
    assert load == pytest.approx(spec.total_mass_kg * 9.81 / 12 / 8)
    depth = (load / rim.k) ** (1 / rim.exponent)
    assert rim.exponent == 1.5 and rim.k * rim.exponent * depth ** (rim.exponent - 1) == pytest.approx(c.wheel_stiffness_npm)
    assert hertz_coefficient(3e6, 4000.0, 1.0) == pytest.approx(3e6)
    assert laws["pad/ground"].ground_mu and laws["pad/ground"].decay_spm == c.ground_friction_decay_spm
    assert not laws["hull/ground"].ground_mu and laws["hull/ground"].mu == c.hull_friction


def test_the_compiled_paths_damping_keeps_the_explicit_step_stable(spec):
    """Hunt-Crossley damping is alpha times the load: at a pad's static share of a wheel load, and at ten
    times it (a nose landing's peak), h c / m on the pad's share of a shoe stays below 1."""
    h, laws, t = SolverSettings().step_size_s, pair_laws(spec), spec.track
    pad_share = t.mass_kg / (2 * t.pads_per_lane)
    for name in ("pad/wheel", "pad/ground"):
        assert h * laws[name].alpha * static_pad_load_n(spec) / pad_share < 0.1, name
        assert h * laws[name].alpha * 10 * static_pad_load_n(spec) / pad_share < 1.0, name


@pytest.mark.parametrize("vehicle", ["reference.yaml", "m113.yaml"])
def test_the_sprockets_teeth_meet_the_ground_only_through_the_track(vehicle):
    """Sphere teeth fill the gap between two seated pins only by reaching beyond the shoes' ground face
    (a real tooth ends inside the track), so the compiled path has no tooth/ground pair: a sprocket
    meets the ground through its track's pads and pins. A pin on the ground moves its shoe."""
    from study.vehicle.contact import TOOTH
    from study.vehicle.vehicle_contact import GROUND_LAW, LAW_NAMES

    spec = VehicleSpec.model_validate(YAML(typ="safe").load((REFERENCE.parent / vehicle).read_text()))
    sp = spec.sprocket
    tooth_reach = max(spec.sprocket_pitch_radius_m + sp.tooth_radius_m,
                      spec.sprocket_pitch_radius_m + sp.tooth_tip_height_m + sp.tooth_tip_radius_ratio * sp.tooth_radius_m)
    shoe_face = spec.sprocket_pitch_radius_m + spec.track.pad_radius_m
    assert tooth_reach > shoe_face + 0.005                    # the teeth would strike through the track
    laws, m = pair_laws(spec), linear_laws(spec).effective_mass_kg
    assert "tooth/ground" not in laws and "tooth/ground" not in LAW_NAMES and TOOTH not in GROUND_LAW
    assert laws["pin/ground"].light_mass_kg == laws["pin/tooth"].light_mass_kg == m["pin/tooth"]
