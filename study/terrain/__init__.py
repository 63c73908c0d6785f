"""Roads and obstacles: ISO 8608 random profiles, obstacle sections, the pavement mesh.

``build_terrain(spec, max_dx_m, road_width_m) -> Terrain`` is the entry point; no Exudyn here, the
vehicle builder consumes plain numpy arrays.
"""
from study.terrain.build import Terrain, build_terrain, check_terrain_covers
from study.terrain.iso8608 import classify_gd, road_class_gd
from study.terrain.mesh import PavementMesh
from study.terrain.obstacles import ObstacleInfo, VerticalFace

__all__ = ["Terrain", "build_terrain", "check_terrain_covers", "classify_gd", "road_class_gd", "PavementMesh",
           "ObstacleInfo", "VerticalFace"]
