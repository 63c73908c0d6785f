"""Pavement mesh: orientation, resolution rule, agreement with height(), CSV export, size."""
from __future__ import annotations

import csv

import numpy as np
import pytest

from study.config.terrain import Iso8608Terrain, TrenchTerrain, WallTerrain
from study.terrain import build_terrain
from study.terrain.mesh import SurfaceGrid


@pytest.fixture(scope="module")
def road():
    spec = Iso8608Terrain(road_class="E", length_m=120.0, lead_in_m=5.0, ramp_in_m=5.0, coherence="independent")
    return build_terrain(spec, max_dx_m=0.1, road_width_m=5.0)


@pytest.fixture(scope="module")
def trench():
    return build_terrain(TrenchTerrain(width_m=2.7, edge_radius_m=0.1), max_dx_m=0.05)


def test_triangles_are_counter_clockwise_from_outside(road, trench):
    for terrain in (road, trench):
        mesh = terrain.mesh
        corners = mesh.points[mesh.triangles]
        cross = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        np.testing.assert_allclose(cross / np.linalg.norm(cross, axis=1, keepdims=True), mesh.normals, atol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-12)
        road_surface = np.abs(mesh.normals[:, 0]) < 0.999
        assert np.all(mesh.normals[road_surface, 2] > 0)
        assert mesh.triangles.dtype.kind == "i" and mesh.points.shape[1] == 3
        assert mesh.friction.shape == (len(mesh.triangles),)


def test_mesh_covers_the_road_with_steps_no_longer_than_max_dx(road, trench):
    for terrain, max_dx in ((road, 0.1), (trench, 0.05)):
        x, y = terrain.mesh.points[:, 0], terrain.mesh.points[:, 1]
        assert x.min() == -10.0 and x.max() == terrain.length_m          # 10 m rear apron behind x = 0
        assert y.min() == -2.5 and y.max() == 2.5
        assert np.diff(terrain.surface.x_m).max() <= max_dx + 1e-12
        assert np.diff(terrain.x_m).max() <= max_dx + 1e-12
        np.testing.assert_allclose(np.diff(terrain.x_m), terrain.x_m[1] - terrain.x_m[0], rtol=1e-9)


def test_random_road_tracks_sit_at_plus_minus_half_gauge(road):
    exact = 1e-15   # interpolation at a node: 1 ulp of a centimetre-size height
    np.testing.assert_array_equal(road.surface.z_m[road.surface.x_m >= 0][:, [1, -2]],
                                  np.column_stack([road.z_right_m, road.z_left_m]))
    np.testing.assert_allclose(road.height(road.x_m, +1.4), road.z_left_m, atol=exact)
    np.testing.assert_allclose(road.height(road.x_m, -1.4), road.z_right_m, atol=exact)
    np.testing.assert_allclose(road.height(road.x_m, 2.5), road.z_left_m, atol=exact)   # flat outside a track
    np.testing.assert_allclose(road.height(road.x_m, 0.0), (road.z_left_m + road.z_right_m) / 2, atol=1e-15)
    assert not np.allclose(road.z_left_m, road.z_right_m)


def test_height_is_the_mesh_surface(road, trench):
    """Inside a triangle the surface is the plane through its corners: height() at a point inside
    each triangle (the centroid, and a point near one corner) equals the barycentric interpolation."""
    for terrain in (road, trench):
        mesh = terrain.mesh
        corners = mesh.points[mesh.triangles]
        sloped = np.abs(mesh.normals[:, 2]) > 1e-9
        for weights in ([1 / 3, 1 / 3, 1 / 3], [0.8, 0.15, 0.05]):
            inside = np.einsum("k,mkd->md", np.array(weights), corners[sloped])
            np.testing.assert_allclose(terrain.height(inside[:, 0], inside[:, 1]), inside[:, 2], atol=1e-12)


def test_height_broadcasts_and_clamps(trench):
    x = np.linspace(0, 60, 7)[:, None]
    y = np.array([-3.0, 0.0, 3.0])[None, :]
    assert trench.height(x, y).shape == (7, 3)
    assert trench.height(-20.0, 0.0) == 0.0 and trench.height(100.0, 9.0) == 0.0


def test_csv_export_round_trips(trench, tmp_path):
    trench.mesh.write_csv(tmp_path)
    with open(tmp_path / "nodes.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["id", "x_m", "y_m", "z_m"] and len(rows) == len(trench.mesh.points) + 1
    nodes = np.loadtxt(tmp_path / "nodes.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(nodes[:, 0], np.arange(len(nodes)))
    np.testing.assert_allclose(nodes[:, 1:], trench.mesh.points, atol=1e-9)
    with open(tmp_path / "triangles.csv") as f:
        header = next(csv.reader(f))
    assert header == ["id", "n1", "n2", "n3", "nx", "ny", "nz", "friction"]
    triangles = np.loadtxt(tmp_path / "triangles.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(triangles[:, 1:4].astype(int), trench.mesh.triangles)
    np.testing.assert_allclose(triangles[:, 4:7], trench.mesh.normals, atol=1e-8)
    np.testing.assert_allclose(triangles[:, 7], trench.mesh.friction)


def test_the_papers_example_16_nodes_make_14_triangles():
    """Paper, section 3: 16 pavement nodes (Table 4) joined into 14 triangles (Table 5), i.e. two rows
    of 8 nodes along the road."""
    x = np.arange(8.0)
    grid = SurfaceGrid(x, np.array([-2.5, 2.5]), np.column_stack([0.1 * np.sin(x)] * 2), np.full(7, 0.9))
    mesh = grid.mesh()
    assert mesh.points.shape == (16, 3) and mesh.triangles.shape == (14, 3)
    assert np.all(mesh.normals[:, 2] > 0)


def test_triangle_counts_stay_reasonable():
    random_road = build_terrain(Iso8608Terrain(road_class="D", length_m=500.0), max_dx_m=0.1)
    assert len(random_road.mesh.triangles) < 45_000        # 5100 stations x 4 lateral strips x 2
    trench = build_terrain(TrenchTerrain(width_m=2.7, length_m=60.0), max_dx_m=0.05)
    assert len(trench.mesh.triangles) < 6_000              # 1400 stations x 2 strips x 2


def test_bad_build_arguments_are_refused():
    with pytest.raises(ValueError, match="max_dx_m"):
        build_terrain(WallTerrain(height_m=0.5), max_dx_m=0.0)
    with pytest.raises(ValueError, match="track gauge"):
        build_terrain(Iso8608Terrain(road_class="B", length_m=100.0), road_width_m=2.0)
