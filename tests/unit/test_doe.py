"""Designs of experiments: grid row order, LHS and random reproducibility, test points."""
from __future__ import annotations

import numpy as np
import pytest

from study.config.study_file import StudyFile
from study.design.points import MIN_TEST_DISTANCE, make_design, make_test_points, round_value, unique_points


def _study(method="grid", samples=None, seed=0, test_count=10, test_seed=3, levels=(8, 8)) -> StudyFile:
    design = {"method": method, "seed": seed}
    if samples is not None:
        design["samples"] = samples
    return StudyFile(
        name="t", base="base.yaml",
        variables=[{"name": "width_m", "path": "terrain.width_m", "min": 2.0, "max": 2.7, "levels": levels[0]},
                   {"name": "speed_kmh", "path": "speed_kmh", "min": 7.2, "max": 57.6, "levels": levels[1]}],
        design=design, test_points={"count": test_count, "seed": test_seed})


def _array(points):
    return np.array([list(p.values()) for p in points])


def test_grid_is_width_major_then_speed_like_the_trench_table():
    points = make_design(_study())
    assert len(points) == 64
    assert points[:3] == [{"width_m": 2.0, "speed_kmh": 7.2}, {"width_m": 2.0, "speed_kmh": 14.4},
                          {"width_m": 2.0, "speed_kmh": 21.6}]
    assert points[7] == {"width_m": 2.0, "speed_kmh": 57.6}
    assert points[8] == {"width_m": 2.1, "speed_kmh": 7.2}
    assert points[-1] == {"width_m": 2.7, "speed_kmh": 57.6}
    widths = [p["width_m"] for p in points]
    assert widths == sorted(widths)  # first variable slowest
    assert [list(p) for p in points[:1]] == [["width_m", "speed_kmh"]]  # study variable order


def test_grid_of_the_wall_study_is_6_by_8_with_exact_levels():
    study = StudyFile(
        name="wall", base="b.yaml",
        variables=[{"name": "height_m", "path": "terrain.height_m", "min": 0.4, "max": 0.9, "levels": 6},
                   {"name": "speed_kmh", "path": "speed_kmh", "min": 3.6, "max": 28.8, "levels": 8}],
        design={"method": "grid"})
    points = make_design(study)
    assert len(points) == 48
    assert sorted({p["height_m"] for p in points}) == [0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
    assert [p["speed_kmh"] for p in points[:8]] == [3.6, 7.2, 10.8, 14.4, 18.0, 21.6, 25.2, 28.8]


def test_lhs_is_reproducible_in_range_and_one_point_per_stratum():
    a = make_design(_study("lhs", samples=40, seed=1))
    assert a == make_design(_study("lhs", samples=40, seed=1))
    assert a != make_design(_study("lhs", samples=40, seed=2))
    x = _array(a)
    assert x.shape == (40, 2)
    lo, hi = np.array([2.0, 7.2]), np.array([2.7, 57.6])
    assert np.all(x >= lo) and np.all(x <= hi)
    strata = np.floor((x - lo) / (hi - lo) * 40).astype(int)
    for column in strata.T:
        assert sorted(column) == list(range(40))


def test_random_design_is_reproducible_and_in_range():
    a = make_design(_study("random", samples=15, seed=4))
    assert a == make_design(_study("random", samples=15, seed=4))
    assert a != make_design(_study("random", samples=15, seed=5))
    x = _array(a)
    assert np.all(x >= [2.0, 7.2]) and np.all(x <= [2.7, 57.6])


def test_values_are_rounded_to_12_significant_digits():
    assert round_value(21.599999999999998) == 21.6
    assert round_value(1.0240000000000001e-3) == 1.024e-3
    for p in make_design(_study("lhs", samples=5, seed=1)):
        for v in p.values():
            assert float(f"{v:.12g}") == v


def test_test_points_are_reproducible_in_range_and_away_from_training_points():
    for study in (_study(), _study("lhs", samples=40, seed=1)):
        training = make_design(study)
        test = make_test_points(study)
        assert len(test) == 10
        assert test == make_test_points(study, training)
        t, x = _array(test), _array(training)
        span = np.array([0.7, 50.4])
        unit_t, unit_x = (t - [2.0, 7.2]) / span, (x - [2.0, 7.2]) / span
        distances = np.linalg.norm(unit_t[:, None, :] - unit_x[None, :, :], axis=2)
        assert distances.min() >= MIN_TEST_DISTANCE
        assert len(unique_points(test)) == 10
        assert np.all(t >= [2.0, 7.2]) and np.all(t <= [2.7, 57.6])


def test_test_points_reject_candidates_near_the_training_points():
    # on a 40 x 40 grid (node spacing 0.026 in the unit cube) about half of the uniform
    # candidates fall within 0.01 of a node: they must all have been rejected
    study = _study(levels=(40, 40), test_count=20)
    test = make_test_points(study)
    grid = _array(make_design(study))
    unit = lambda a: (a - [2.0, 7.2]) / [0.7, 50.4]  # noqa: E731
    d = np.linalg.norm(unit(_array(test))[:, None, :] - unit(grid)[None, :, :], axis=2)
    assert d.min() >= MIN_TEST_DISTANCE


def test_no_test_points_and_an_impossible_request():
    assert make_test_points(_study(test_count=0)) == []
    with pytest.raises(ValueError, match="test points"):
        make_test_points(_study(levels=(100, 100), test_count=1))  # every spot is near a node


def test_duplicates_are_removed_keeping_the_first():
    points = [{"a": 1.0, "b": 2.0}, {"a": 1.0, "b": 3.0}, {"a": 1.0, "b": 2.0}]
    assert unique_points(points) == points[:2]
