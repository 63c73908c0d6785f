"""Belt path, loop closure, meshes and drive controller (pure numpy, no Exudyn)."""

import numpy as np
import pytest

from study.vehicle import geometry
from study.vehicle.drive import SpeedController
from study.vehicle.meshes import dual_wheel_mesh, flat_ground_mesh

# fixtures `spec` (the reference vehicle) and `geo` (its side geometry): tests/unit/conftest.py


def test_loop_closes_with_exact_pitch(spec, geo):
    pins = geo.pins
    chords = np.linalg.norm(np.roll(pins, -1, axis=0) - pins, axis=1)
    assert len(pins) == spec.track.shoes
    assert np.allclose(chords, spec.track.pitch_m, atol=1e-5)


def test_idler_moved_by_closure_is_ahead_of_the_wheels(spec, geo):
    assert geo.idler_x > spec.road_wheels.x_m[0] + spec.road_wheels.radius_m
    assert abs(geo.idler_x - spec.idler.x_m) < 0.5


def test_bottom_run_lies_on_the_ground(spec, geo):
    bottom = geo.pins[:, 1].min()
    assert bottom == pytest.approx(spec.road_wheels.z_m - spec.road_wheels.radius_m - spec.track.pad_radius_m, abs=1e-3)


def test_shoe_frames_point_into_the_loop(geo):
    centres, angles = geometry.shoe_frames(geo.pins)
    inward = np.column_stack([np.sin(angles), np.cos(angles)])  # local z of R_y(a) in (x, z)
    to_middle = np.mean(geo.pins, axis=0) - centres
    assert np.all(np.einsum("ij,ij->i", inward, to_middle) > 0)


def test_sprocket_pins_sit_on_the_pitch_circle(spec, geo):
    r = np.hypot(*(geo.pins - geo.sprocket).T)
    assert np.sum(np.abs(r - spec.sprocket_pitch_radius_m) < 1e-6) >= 3


def _normals(points, tris):
    p0, p1, p2 = (points[tris[:, k]] for k in range(3))
    return np.cross(p1 - p0, p2 - p0), (p0 + p1 + p2) / 3


def test_dual_wheel_mesh_normals_outward():
    pts, tris = dual_wheel_mesh(0.33, 0.14, 0.08, 48, 0.1)
    n, c = _normals(pts, tris)
    rim = np.abs(n[:, 1]) < 1e-12
    radial = c[rim][:, [0, 2]]
    assert np.all(np.einsum("ij,ij->i", n[rim][:, [0, 2]], radial) > 0)
    faces = ~rim
    assert np.all(n[faces][:, 1] * c[faces][:, 1] < 0)  # faces look into the gap


def test_flat_ground_normals_up():
    pts, tris = flat_ground_mesh(-10, 50, 3)
    n, _ = _normals(pts, tris)
    assert np.all(n[:, 2] > 0)


def test_controller_limits_and_signs(spec):
    c = SpeedController(spec.drive, spec.sprocket_pitch_radius_m, target_mps=10.0)
    tl, tr = c.update(0.0, 0.0, 0.0, 0.0, (0.0, 0.0))
    assert tl == pytest.approx(spec.drive.max_sprocket_torque_nm) and tr == tl
    c = SpeedController(spec.drive, spec.sprocket_pitch_radius_m, target_mps=30.0)
    omega = 20.0 / spec.sprocket_pitch_radius_m
    tl, tr = c.update(0.0, 20.0, 0.0, 0.0, (omega, omega))
    assert (tl + tr) * omega == pytest.approx(spec.drive.engine_power_w, rel=1e-9)
    c = SpeedController(spec.drive, spec.sprocket_pitch_radius_m, target_mps=5.0)
    tl, tr = c.update(0.0, 5.0, 0.01, 0.0, (1.0, 1.0))  # heading left: more torque on the left
    assert tl > tr


def test_steering_keeps_priority_at_the_power_limit(spec):
    """At full power the left/right difference the yaw loop asks for is kept; the common part gives."""
    d = spec.drive
    omega = 15.0 / spec.sprocket_pitch_radius_m
    free = SpeedController(d, spec.sprocket_pitch_radius_m, target_mps=5.0)
    tl0, tr0 = free.update(0.0, 5.0, 0.02, 0.0, (1.0, 1.0))  # no power limit at 1 rad/s
    c = SpeedController(d, spec.sprocket_pitch_radius_m, target_mps=30.0)
    tl, tr = c.update(0.0, 15.0, 0.02, 0.0, (omega, omega))  # far below the target: power-limited
    assert (tl + tr) * omega == pytest.approx(d.engine_power_w, rel=1e-9)
    assert tl - tr == pytest.approx(tl0 - tr0, rel=1e-9)
    assert tl - tr > 0.0


def test_the_idler_crank_pivots_behind_and_below_its_axle(spec, geo):
    """The crank runs from its pivot up and forward to the idler axle at its angle: the track's pull
    (rearward, down the front run) and an upward load on the idler both turn it against the tensioner."""
    from study.vehicle.geometry import idler_crank, idler_pull_per_tension
    crank = idler_crank(spec, geo)
    a = np.radians(spec.idler.crank_angle_deg)
    assert crank.pivot == pytest.approx([geo.idler_x - spec.idler.crank_length_m * np.cos(a),
                                         spec.idler.z_m - spec.idler.crank_length_m * np.sin(a)])
    pull = idler_pull_per_tension(spec, geo)
    assert pull[0] < -1.5 and pull[1] < 0   # both runs leave rearward; the front run also pulls down
    r = spec.idler.crank_length_m * crank.along
    upward_load_moment = -r[0] * 1.0     # (r x F)_y for F = (0, 1): same sense as the track's pull
    assert np.sign(upward_load_moment) == np.sign(crank.tension_torque_nm_per_n) == -1


def test_the_static_tension_balances_the_crank(spec, geo):
    """The design's moment balance about the pivot: the cylinder's preload times the crank length and the
    idler's and crank's weights against the tension's moment (32.8 kN for the reference vehicle)."""
    from study.vehicle.geometry import idler_crank, static_track_tension_n
    crank, idl = idler_crank(spec, geo), spec.idler
    tension = static_track_tension_n(spec, geo)
    weight = 9.81 * crank.length_m * crank.along[0] * (idl.mass_kg + 0.5 * idl.crank_mass_kg)
    assert idl.tensioner_preload_n * crank.length_m + weight + tension * crank.tension_torque_nm_per_n == pytest.approx(0.0, abs=1e-6)
    assert 25e3 < tension < 40e3
