"""Terrain spec validation: bad values are refused with a message that says what is wrong."""
from __future__ import annotations

import pytest
from pydantic import TypeAdapter, ValidationError

from study.config.terrain import TerrainSpec
from study.terrain import check_terrain_covers

SPEC = TypeAdapter(TerrainSpec)


def _refused(data: dict, *fragments: str) -> None:
    with pytest.raises(ValidationError) as caught:
        SPEC.validate_python(data)
    text = str(caught.value)
    for fragment in fragments:
        assert fragment in text, text


def test_defaults_validate_for_every_type():
    for data in ({"type": "flat"}, {"type": "iso8608", "road_class": "C"}, {"type": "trench", "width_m": 2.5},
                 {"type": "wall", "height_m": 0.7}, {"type": "platform"},
                 {"type": "trapezoid", "height_m": 0.3, "base_width_m": 1.5}, {"type": "half_round", "height_m": 0.2}):
        assert SPEC.validate_python(data).type == data["type"]


@pytest.mark.parametrize("data, fragments", [
    ({"type": "iso8608", "road_class": "Z"}, ("road_class", "'A', 'B'")),
    ({"type": "iso8608"}, ("exactly one of road_class or gd_n0_m3",)),
    ({"type": "iso8608", "road_class": "C", "gd_n0_m3": 1e-4}, ("exactly one of road_class or gd_n0_m3",)),
    ({"type": "iso8608", "road_class": "C", "n_min_cpm": 3.0}, ("n_min_cpm (3.0) must be below n_max_cpm (2.83)",)),
    ({"type": "iso8608", "road_class": "C", "length_m": 20.0, "lead_in_m": 18.0}, ("leaves no rough road",)),
    ({"type": "iso8608", "road_class": "C", "coherence": "partial"}, ("coherence",)),
    ({"type": "trench", "width_m": -2.0}, ("width_m", "greater than 0")),
    ({"type": "trench", "width_m": 2.5, "position_m": 58.0}, ("ends at x = 60.5 m", "length_m = 60 m")),
    ({"type": "trench", "width_m": 2.5, "depth_m": 0.5, "edge_radius_m": 0.5}, ("edge_radius_m", "depth_m")),
    ({"type": "wall", "height_m": 0.5, "position_m": 70.0}, ("ends at x = 70 m",)),
    ({"type": "wall", "height_m": 0.5, "edge_radius_m": 0.6}, ("edge_radius_m", "height_m")),
    ({"type": "platform", "count": 20}, ("ends at x = 115.6 m",)),
    ({"type": "platform", "bump_height_m": 0.4, "bump_length_m": 0.6}, ("overhang",)),
    ({"type": "platform", "spacing_m": 0.5}, ("bumps would overlap",)),
    ({"type": "trapezoid", "height_m": 1.0, "base_width_m": 1.0}, ("base_width_m (1 m) is shorter",)),
    ({"type": "trapezoid", "height_m": 0.3, "base_width_m": 1.0, "approach_angle_deg": 95}, ("approach_angle_deg",)),
    ({"type": "half_round", "height_m": 0.3, "position_m": 59.5}, ("ends at x = 60.1 m",)),
    ({"type": "wall", "height_m": 0.5, "heigth_m": 0.6}, ("heigth_m", "Extra inputs are not permitted")),
    ({"type": "glacier"}, ("glacier",)),
])
def test_bad_values_are_refused_with_a_clear_message(data, fragments):
    _refused(data, *fragments)


def test_a_road_shorter_than_the_run_is_refused():
    spec = SPEC.validate_python({"type": "trench", "width_m": 2.5, "length_m": 60.0})
    check_terrain_covers(spec, 60.0)
    with pytest.raises(ValueError, match="the road is 60 m long, shorter than the run's 75 m"):
        check_terrain_covers(spec, 75.0)
