"""Terrain blocks of a run scenario (``terrain:``), one model per ``type``.

Distances in metres along the road (x forward, the vehicle starts at x = 0), heights in metres,
spatial frequencies in cycles per metre (``_cpm``), Gd(n0) in m^3 (ISO 8608, n0 = 0.1 cycles/m).
"""
from __future__ import annotations

from typing import Annotated, Literal, Optional, Union

from pydantic import Field, model_validator

from study.config.base import StrictModel


class FlatTerrain(StrictModel):
    """Flat, level, rigid ground."""

    type: Literal["flat"] = "flat"
    length_m: float = Field(500.0, gt=0, description="Length of the road [m].")
    friction_static: float = Field(0.9, gt=0, description="Peak (static) shoe/ground friction coefficient [-].")


class Iso8608Terrain(StrictModel):
    """ISO 8608 random road by class (A-H, geometric mean Gd(n0)) or an explicit Gd(n0)."""

    type: Literal["iso8608"] = "iso8608"
    road_class: Optional[Literal["A", "B", "C", "D", "E", "F", "G", "H"]] = Field(
        None, description="ISO 8608 class; its geometric-mean Gd(n0) is used. Give this or gd_n0_m3.")
    gd_n0_m3: Optional[float] = Field(
        None, gt=0, description="Displacement PSD at n0 = 0.1 cycles/m [m^3]. Give this or road_class.")
    waviness: float = Field(2.0, gt=0, description="ISO 8608 waviness exponent w [-].")
    n_min_cpm: float = Field(0.011, gt=0, description="Lowest spatial frequency synthesised [cycles/m].")
    n_max_cpm: float = Field(2.83, gt=0, description="Highest spatial frequency synthesised [cycles/m].")
    seed: int = Field(1, ge=0, description="Random seed of the harmonic phases.")
    length_m: float = Field(500.0, gt=0, description="Length of the road, lead-in included [m].")
    lead_in_m: float = Field(20.0, ge=0, description="Flat lead-in before the rough part [m].")
    coherence: Literal["identical", "independent", "isotropic"] = Field(
        "isotropic", description="Left/right track coherence model.")
    track_gauge_m: float = Field(2.8, gt=0, description="Left/right profile distance used by the coherence model [m].")
    friction_static: float = Field(0.9, gt=0, description="Peak shoe/ground friction coefficient [-].")

    @model_validator(mode="after")
    def _check(self):
        if (self.road_class is None) == (self.gd_n0_m3 is None):
            raise ValueError("give exactly one of road_class or gd_n0_m3")
        if self.n_min_cpm >= self.n_max_cpm:
            raise ValueError(f"n_min_cpm ({self.n_min_cpm}) must be below n_max_cpm ({self.n_max_cpm})")
        return self


class TrenchTerrain(StrictModel):
    """A trench across the road: flat ground, a gap of ``width_m`` and ``depth_m``, flat ground."""

    type: Literal["trench"] = "trench"
    width_m: float = Field(..., gt=0, description="Trench width at the top [m].")
    depth_m: float = Field(2.0, gt=0, description="Trench depth [m].")
    edge_radius_m: float = Field(0.0, ge=0, description="Rounding radius of both edges [m].")
    position_m: float = Field(20.0, gt=0, description="Distance from the start to the near edge [m].")
    length_m: float = Field(60.0, gt=0, description="Length of the road [m].")
    friction_static: float = Field(0.9, gt=0, description="Peak shoe/ground friction coefficient [-].")


class WallTerrain(StrictModel):
    """A vertical wall (step up) across the road, flat on top."""

    type: Literal["wall"] = "wall"
    height_m: float = Field(..., gt=0, description="Wall height [m].")
    position_m: float = Field(20.0, gt=0, description="Distance from the start to the wall face [m].")
    length_m: float = Field(60.0, gt=0, description="Length of the road [m].")
    friction_static: float = Field(0.9, gt=0, description="Peak shoe/ground friction coefficient [-].")


class PlatformTerrain(StrictModel):
    """Obstacle test platform: a sequence of bumps (half-rounds) on flat ground."""

    type: Literal["platform"] = "platform"
    bump_height_m: float = Field(0.15, gt=0, description="Height of each bump [m].")
    bump_length_m: float = Field(0.6, gt=0, description="Base length of each bump [m].")
    spacing_m: float = Field(5.0, gt=0, description="Distance between bump starts [m].")
    count: int = Field(5, ge=1, description="Number of bumps.")
    position_m: float = Field(20.0, gt=0, description="Distance from the start to the first bump [m].")
    length_m: float = Field(80.0, gt=0, description="Length of the road [m].")
    friction_static: float = Field(0.9, gt=0, description="Peak shoe/ground friction coefficient [-].")


TerrainSpec = Annotated[
    Union[FlatTerrain, Iso8608Terrain, TrenchTerrain, WallTerrain, PlatformTerrain],
    Field(discriminator="type"),
]
