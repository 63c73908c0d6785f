"""One entry point from a terrain spec to everything the vehicle and the reports need: profiles, an
exact height function, the pavement mesh, the obstacle's description.

Resolution rule: no mesh station interval is longer than ``max_dx_m`` (pass half the track-shoe pitch
or less); stations sit exactly on every vertex of an obstacle section, so face positions, widths and
heights are exact. A random road is sampled on its uniform profile grid, which must resolve the
shortest wave synthesised (``max_dx_m`` below 1 / (2 n_max)). The mesh also covers a flat apron of
``rear_apron_m`` behind x = 0 so that a vehicle placed with its centre near x = 0 stands on ground.
A road too large to build (:mod:`study.terrain.size`) is refused before anything is allocated.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from study.config.terrain import Iso8608Terrain
from study.terrain.iso8608 import ramp_in_weight, road_class_gd, track_harmonics
from study.terrain.mesh import PavementMesh, SurfaceGrid, lateral_columns
from study.terrain.obstacles import ObstacleInfo, Section, VerticalFace, obstacle_section
from study.terrain.size import terrain_size_problem


@dataclass(frozen=True)
class Terrain:
    """A built road. x forward from the start (0 .. ``length_m``), y to the left, z up; metres.

    ``x_m`` (K,) uniform profile grid; ``z_left_m``, ``z_right_m`` (K,) the track profiles on it (on a
    vertical face, its top); ``surface`` the exact ground the mesh triangulates; ``mesh`` the pavement
    mesh; ``faces`` the vertical faces; ``obstacle`` the obstacle (None on flat and random roads);
    ``outline_xz_m`` (P, 2) the exact longitudinal section of a road that is the same across its
    width (two vertices at one x: a vertical face), None on a random road; ``track_gauge_m`` the
    left/right track distance the profiles were made for (None when the road is the same across).
    """

    x_m: np.ndarray
    z_left_m: np.ndarray
    z_right_m: np.ndarray
    length_m: float
    road_width_m: float
    track_gauge_m: float | None
    surface: SurfaceGrid
    mesh: PavementMesh
    faces: tuple[VerticalFace, ...]
    obstacle: ObstacleInfo | None
    outline_xz_m: np.ndarray | None

    def height(self, x_m, y_m) -> np.ndarray:
        """Ground height z [m] at (x_m, y_m), vectorised and broadcast; the surface of ``mesh``."""
        return self.surface.height(x_m, y_m)

    def write_profile_csv(self, path: str | os.PathLike) -> None:
        """Write the profiles as CSV with the columns x_m,z_left_m,z_right_m."""
        np.savetxt(Path(path), np.column_stack([self.x_m, self.z_left_m, self.z_right_m]), delimiter=",",
                   header="x_m,z_left_m,z_right_m", comments="", fmt="%.12g")


def build_terrain(spec, max_dx_m: float = 0.1, road_width_m: float = 5.0, *, max_dy_m: float = 2.5,
                  rear_apron_m: float = 10.0) -> Terrain:
    """Build the road ``spec`` (any TerrainSpec).

    ``max_dx_m`` longest mesh step along the road [m]; ``road_width_m`` mesh width, centred on y = 0 [m];
    ``max_dy_m`` longest mesh step across [m]; ``rear_apron_m`` flat ground meshed behind x = 0 [m].
    """
    for name, value in (("max_dx_m", max_dx_m), ("road_width_m", road_width_m), ("max_dy_m", max_dy_m)):
        if not value > 0:
            raise ValueError(f"{name} must be positive, not {value!r}")
    if not rear_apron_m >= 0:
        raise ValueError(f"rear_apron_m must not be negative, not {rear_apron_m!r}")
    too_large = terrain_size_problem(spec, max_dx_m, road_width_m, max_dy_m=max_dy_m, rear_apron_m=rear_apron_m)
    if too_large:
        raise ValueError(too_large)
    x_m = _uniform_grid(spec.length_m, max_dx_m)
    if isinstance(spec, Iso8608Terrain):
        return _random_road(spec, x_m, road_width_m, max_dy_m, rear_apron_m)
    return _obstacle_road(obstacle_section(spec, max_dx_m), x_m, max_dx_m, road_width_m, max_dy_m, rear_apron_m)


def check_terrain_covers(spec, distance_m: float) -> None:
    """Raise ValueError if the road ``spec`` is shorter than a run of ``distance_m`` [m] from x = 0."""
    if spec.length_m < distance_m:
        raise ValueError(f"the road is {spec.length_m:g} m long, shorter than the run's {distance_m:g} m: "
                         f"set terrain length_m to at least {distance_m:g}")


def _uniform_grid(length_m: float, max_dx_m: float) -> np.ndarray:
    """Points 0 .. length_m [m], evenly spaced, no step above max_dx_m."""
    return np.linspace(0.0, length_m, math.ceil(length_m / max_dx_m - 1e-9) + 1)


def _random_road(spec: Iso8608Terrain, x_m: np.ndarray, road_width_m: float, max_dy_m: float,
                 rear_apron_m: float) -> Terrain:
    dx = x_m[1] - x_m[0]
    if dx > 1 / (2 * spec.n_max_cpm):
        raise ValueError(f"max_dx_m gives a {dx:.4g} m grid, too coarse for n_max_cpm = {spec.n_max_cpm:g}: "
                         f"use max_dx_m below {1 / (2 * spec.n_max_cpm):.4g} m or lower n_max_cpm")
    gd = spec.gd_n0_m3 if spec.gd_n0_m3 is not None else road_class_gd(spec.road_class)
    harmonics = track_harmonics(gd, waviness=spec.waviness, n_min_cpm=spec.n_min_cpm, n_max_cpm=spec.n_max_cpm,
                                harmonic_count=spec.harmonic_count, seed=spec.seed, coherence=spec.coherence,
                                track_gauge_m=spec.track_gauge_m)
    z_left, z_right = harmonics.profiles(0.0, dx, len(x_m))
    weight = ramp_in_weight(x_m, spec.lead_in_m, spec.ramp_in_m)
    z_left, z_right = z_left * weight, z_right * weight

    y = lateral_columns(road_width_m, spec.track_gauge_m, max_dy_m)
    across = np.clip((y + spec.track_gauge_m / 2) / spec.track_gauge_m, 0.0, 1.0)   # 0 right track, 1 left
    z_grid = np.outer(z_right, 1 - across) + np.outer(z_left, across)
    apron = -np.flip(_uniform_grid(rear_apron_m, dx)[1:]) if rear_apron_m > 0 else np.empty(0)
    stations = np.concatenate([apron, x_m])
    z_grid = np.vstack([np.repeat(z_grid[:1], len(apron), axis=0), z_grid])
    surface = SurfaceGrid(stations, y, z_grid, np.full(len(stations) - 1, spec.friction_static))
    return Terrain(x_m, z_left, z_right, spec.length_m, road_width_m, spec.track_gauge_m, surface,
                   surface.mesh(), (), None, None)


def _obstacle_road(section: Section, x_m: np.ndarray, max_dx_m: float, road_width_m: float, max_dy_m: float,
                   rear_apron_m: float) -> Terrain:
    vertices, friction = section.vertices_xz_m, section.segment_friction
    if rear_apron_m > 0:
        vertices = np.vstack([[-rear_apron_m, vertices[0, 1]], vertices])
        friction = np.concatenate([friction[:1], friction])
    stations, station_z, station_friction = _subdivide(vertices, friction, max_dx_m)
    y = lateral_columns(road_width_m, None, max_dy_m)
    surface = SurfaceGrid(stations, y, np.repeat(station_z[:, None], len(y), axis=1), station_friction)
    z = section.height(x_m)
    return Terrain(x_m, z, z.copy(), float(x_m[-1]), road_width_m, None, surface, surface.mesh(),
                   section.vertical_faces(), section.obstacle, section.vertices_xz_m)


def _subdivide(vertices_xz_m: np.ndarray, segment_friction: np.ndarray, max_dx_m: float):
    """Stations along a section: every vertex, plus even steps along each segment no longer than max_dx_m
    in x. Returns station x (S,), z (S,) and interval friction (S-1,)."""
    xs, zs, friction = [vertices_xz_m[:1, 0]], [vertices_xz_m[:1, 1]], []
    for (x0, z0), (x1, z1), mu in zip(vertices_xz_m[:-1], vertices_xz_m[1:], segment_friction):
        pieces = max(1, math.ceil((x1 - x0) / max_dx_m - 1e-9))
        fraction = np.arange(1, pieces + 1) / pieces
        xs.append(np.where(fraction == 1, x1, x0 + fraction * (x1 - x0)))
        zs.append(np.where(fraction == 1, z1, z0 + fraction * (z1 - z0)))
        friction.append(np.full(pieces, mu))
    return np.concatenate(xs), np.concatenate(zs), np.concatenate(friction)
