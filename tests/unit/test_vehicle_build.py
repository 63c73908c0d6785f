"""The built Exudyn system (assembled, not simulated): body count, rigid-shoe tracks, contacts."""
from pathlib import Path

import numpy as np
import pytest
from ruamel.yaml import YAML

from study.config.vehicle import VehicleSpec
from study.vehicle.builder import build_vehicle
from study.vehicle.exu import exu
from study.terrain.mesh import flat_surface

REFERENCE = Path(__file__).resolve().parents[2] / "scenarios" / "vehicles" / "reference.yaml"


@pytest.fixture(scope="module")
def model():
    spec = VehicleSpec.model_validate(YAML(typ="safe").load(REFERENCE.read_text()))
    return build_vehicle(spec, flat_surface(-10.0, 30.0, 4.0), x_range_m=(-10.0, 30.0))


def test_at_least_220_rigid_bodies(model):
    assert model.counts["bodies"] >= 220
    assert model.counts["bodies"] == model.spec.body_count
    rigid = [i for i in range(model.mbs.systemData.NumberOfObjects())
             if model.mbs.GetObject(i)["objectType"] == "RigidBody"]
    assert len(rigid) == model.counts["bodies"]
    assert model.counts["coordinates"] == 6 * model.counts["bodies"]  # Lie-group rotation-vector nodes


def test_both_tracks_are_closed_chains_of_rigid_shoes(model):
    shoes = model.spec.track.shoes
    assert [len(s.shoes) for s in model.sides] == [shoes, shoes]
    pins = [i for i in range(model.mbs.systemData.NumberOfObjects())
            if model.mbs.GetObject(i)["objectType"] == "ConnectorRigidBodySpringDamper"]
    # shoe pins (one per shoe, closing the loop) + 4 bearings per wheel station... at least the pins
    assert len(pins) >= 2 * shoes
    for side in model.sides:
        node = model.mbs.GetNode(side.shoes[0].node)
        assert node["nodeType"] == "RigidBodyRotVecLG"
    ys = [s.y_m for s in model.sides]
    assert ys[0] == pytest.approx(-ys[1]) and ys[0] > 0


def test_contact_elements(model):
    """The compiled path (default) takes the rims as cylinders, the reference path as triangle meshes;
    both the same spheres and ground. Per side: 6 road wheels, the idler, 3 rollers, the sprocket hub."""
    c = model.counts
    assert c["contact_spheres"] > 1000 and c["static_triangles"] > 0
    assert c["rims"] == 2 * (model.spec.road_wheels.count + 1 + len(model.spec.support_rollers.x_m) + 1)
    assert c["dynamic_triangles"] == 0
    general = build_vehicle(model.spec, flat_surface(-10.0, 30.0, 4.0), x_range_m=(-10.0, 30.0), contact_path="general")
    g = general.counts
    assert g["contact_spheres"] == c["contact_spheres"] and g["static_triangles"] == c["static_triangles"]
    assert g["dynamic_triangles"] > 0 and g["rims"] == c["rims"]


def test_initial_state_is_finite(model):
    q = model.mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Initial)
    assert np.all(np.isfinite(q))


def test_each_contact_family_is_left_out_whole_and_alone(model):
    """A build without a family (a cost measurement) lacks exactly that family's primitives: per shoe
    2 lanes x pads_per_lane pads, 2 pin ends, 1 horn; per sprocket 2 rings x 2 spheres per tooth."""
    from study.vehicle.contact import ALL_FAMILIES
    spec = model.spec
    ground = flat_surface(-10.0, 30.0, 4.0)
    shoes = 2 * spec.track.shoes
    expected = {"pads": shoes * 2 * spec.track.pads_per_lane, "horns": shoes, "pins and teeth": shoes * 2 + 2 * 4 * spec.sprocket.teeth}
    for family, spheres in expected.items():
        built = build_vehicle(spec, ground, x_range_m=(-10.0, 30.0),
                              contact_families=ALL_FAMILIES - {family})
        assert model.counts["contact_spheres"] - built.counts["contact_spheres"] == spheres, family
        assert built.counts["rims"] == model.counts["rims"]
        assert built.counts["bodies"] == model.counts["bodies"]
    no_rims = build_vehicle(spec, ground, x_range_m=(-10.0, 30.0),
                            contact_families=ALL_FAMILIES - {"rims"})
    assert no_rims.counts["rims"] == 0
    assert no_rims.counts["contact_spheres"] == model.counts["contact_spheres"]


def test_the_bodies_carry_the_vehicle_mass_and_give_its_centre_of_mass_velocity(model):
    """Load sum: the bodies' masses are the vehicle file's total mass, as Exudyn holds them. Momentum:
    set moving as in steady driving at 8 m/s (impose_forward_speed), the whole vehicle's centre of
    mass moves at 8 m/s along the hull x: the wheels only spin, and the shoes' velocities relative to
    the hull, v (r[i-1] - r[i+1]) / 2p around a closed loop, sum to zero (the sum telescopes)."""
    from study.vehicle.probe import Probe, impose_forward_speed

    masses = [b.mass_kg for b in model.bodies]
    assert len(masses) == model.counts["bodies"]
    assert sum(masses) == pytest.approx(model.spec.total_mass_kg, rel=1e-12)
    assert [model.mbs.GetObjectParameter(b.body, "mass") for b in model.bodies[:5]] == pytest.approx(masses[:5])
    impose_forward_speed(model, 8.0)
    sd = model.mbs.systemData
    sd.SetODE2Coordinates_t(sd.GetODE2Coordinates_t(configuration=exu.ConfigurationType.Initial),
                            configuration=exu.ConfigurationType.Current)
    probe = Probe(model)
    _, _, rot, _ = probe.hull()
    velocity = probe.vehicle_velocity()
    assert float(velocity @ rot[:, 0]) == pytest.approx(8.0, rel=1e-9)
    assert np.linalg.norm(velocity - (velocity @ rot[:, 0]) * rot[:, 0]) < 1e-9 * 8.0


def test_a_run_of_track_lying_on_a_wheel_from_above_is_no_load_on_it(model):
    """A top-run shoe moved down onto road wheel 3 (its pads 5 mm into the rim's top): the wheel's net
    vertical contact force goes down by what that shoe presses, while the load the wheel carries (its
    contacts below the axle, the wheel-load channels) stays what the bottom run gives it."""
    c = model.contact
    side, wheel = model.sides[0], model.sides[0].wheels[2]
    index = {id(b): i for i, b in enumerate(c.bodies)}
    q, qt = np.zeros(6 * len(c.bodies)), np.zeros(6 * len(c.bodies))
    c.evaluate(q, qt)
    net_before, load_before = c.system_forces()[wheel.ode2 + 2], c.wheel_loads_z([wheel])[0]
    top = max(side.shoes, key=lambda s: c.ref_pos[index[id(s)], 2])        # a shoe of the top run
    w, s = c.ref_pos[index[id(wheel)]], c.ref_pos[index[id(top)]]
    rw, pad = model.spec.road_wheels.radius_m, model.spec.track.pad_radius_m
    target = np.array([w[0], s[1], w[2] + rw + pad - 0.005])
    q[6 * index[id(top)]: 6 * index[id(top)] + 3] = target - s
    c.evaluate(q, qt)
    net, load = c.system_forces()[wheel.ode2 + 2], c.wheel_loads_z([wheel])[0]
    assert net < net_before - 1e3          # the shoe presses the wheel down by kN
    assert load == pytest.approx(load_before, rel=1e-9, abs=1e-6)


def test_a_bump_stop_meets_its_arm_in_the_arms_own_plane(model):
    """The bump stop's two spheres lie in the lateral plane of the arm's centre of mass, so the stop
    pushes the arm about its pivot and not about its long axis: the arm's free point mass at the stop,
    along the stop's normal (the arm's arc there), is its mass but for the small rotation about its own
    centre (0.025 m along the arm: 106 of 110 kg); at the pivot's plane (0.165 m beside the centre,
    model 0.6.1) it was 33 kg, and the stop's damping, held against 1,404 kg, went on and off at every step."""
    from study.vehicle import contact_kernel as ck
    from study.vehicle.contact import STOP
    c, a = model.contact, model.contact.arrays
    w = c.work
    nb = len(c.bodies)
    ck.body_states(np.zeros(6 * nb), np.zeros(6 * nb), c.ref_pos, c.ref_rot, w["pos"], w["rot"], w["vel"], w["omega"])
    stops = [p for p, law in enumerate(a["pair_law"]) if c.law_names[law] == "bump stop"]
    assert len(stops) == 2 * model.spec.road_wheels.count
    arm_mass = model.spec.suspension.arm_mass_kg
    for p in stops:
        i, j = a["pairs"][p]
        arm = a["sphere_body"][i]
        assert model.contact.bodies[a["sphere_body"][j]] is model.hull
        p_arm = w["pos"][arm] + w["rot"][arm] @ a["sphere_local"][i]
        p_hull = w["pos"][a["sphere_body"][j]] + w["rot"][a["sphere_body"][j]] @ a["sphere_local"][j]
        assert p_arm[1] == pytest.approx(w["pos"][arm][1], abs=1e-9) == pytest.approx(p_hull[1], abs=1e-9)
        u = (p_arm - w["pos"][arm])[[0, 2]]
        n = np.array([-u[1], 0.0, u[0]]) / np.linalg.norm(u)    # the arm's arc at the stop sphere
        inverse = ck._inverse_point_mass(arm, *p_arm, *n, w["pos"], w["rot"], a["inv_mass"], a["inv_inertia"])
        assert 0.95 * arm_mass < 1.0 / inverse < arm_mass
