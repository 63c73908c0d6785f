"""Terrain blocks of a run scenario (``terrain:``), one model per ``type``.

Distances in metres along the road (x forward, the vehicle starts at x = 0), heights in metres,
spatial frequencies in cycles per metre (``_cpm``), Gd(n0) in m^3 (ISO 8608, n0 = 0.1 cycles/m),
angles in degrees. Every obstacle's ``position_m`` is the distance from the start to where the
obstacle begins (its first face or foot); each model checks that the obstacle ends on the road.
"""
from __future__ import annotations

import math
from typing import Annotated, Literal, Optional, Union

from pydantic import Field, model_validator

from study.config.base import StrictModel

#: Longest road [m]: 120 km/h for five minutes (longer roads are a typing error, and the pavement
#: mesh grows with the length).
MAX_ROAD_M = 10_000.0
#: Largest Coulomb friction coefficient of a ground [-] (dry concrete under rubber pads: about 1).
MAX_FRICTION = 2.0
#: Largest obstacle dimension (trench width or depth, wall or bump height) [m].
MAX_OBSTACLE_M = 20.0

_OBSTACLE_FRICTION_DESCRIPTION = (
    "Peak shoe/ground friction coefficient on the obstacle's own faces [-]; default: friction_static.")


class _Road(StrictModel):
    """What every road has: the Coulomb friction of the shoes' pads on its surface."""

    friction_static: float = Field(0.9, gt=0, le=MAX_FRICTION,
                                   description="Peak (static) shoe/ground friction coefficient [-].")


class FlatTerrain(_Road):
    """Flat, level, rigid ground."""

    type: Literal["flat"] = "flat"
    length_m: float = Field(500.0, gt=0, le=MAX_ROAD_M, description="Length of the road [m].")


class Iso8608Terrain(_Road):
    """ISO 8608 random road by class (A-H, geometric mean Gd(n0)) or an explicit Gd(n0).

    The first ``lead_in_m`` are flat; the roughness then fades in over ``ramp_in_m`` (raised cosine).
    """

    type: Literal["iso8608"] = "iso8608"
    road_class: Optional[Literal["A", "B", "C", "D", "E", "F", "G", "H"]] = Field(
        None, description="ISO 8608 class; its geometric-mean Gd(n0) is used. Give this or gd_n0_m3.")
    gd_n0_m3: Optional[float] = Field(
        None, gt=0, le=1.0, description="Displacement PSD at n0 = 0.1 cycles/m [m^3]. Give this or road_class.")
    waviness: float = Field(2.0, gt=0, le=5.0, description="ISO 8608 waviness exponent w [-].")
    n_min_cpm: float = Field(0.011, gt=0, le=100.0, description="Lowest spatial frequency synthesised [cycles/m].")
    n_max_cpm: float = Field(2.83, gt=0, le=100.0, description="Highest spatial frequency synthesised [cycles/m].")
    harmonic_count: int = Field(
        2000, ge=16, le=100000,
        description="Number of harmonics, one per equal-width frequency bin of the band [-].")
    seed: int = Field(1, ge=0, description="Random seed of the harmonic phases and frequency jitter.")
    length_m: float = Field(500.0, gt=0, le=MAX_ROAD_M, description="Length of the road, lead-in included [m].")
    lead_in_m: float = Field(20.0, ge=0, le=MAX_ROAD_M, description="Flat lead-in before the rough part [m].")
    ramp_in_m: float = Field(
        5.0, ge=0, le=MAX_ROAD_M, description="Raised-cosine fade-in of the roughness after the lead-in [m].")
    coherence: Literal["identical", "independent", "isotropic"] = Field(
        "isotropic", description="Left/right track coherence model.")
    track_gauge_m: float = Field(2.8, gt=0, le=MAX_OBSTACLE_M,
                                 description="Left/right profile distance used by the coherence model [m].")

    @model_validator(mode="after")
    def _check(self):
        if (self.road_class is None) == (self.gd_n0_m3 is None):
            raise ValueError("give exactly one of road_class or gd_n0_m3")
        if self.n_min_cpm >= self.n_max_cpm:
            raise ValueError(f"n_min_cpm ({self.n_min_cpm}) must be below n_max_cpm ({self.n_max_cpm})")
        if self.lead_in_m + self.ramp_in_m >= self.length_m:
            raise ValueError(f"lead_in_m + ramp_in_m ({self.lead_in_m + self.ramp_in_m:g} m) leaves no rough "
                             f"road within length_m ({self.length_m:g} m)")
        return self


class _ObstacleRoad(_Road):
    """Flat ground with one obstacle (or one row of them); subclasses give its end ``_end_m``."""

    obstacle_friction_static: Optional[float] = Field(None, gt=0, le=MAX_FRICTION,
                                                      description=_OBSTACLE_FRICTION_DESCRIPTION)

    @model_validator(mode="after")
    def _check_on_road(self):
        end_m = self._end_m()
        if end_m >= self.length_m:
            raise ValueError(f"the {self.type} ends at x = {end_m:g} m, not before the end of the road "
                             f"(length_m = {self.length_m:g} m): move it or lengthen the road")
        return self

    def _end_m(self) -> float:
        raise NotImplementedError

    def start_m(self) -> float:
        """Where the ground first leaves the flat road before the obstacle [m]: ``position_m``."""
        return self.position_m


class TrenchTerrain(_ObstacleRoad):
    """A trench across the road: flat ground, a gap of ``width_m`` and ``depth_m``, flat ground.

    ``width_m`` is the distance between the two vertical faces; a non-zero ``edge_radius_m`` rounds
    both top edges with quarter circles that lie outside the gap, on the ground.
    """

    type: Literal["trench"] = "trench"
    width_m: float = Field(..., gt=0, le=MAX_OBSTACLE_M, description="Trench width at the top, face to face [m].")
    depth_m: float = Field(2.0, gt=0, le=MAX_OBSTACLE_M, description="Trench depth [m].")
    edge_radius_m: float = Field(0.0, ge=0, le=MAX_OBSTACLE_M, description="Rounding radius of both top edges [m].")
    position_m: float = Field(20.0, gt=0, le=MAX_ROAD_M, description="Distance from the start to the near face [m].")
    length_m: float = Field(60.0, gt=0, le=MAX_ROAD_M, description="Length of the road [m].")

    @model_validator(mode="after")
    def _check_edges(self):
        if self.edge_radius_m >= self.depth_m:
            raise ValueError(f"edge_radius_m ({self.edge_radius_m:g} m) must be below depth_m ({self.depth_m:g} m)")
        if self.edge_radius_m >= self.position_m:
            raise ValueError(f"edge_radius_m ({self.edge_radius_m:g} m) must be below position_m "
                             f"({self.position_m:g} m): the near rounding starts before the road")
        return self

    def _end_m(self) -> float:
        return self.position_m + self.width_m + self.edge_radius_m

    def start_m(self) -> float:
        """Where the near edge's rounding begins [m], ``edge_radius_m`` before the near face."""
        return self.position_m - self.edge_radius_m


class WallTerrain(_ObstacleRoad):
    """A vertical wall (step up) across the road, flat on top to the end of the road."""

    type: Literal["wall"] = "wall"
    height_m: float = Field(..., gt=0, le=MAX_OBSTACLE_M, description="Wall height [m].")
    edge_radius_m: float = Field(0.0, ge=0, le=MAX_OBSTACLE_M, description="Rounding radius of the top edge [m].")
    position_m: float = Field(20.0, gt=0, le=MAX_ROAD_M, description="Distance from the start to the wall face [m].")
    length_m: float = Field(60.0, gt=0, le=MAX_ROAD_M, description="Length of the road [m].")

    @model_validator(mode="after")
    def _check_edge(self):
        if self.edge_radius_m >= self.height_m:
            raise ValueError(f"edge_radius_m ({self.edge_radius_m:g} m) must be below height_m ({self.height_m:g} m)")
        return self

    def _end_m(self) -> float:
        return self.position_m + self.edge_radius_m


class PlatformTerrain(_ObstacleRoad):
    """Obstacle test platform: a row of bumps on flat ground.

    Each bump is a circular segment (an arc through both feet and the crest) of base length
    ``bump_length_m`` and height ``bump_height_m``; ``bump_height_m = bump_length_m / 2`` is a half-round.
    """

    type: Literal["platform"] = "platform"
    bump_height_m: float = Field(0.15, gt=0, le=MAX_OBSTACLE_M, description="Height of each bump [m].")
    bump_length_m: float = Field(0.6, gt=0, le=MAX_OBSTACLE_M, description="Base length of each bump [m].")
    spacing_m: float = Field(5.0, gt=0, le=MAX_ROAD_M, description="Distance between bump starts [m].")
    count: int = Field(5, ge=1, le=1000, description="Number of bumps.")
    position_m: float = Field(20.0, gt=0, le=MAX_ROAD_M, description="Distance from the start to the first bump [m].")
    length_m: float = Field(80.0, gt=0, le=MAX_ROAD_M, description="Length of the road [m].")

    @model_validator(mode="after")
    def _check_bumps(self):
        if self.bump_height_m > self.bump_length_m / 2:
            raise ValueError(f"bump_height_m ({self.bump_height_m:g} m) must not exceed half of bump_length_m "
                             f"({self.bump_length_m:g} m): a taller arc would overhang")
        if self.count > 1 and self.spacing_m < self.bump_length_m:
            raise ValueError(f"spacing_m ({self.spacing_m:g} m) must be at least bump_length_m "
                             f"({self.bump_length_m:g} m): bumps would overlap")
        return self

    def _end_m(self) -> float:
        return self.position_m + (self.count - 1) * self.spacing_m + self.bump_length_m


class TrapezoidTerrain(_ObstacleRoad):
    """A trapezoidal bump across the road, described as NRMM describes a positive obstacle: height,
    base width and approach angle (here the face's angle above the ground; 90 deg is vertical)."""

    type: Literal["trapezoid"] = "trapezoid"
    height_m: float = Field(..., gt=0, le=MAX_OBSTACLE_M, description="Obstacle height [m].")
    base_width_m: float = Field(..., gt=0, le=MAX_OBSTACLE_M,
                                description="Length of the obstacle's foot along the road [m].")
    approach_angle_deg: float = Field(
        45.0, gt=0, le=90, description="Angle of the approach face above the ground; 90 = vertical [deg].")
    departure_angle_deg: Optional[float] = Field(
        None, gt=0, le=90, description="Angle of the departure face above the ground [deg]; default: approach angle.")
    position_m: float = Field(20.0, gt=0, le=MAX_ROAD_M,
                              description="Distance from the start to the obstacle's foot [m].")
    length_m: float = Field(60.0, gt=0, le=MAX_ROAD_M, description="Length of the road [m].")

    def face_runs_m(self) -> tuple[float, float]:
        """Horizontal extent of the approach and of the departure face [m] (0 for a vertical face)."""
        departure = self.approach_angle_deg if self.departure_angle_deg is None else self.departure_angle_deg
        return tuple(0.0 if angle == 90 else self.height_m / math.tan(math.radians(angle))
                     for angle in (self.approach_angle_deg, departure))

    @model_validator(mode="after")
    def _check_faces(self):
        approach_run, departure_run = self.face_runs_m()
        if approach_run + departure_run > self.base_width_m:
            raise ValueError(f"base_width_m ({self.base_width_m:g} m) is shorter than the two faces need at "
                             f"these angles ({approach_run + departure_run:.4g} m)")
        return self

    def _end_m(self) -> float:
        return self.position_m + self.base_width_m


class HalfRoundTerrain(_ObstacleRoad):
    """A half-round (half cylinder, radius = height) lying across the road, the classic ride-shock obstacle."""

    type: Literal["half_round"] = "half_round"
    height_m: float = Field(..., gt=0, le=MAX_OBSTACLE_M,
                            description="Height of the half-round, equal to its radius [m].")
    position_m: float = Field(20.0, gt=0, le=MAX_ROAD_M,
                              description="Distance from the start to the obstacle's foot [m].")
    length_m: float = Field(60.0, gt=0, le=MAX_ROAD_M, description="Length of the road [m].")

    def _end_m(self) -> float:
        return self.position_m + 2 * self.height_m


TerrainSpec = Annotated[
    Union[FlatTerrain, Iso8608Terrain, TrenchTerrain, WallTerrain, PlatformTerrain, TrapezoidTerrain,
          HalfRoundTerrain],
    Field(discriminator="type"),
]
