"""The pavement surface as a grid of nodes and its triangle mesh (the paper's node and element lists,
its Tables 4 and 5).

Axes: x forward along the road, y to the left (the left track at y = +gauge/2), z up; metres.
Nodes sit on stations x_s (along the road) times columns y_c (across it). Two consecutive stations at
the same x make a vertical face. Each quad between stations s, s+1 and columns c, c+1 is split along
its diagonal (s, c)-(s+1, c+1) into two triangles, listed counter-clockwise seen from outside the
ground: normals point up on the road surface and horizontally toward the open side on vertical faces
(-x on a step up, +x on a step down). Node and triangle ids are 0-based array indices.
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class PavementMesh:
    """Triangle mesh of the ground, the arrays a GeneralContact-style consumer takes.

    ``points`` (N, 3) float [m]; ``triangles`` (M, 3) int node indices, counter-clockwise seen from
    outside; ``normals`` (M, 3) unit outward normals; ``friction`` (M,) static friction coefficient [-].
    """

    points: np.ndarray
    triangles: np.ndarray
    normals: np.ndarray
    friction: np.ndarray

    def write_csv(self, directory: str | os.PathLike) -> None:
        """Write ``nodes.csv`` (id,x_m,y_m,z_m) and ``triangles.csv`` (id,n1,n2,n3,nx,ny,nz,friction)."""
        out = Path(directory)
        out.mkdir(parents=True, exist_ok=True)
        node_ids = np.arange(len(self.points))
        np.savetxt(out / "nodes.csv", np.column_stack([node_ids, self.points]), delimiter=",",
                   header="id,x_m,y_m,z_m", comments="", fmt=["%d"] + ["%.12g"] * 3)
        triangle_ids = np.arange(len(self.triangles))
        np.savetxt(out / "triangles.csv",
                   np.column_stack([triangle_ids, self.triangles, self.normals, self.friction]),
                   delimiter=",", header="id,n1,n2,n3,nx,ny,nz,friction", comments="",
                   fmt=["%d"] * 4 + ["%.9g"] * 3 + ["%.6g"])


@dataclass(frozen=True)
class SurfaceGrid:
    """Ground heights on stations x columns; the surface is their triangulation (see the module docstring).

    ``x_m`` (S,) non-decreasing, at most two equal in a row (a vertical face); ``y_m`` (C,) increasing;
    ``z_m`` (S, C) heights [m]; ``friction`` (S-1,) friction coefficient of each station interval [-].
    """

    x_m: np.ndarray
    y_m: np.ndarray
    z_m: np.ndarray
    friction: np.ndarray

    def __post_init__(self):
        steps = np.diff(self.x_m)
        if np.any(steps < 0) or np.any((steps[:-1] == 0) & (steps[1:] == 0)):
            raise ValueError("stations must be non-decreasing with at most two at one x")
        if np.any(np.all(self.z_m[1:][steps == 0] == self.z_m[:-1][steps == 0], axis=1)):
            raise ValueError("two stations at one x must differ in height (a vertical face)")
        if np.any(np.diff(self.y_m) <= 0):
            raise ValueError("columns must be strictly increasing in y")

    def height(self, x_m, y_m) -> np.ndarray:
        """Height z [m] of the triangulated surface at (x_m, y_m) (broadcast together), clamped to the
        grid; on a vertical face, its top."""
        x, y = np.broadcast_arrays(np.asarray(x_m, dtype=float), np.asarray(y_m, dtype=float))
        x = np.clip(x, self.x_m[0], self.x_m[-1])
        y = np.clip(y, self.y_m[0], self.y_m[-1])
        column = np.clip(np.searchsorted(self.y_m, y, side="right") - 1, 0, len(self.y_m) - 2)
        v = (y - self.y_m[column]) / (self.y_m[column + 1] - self.y_m[column])
        last = len(self.x_m) - 2
        from_right = np.clip(np.searchsorted(self.x_m, x, side="right") - 1, 0, last)
        from_left = np.clip(np.searchsorted(self.x_m, x, side="left") - 1, 0, last)
        return np.maximum(self._quad_height(from_right, column, x, v),
                          self._quad_height(from_left, column, x, v))

    def _quad_height(self, station: np.ndarray, column: np.ndarray, x: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Height on the quads (station, column) at x and lateral fraction v; a vertical quad gives its top."""
        z = self.z_m
        z00, z10 = z[station, column], z[station + 1, column]
        z01, z11 = z[station, column + 1], z[station + 1, column + 1]
        run = self.x_m[station + 1] - self.x_m[station]
        vertical = run == 0
        u = np.where(vertical, 0.0, (x - self.x_m[station]) / np.where(vertical, 1.0, run))
        lower = z00 + u * (z10 - z00) + v * (z11 - z10)   # triangle (s,c) (s+1,c) (s+1,c+1): u >= v
        upper = z00 + v * (z01 - z00) + u * (z11 - z01)   # triangle (s,c) (s+1,c+1) (s,c+1): u < v
        sloped = np.where(u >= v, lower, upper)
        face_top = np.maximum(z00 + v * (z01 - z00), z10 + v * (z11 - z10))
        return np.where(vertical, face_top, sloped)

    def crop(self, x_lo_m: float, x_hi_m: float) -> "SurfaceGrid":
        """The grid's quads that touch x_lo_m <= x <= x_hi_m [m] (a contiguous run of stations); its mesh
        is the triangles of :meth:`mesh` touching that range, in the same order."""
        keep = np.flatnonzero((self.x_m[1:] >= x_lo_m) & (self.x_m[:-1] <= x_hi_m))
        if len(keep) == 0:
            raise ValueError(f"no ground between x = {x_lo_m:g} and {x_hi_m:g} m")
        first, last = int(keep[0]), int(keep[-1]) + 1
        return SurfaceGrid(self.x_m[first:last + 1], self.y_m, self.z_m[first:last + 1],
                           self.friction[first:last])

    def mesh(self) -> PavementMesh:
        """The triangle mesh: node (s, c) has index s * C + c; triangles ordered along x."""
        stations, columns = self.z_m.shape
        x = np.repeat(self.x_m, columns)
        y = np.tile(self.y_m, stations)
        points = np.column_stack([x, y, self.z_m.ravel()])
        node = np.arange(stations * columns).reshape(stations, columns)
        a, b = node[:-1, :-1], node[1:, :-1]          # (s, c), (s+1, c)
        c, d = node[1:, 1:], node[:-1, 1:]            # (s+1, c+1), (s, c+1)
        triangles = np.stack([np.stack([a, b, c], -1), np.stack([a, c, d], -1)], axis=2).reshape(-1, 3)
        edge1 = points[triangles[:, 1]] - points[triangles[:, 0]]
        edge2 = points[triangles[:, 2]] - points[triangles[:, 0]]
        normals = np.cross(edge1, edge2)
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        friction = np.repeat(self.friction, 2 * (columns - 1))
        return PavementMesh(points, triangles, normals, friction)


def flat_surface(x_min_m: float, x_max_m: float, half_width_m: float, dx_m: float = 5.0,
                 friction: float = 0.9) -> SurfaceGrid:
    """Level ground at z = 0 from ``x_min_m`` to ``x_max_m``, |y| <= ``half_width_m``, stations every
    ``dx_m`` or less [m], one friction coefficient [-]."""
    x = np.linspace(x_min_m, x_max_m, max(int(np.ceil((x_max_m - x_min_m) / dx_m)), 1) + 1)
    y = np.array([-half_width_m, half_width_m])
    return SurfaceGrid(x, y, np.zeros((len(x), 2)), np.full(len(x) - 1, friction))


def lateral_columns(road_width_m: float, track_gauge_m: float | None, max_dy_m: float) -> np.ndarray:
    """Column positions y [m] from -road_width/2 to +road_width/2: the road edges, the centre line and,
    if given, both track centre lines (y = +-gauge/2); gaps wider than ``max_dy_m`` split evenly."""
    half = road_width_m / 2
    anchors = [-half, 0.0, half]
    if track_gauge_m is not None:
        if not track_gauge_m < road_width_m:
            raise ValueError(f"road_width_m ({road_width_m:g} m) must exceed the track gauge ({track_gauge_m:g} m)")
        anchors += [-track_gauge_m / 2, track_gauge_m / 2]
    anchors = np.unique(anchors)
    pieces = [np.linspace(lo, hi, int(np.ceil((hi - lo) / max_dy_m)) + 1)[:-1]
              for lo, hi in zip(anchors[:-1], anchors[1:])]
    return np.concatenate(pieces + [anchors[-1:]])
