"""Obstacle roads as exact longitudinal sections: flat ground, trench, wall, test platform, NRMM-style
trapezoid and half-round.

A section is a polyline of (x, z) vertices [m] with x non-decreasing; two consecutive vertices with
the same x are a vertical face (a wall is a true step, not a steep slope). Arcs (edge roundings,
bumps) are polylines with at most ``ARC_STEP_DEG`` per segment and no segment longer than the mesh
step. Such a road is the same across its width. Solid ground lies below the polyline.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from study.config.terrain import (FlatTerrain, HalfRoundTerrain, PlatformTerrain, TrapezoidTerrain,
                                  TrenchTerrain, WallTerrain)

ARC_STEP_DEG = 5.0
"""Largest angle of one arc segment [deg]: chord sag below 0.1 % of the radius."""


@dataclass(frozen=True)
class ObstacleInfo:
    """What the road holds: ``kind`` (the spec's ``type``), its named dimensions (``size``, units in the
    keys), ``position_m`` the spec's position (first face or foot) and ``end_m`` its last face or foot
    along x [m] (edge roundings outside the faces not included; a wall's end is its face)."""

    kind: str
    position_m: float
    end_m: float
    size: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class VerticalFace:
    """A vertical face across the road at ``x_m``, from ``z_bottom_m`` to ``z_top_m`` [m].

    ``normal_x`` is -1 when the face looks back toward the approaching vehicle (a step up) and +1 when
    it looks forward (a step down, e.g. the near face of a trench).
    """

    x_m: float
    z_bottom_m: float
    z_top_m: float
    normal_x: int


@dataclass(frozen=True)
class Section:
    """Longitudinal section of a road that is the same across its width.

    ``vertices_xz_m`` (P, 2) [m], x non-decreasing from 0 to the road length; ``segment_friction``
    (P-1,) [-], the friction coefficient of each segment; ``obstacle`` describes it (None if flat).
    """

    vertices_xz_m: np.ndarray
    segment_friction: np.ndarray
    obstacle: ObstacleInfo | None

    def height(self, x_m) -> np.ndarray:
        """Surface height z [m] at ``x_m`` (any shape); on a vertical face, its top."""
        return polyline_height(self.vertices_xz_m, x_m)

    def vertical_faces(self) -> tuple[VerticalFace, ...]:
        """The vertical faces, in order along x."""
        x, z = self.vertices_xz_m.T
        return tuple(VerticalFace(float(x[i]), float(min(z[i], z[i + 1])), float(max(z[i], z[i + 1])),
                                  -1 if z[i + 1] > z[i] else 1)
                     for i in np.flatnonzero(np.diff(x) == 0))


def polyline_height(vertices_xz_m: np.ndarray, x_m) -> np.ndarray:
    """Height [m] of a polyline with non-decreasing x at ``x_m`` (any shape), clamped to its ends.

    Where the polyline has a vertical segment the larger of the two one-sided limits is returned.
    """
    xv, zv = vertices_xz_m[:, 0], vertices_xz_m[:, 1]
    x = np.clip(np.asarray(x_m, dtype=float), xv[0], xv[-1])
    last = len(xv) - 2
    from_right = np.clip(np.searchsorted(xv, x, side="right") - 1, 0, last)
    from_left = np.clip(np.searchsorted(xv, x, side="left") - 1, 0, last)
    return np.maximum(_segment_value(xv, zv, from_right, x), _segment_value(xv, zv, from_left, x))


def _segment_value(xv: np.ndarray, zv: np.ndarray, segment: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Linear interpolation on the given segments; a vertical segment yields its upper end."""
    run = xv[segment + 1] - xv[segment]
    vertical = run == 0
    fraction = np.where(vertical, 0.0, (x - xv[segment]) / np.where(vertical, 1.0, run))
    sloped = zv[segment] + fraction * (zv[segment + 1] - zv[segment])
    return np.where(vertical, np.maximum(zv[segment], zv[segment + 1]), sloped)


class _OutlineBuilder:
    """Accumulates a section polyline from x = 0, z = 0, segment by segment, each with its friction."""

    def __init__(self, max_segment_m: float):
        self._points = [(0.0, 0.0)]
        self._friction: list[float] = []
        self._max_segment_m = max_segment_m

    def line_to(self, x_m: float, z_m: float, friction: float) -> None:
        if (x_m, z_m) != self._points[-1]:
            self._points.append((x_m, z_m))
            self._friction.append(friction)

    def arc_to(self, end_xz_m: tuple[float, float], centre_xz_m: tuple[float, float], friction: float) -> None:
        """Clockwise arc (convex side up when walking along +x) about ``centre_xz_m`` from the current
        point to ``end_xz_m``, which is reached exactly."""
        (x0, z0), (x1, z1), (xc, zc) = self._points[-1], end_xz_m, centre_xz_m
        radius = math.hypot(x0 - xc, z0 - zc)
        start = math.atan2(z0 - zc, x0 - xc)
        sweep = -((start - math.atan2(z1 - zc, x1 - xc)) % (2 * math.pi))
        steps = max(math.ceil(abs(sweep) / math.radians(ARC_STEP_DEG)),
                    math.ceil(abs(sweep) * radius / self._max_segment_m))
        for angle in start + sweep * np.arange(1, steps) / steps:
            self.line_to(xc + radius * math.cos(angle), zc + radius * math.sin(angle), friction)
        self.line_to(x1, z1, friction)

    def section(self, obstacle: ObstacleInfo | None) -> Section:
        return Section(np.array(self._points, dtype=float), np.array(self._friction, dtype=float), obstacle)


def obstacle_section(spec, max_segment_m: float) -> Section:
    """The exact section of a flat or obstacle road ``spec``; arc segments at most ``max_segment_m`` long."""
    builders = {FlatTerrain: _flat, TrenchTerrain: _trench, WallTerrain: _wall, PlatformTerrain: _platform,
                TrapezoidTerrain: _trapezoid, HalfRoundTerrain: _half_round}
    if type(spec) not in builders:
        raise TypeError(f"no obstacle section for a {type(spec).__name__}")
    return builders[type(spec)](spec, _OutlineBuilder(max_segment_m))


def _obstacle_friction(spec) -> float:
    return spec.friction_static if spec.obstacle_friction_static is None else spec.obstacle_friction_static


def _flat(spec: FlatTerrain, outline: _OutlineBuilder) -> Section:
    outline.line_to(spec.length_m, 0.0, spec.friction_static)
    return outline.section(None)


def _trench(spec: TrenchTerrain, outline: _OutlineBuilder) -> Section:
    ground, inside = spec.friction_static, _obstacle_friction(spec)
    near, far, depth, radius = spec.position_m, spec.position_m + spec.width_m, spec.depth_m, spec.edge_radius_m
    outline.line_to(near - radius, 0.0, ground)
    if radius > 0:
        outline.arc_to((near, -radius), (near - radius, -radius), inside)
    outline.line_to(near, -depth, inside)
    outline.line_to(far, -depth, inside)
    outline.line_to(far, -radius, inside)
    if radius > 0:
        outline.arc_to((far + radius, 0.0), (far + radius, -radius), inside)
    outline.line_to(spec.length_m, 0.0, ground)
    size = {"width_m": spec.width_m, "depth_m": depth, "edge_radius_m": radius}
    return outline.section(ObstacleInfo("trench", near, far, size))


def _wall(spec: WallTerrain, outline: _OutlineBuilder) -> Section:
    block = _obstacle_friction(spec)
    face, height, radius = spec.position_m, spec.height_m, spec.edge_radius_m
    outline.line_to(face, 0.0, spec.friction_static)
    outline.line_to(face, height - radius, block)
    if radius > 0:
        outline.arc_to((face + radius, height), (face + radius, height - radius), block)
    outline.line_to(spec.length_m, height, block)
    size = {"height_m": height, "edge_radius_m": radius}
    return outline.section(ObstacleInfo("wall", face, face, size))


def _platform(spec: PlatformTerrain, outline: _OutlineBuilder) -> Section:
    half_base, height = spec.bump_length_m / 2, spec.bump_height_m
    radius = (height ** 2 + half_base ** 2) / (2 * height)
    for index in range(spec.count):
        foot = spec.position_m + index * spec.spacing_m
        outline.line_to(foot, 0.0, spec.friction_static)
        outline.arc_to((foot + spec.bump_length_m, 0.0), (foot + half_base, height - radius),
                       _obstacle_friction(spec))
    outline.line_to(spec.length_m, 0.0, spec.friction_static)
    end = spec.position_m + (spec.count - 1) * spec.spacing_m + spec.bump_length_m
    size = {"bump_height_m": height, "bump_length_m": spec.bump_length_m, "spacing_m": spec.spacing_m,
            "count": float(spec.count)}
    return outline.section(ObstacleInfo("platform", spec.position_m, end, size))


def _trapezoid(spec: TrapezoidTerrain, outline: _OutlineBuilder) -> Section:
    approach_run, departure_run = spec.face_runs_m()
    foot, end, height, block = spec.position_m, spec.position_m + spec.base_width_m, spec.height_m, \
        _obstacle_friction(spec)
    outline.line_to(foot, 0.0, spec.friction_static)
    outline.line_to(foot + approach_run, height, block)
    outline.line_to(end - departure_run, height, block)
    outline.line_to(end, 0.0, block)
    outline.line_to(spec.length_m, 0.0, spec.friction_static)
    size = {"height_m": height, "base_width_m": spec.base_width_m,
            "top_width_m": spec.base_width_m - approach_run - departure_run}
    return outline.section(ObstacleInfo("trapezoid", foot, end, size))


def _half_round(spec: HalfRoundTerrain, outline: _OutlineBuilder) -> Section:
    radius = spec.height_m
    outline.line_to(spec.position_m, 0.0, spec.friction_static)
    outline.arc_to((spec.position_m + 2 * radius, 0.0), (spec.position_m + radius, 0.0), _obstacle_friction(spec))
    outline.line_to(spec.length_m, 0.0, spec.friction_static)
    return outline.section(ObstacleInfo("half_round", spec.position_m, spec.position_m + 2 * radius,
                                        {"height_m": radius}))
