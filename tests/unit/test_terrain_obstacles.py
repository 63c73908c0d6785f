"""Obstacle roads: exact face positions and heights (1e-9 m: the geometry is built from the spec's
numbers, only rounding may differ), outward normals, heights, friction per element."""
from __future__ import annotations

import numpy as np
import pytest

from study.config.terrain import (FlatTerrain, HalfRoundTerrain, PlatformTerrain, TrapezoidTerrain, TrenchTerrain,
                                  WallTerrain)
from study.terrain import build_terrain

EXACT = 1e-9


def _vertical_triangles(mesh, normal_x):
    """Mask (M,) of the triangles whose unit normal is (normal_x, 0, 0)."""
    return np.isclose(mesh.normals[:, 0], normal_x, atol=1e-12)


def _face_extent(mesh, vertical):
    """x positions and z range [m] of the nodes of the selected triangles."""
    nodes = mesh.points[np.unique(mesh.triangles[vertical])]
    return nodes[:, 0], nodes[:, 2].min(), nodes[:, 2].max()


@pytest.mark.parametrize("width_m", [2.0, 2.3, 2.7])
@pytest.mark.parametrize("edge_radius_m", [0.0, 0.15])
def test_trench_has_exact_width_depth_and_outward_faces(width_m, edge_radius_m):
    spec = TrenchTerrain(width_m=width_m, depth_m=2.0, edge_radius_m=edge_radius_m, position_m=20.0, length_m=60.0)
    terrain = build_terrain(spec, max_dx_m=0.05)
    mesh = terrain.mesh
    near, far = _vertical_triangles(mesh, +1.0), _vertical_triangles(mesh, -1.0)
    near_x, near_bottom, near_top = _face_extent(mesh, near)
    far_x, far_bottom, far_top = _face_extent(mesh, far)
    assert np.all(np.abs(near_x - 20.0) < EXACT)                  # near face looks +x, into the gap
    assert np.all(np.abs(far_x - (20.0 + width_m)) < EXACT)       # far face looks -x, back at the vehicle
    assert far_x[0] - near_x[0] == pytest.approx(width_m, abs=EXACT)
    for bottom, top in ((near_bottom, near_top), (far_bottom, far_top)):
        assert bottom == pytest.approx(-2.0, abs=EXACT)
        assert top == pytest.approx(-edge_radius_m, abs=EXACT)
    assert np.all(mesh.normals[~(near | far), 2] > 0)
    assert [(f.x_m, f.normal_x) for f in terrain.faces] == [(20.0, 1), (20.0 + width_m, -1)]
    assert terrain.obstacle.kind == "trench" and terrain.obstacle.size["width_m"] == width_m


def test_trench_heights_and_rounded_edges():
    spec = TrenchTerrain(width_m=2.5, depth_m=1.5, edge_radius_m=0.2, position_m=20.0, length_m=60.0)
    terrain = build_terrain(spec, max_dx_m=0.05)
    x = np.array([10.0, 19.8, 20.0, 20.001, 21.0, 22.5, 22.7, 40.0])
    np.testing.assert_allclose(terrain.height(x, 0.3), [0, 0, -0.2, -1.5, -1.5, -0.2, 0, 0], atol=1e-12)
    centre = (19.8, -0.2)                                           # near rounding: a quarter circle of 0.2 m
    on_arc = (terrain.surface.x_m > 19.8) & (terrain.surface.x_m < 20.0)
    radii = np.hypot(terrain.surface.x_m[on_arc] - centre[0], terrain.surface.z_m[on_arc, 0] - centre[1])
    np.testing.assert_allclose(radii, 0.2, atol=1e-12)
    np.testing.assert_array_equal(terrain.z_left_m, terrain.z_right_m)


@pytest.mark.parametrize("height_m", [0.4, 0.65, 0.9])
def test_wall_is_a_true_vertical_step_of_exact_height(height_m):
    terrain = build_terrain(WallTerrain(height_m=height_m, position_m=20.0, length_m=60.0), max_dx_m=0.05)
    mesh = terrain.mesh
    face = _vertical_triangles(mesh, -1.0)
    face_x, bottom, top = _face_extent(mesh, face)
    assert face.sum() > 0 and np.all(np.abs(face_x - 20.0) < EXACT)
    assert bottom == pytest.approx(0.0, abs=EXACT) and top == pytest.approx(height_m, abs=EXACT)
    assert not np.any(_vertical_triangles(mesh, +1.0))
    assert np.all(mesh.normals[~face, 2] > 0)
    np.testing.assert_allclose(terrain.height([19.99, 20.0, 30.0], 0.0), [0.0, height_m, height_m], atol=1e-12)
    assert terrain.faces[0].z_top_m - terrain.faces[0].z_bottom_m == pytest.approx(height_m, abs=EXACT)


def test_wall_edge_rounding():
    terrain = build_terrain(WallTerrain(height_m=0.8, edge_radius_m=0.1, position_m=20.0), max_dx_m=0.05)
    assert terrain.faces[0].z_top_m == pytest.approx(0.7, abs=EXACT)
    assert terrain.height(20.1, 0.0) == pytest.approx(0.8, abs=EXACT)
    assert terrain.height(20.05, 0.0) == pytest.approx(0.7 + np.sqrt(0.1 ** 2 - 0.05 ** 2), abs=1e-4)  # chord sag


def test_platform_bumps_at_their_places_with_exact_crests():
    spec = PlatformTerrain(bump_height_m=0.15, bump_length_m=0.6, spacing_m=5.0, count=5, position_m=20.0)
    terrain = build_terrain(spec, max_dx_m=0.05)
    crests = 20.3 + 5.0 * np.arange(5)
    np.testing.assert_allclose(terrain.height(crests, 1.0), 0.15, atol=1e-12)
    np.testing.assert_allclose(terrain.height(crests - 0.3, 1.0), 0.0, atol=1e-12)     # feet
    np.testing.assert_allclose(terrain.height(crests + 2.0, 1.0), 0.0, atol=1e-12)
    assert np.all(terrain.mesh.normals[:, 2] > 0) and terrain.faces == ()
    assert terrain.obstacle.end_m == pytest.approx(40.6)


def test_half_round_is_a_semicircle():
    terrain = build_terrain(HalfRoundTerrain(height_m=0.3, position_m=20.0), max_dx_m=0.05)
    on_bump = (terrain.surface.x_m >= 20.0) & (terrain.surface.x_m <= 20.6)
    radii = np.hypot(terrain.surface.x_m[on_bump] - 20.3, terrain.surface.z_m[on_bump, 0])
    np.testing.assert_allclose(radii, 0.3, atol=1e-12)
    assert on_bump.sum() >= 36 + 1                      # at most 5 degrees per segment


def test_trapezoid_faces_and_slopes():
    steep = build_terrain(TrapezoidTerrain(height_m=0.5, base_width_m=2.0, approach_angle_deg=90), max_dx_m=0.05)
    assert [(f.x_m, f.normal_x, f.z_top_m) for f in steep.faces] == [(20.0, -1, 0.5), (22.0, 1, 0.5)]
    sloped = build_terrain(TrapezoidTerrain(height_m=0.5, base_width_m=2.0, approach_angle_deg=45,
                                            departure_angle_deg=30), max_dx_m=0.05)
    np.testing.assert_allclose(sloped.height([20.25, 20.5, 21.0, 22.0 - 0.5 / np.tan(np.radians(30))], 0.0),
                               [0.25, 0.5, 0.5, 0.5], atol=1e-12)
    assert sloped.obstacle.size["top_width_m"] == pytest.approx(2.0 - 0.5 - 0.5 * np.sqrt(3))
    assert sloped.faces == () and np.all(sloped.mesh.normals[:, 2] > 0)


def test_obstacle_friction_applies_to_the_obstacle_elements_only():
    spec = TrenchTerrain(width_m=2.5, position_m=20.0, friction_static=0.8, obstacle_friction_static=0.5)
    mesh = build_terrain(spec, max_dx_m=0.05).mesh
    centroid_x = mesh.points[mesh.triangles, 0].mean(axis=1)
    inside = (centroid_x > 20.0) & (centroid_x < 22.5)
    vertical = np.abs(mesh.normals[:, 0]) > 0.999
    np.testing.assert_array_equal(mesh.friction[inside | vertical], 0.5)
    np.testing.assert_array_equal(mesh.friction[~(inside | vertical)], 0.8)
    plain = build_terrain(TrenchTerrain(width_m=2.5, friction_static=0.7), max_dx_m=0.05).mesh
    assert np.all(plain.friction == 0.7)


def test_flat_road():
    terrain = build_terrain(FlatTerrain(length_m=100.0), max_dx_m=0.1)
    assert terrain.obstacle is None and terrain.faces == ()
    assert np.all(terrain.z_left_m == 0) and np.all(terrain.mesh.points[:, 2] == 0)
    np.testing.assert_allclose(terrain.mesh.normals, np.tile([0.0, 0.0, 1.0], (len(terrain.mesh.normals), 1)))
