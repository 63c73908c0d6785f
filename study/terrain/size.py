"""What building a road would allocate, checked before it is built: the pavement mesh's nodes and,
on a random road, the terms of its harmonic synthesis.

A road of ``length_m`` meshed at ``max_dx_m`` has about ``(length_m + rear_apron_m) / max_dx_m``
stations (plus the vertices of an obstacle's section), each with one node per lateral column
(:func:`study.terrain.mesh.lateral_columns`); every node costs about 300 bytes once its two triangles,
their normals and friction are built. The synthesis of a random road multiplies two matrices of
``harmonic_count`` x sqrt(stations) complex numbers (:meth:`study.terrain.iso8608.HarmonicSeries.evaluate`).
"""
from __future__ import annotations

import math

from study.config.terrain import Iso8608Terrain
from study.terrain.mesh import lateral_columns

#: Most pavement nodes a road may have (about 600 MB with its triangles): a 10 km road 5 m wide at
#: half the reference shoe pitch has 0.75 million.
MAX_MESH_NODES = 2_000_000
#: Most terms harmonic_count x sqrt(profile samples) of a random road's synthesis (about 1 GB of
#: complex matrices): the default 2,000 harmonics on a 10 km road at 0.067 m are 0.8 million.
MAX_HARMONIC_TERMS = 20_000_000


def terrain_size_problem(spec, max_dx_m: float, road_width_m: float, *, max_dy_m: float = 2.5,
                         rear_apron_m: float = 10.0) -> str | None:
    """Why the road ``spec`` (any TerrainSpec) meshed at ``max_dx_m`` along and ``max_dy_m`` across,
    ``road_width_m`` wide [m], is too large to build, or None. The arguments are
    :func:`study.terrain.build.build_terrain`'s."""
    stations = math.ceil((spec.length_m + rear_apron_m) / max_dx_m) + 1
    gauge = spec.track_gauge_m if isinstance(spec, Iso8608Terrain) else None
    try:
        columns = len(lateral_columns(road_width_m, gauge, max_dy_m))
    except ValueError:
        return None  # a road narrower than its gauge: build_terrain says so
    nodes = stations * columns
    if nodes > MAX_MESH_NODES:
        least_dx = (spec.length_m + rear_apron_m) / (MAX_MESH_NODES // columns - 2)
        return (f"a {spec.length_m:g} m road {road_width_m:g} m wide meshed at steps of {max_dx_m:g} m has about "
                f"{nodes:,} nodes, more than the {MAX_MESH_NODES:,} a road may have: use a step of at least "
                f"{_round_up(least_dx):g} m, a shorter or a narrower road")
    if isinstance(spec, Iso8608Terrain):
        terms = spec.harmonic_count * math.ceil(math.sqrt(math.ceil(spec.length_m / max_dx_m) + 1))
        if terms > MAX_HARMONIC_TERMS:
            return (f"{spec.harmonic_count:,} harmonics on a {spec.length_m:g} m road sampled every {max_dx_m:g} m are "
                    f"{terms:,} synthesis terms (harmonics x sqrt(samples)), more than the {MAX_HARMONIC_TERMS:,} a "
                    f"road may take: use fewer harmonics, a longer step or a shorter road")
    return None


def _round_up(x: float, digits: int = 3) -> float:
    """``x`` > 0 rounded up to ``digits`` significant digits (a bound to quote that still holds)."""
    scale = 10.0 ** (math.floor(math.log10(x)) - digits + 1)
    return math.ceil(x / scale) * scale
