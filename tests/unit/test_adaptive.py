"""Adaptive threshold designs (study.design.adaptive) on test functions with known threshold curves.

The test functions are those of benchmarks/adaptive_test_functions.py (which also compares with
grid + Kriging): a trench-like shock peak that rises then falls with speed, with 3 % seeded
scatter, and four road ride indices with their own limits and 2 % scatter. The accuracy asked is
the issue's: with a third of the paper's runs, every threshold within 5 % of the speed range of the
truth, None where the truth has none. No test level lies near a tangency of the response with its
limit (every level peaks at most 0.85 or at least 1.12 times the limit over the speed range): there
the threshold is ill-conditioned for any design (benchmarks/RESULTS.md).
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import adaptive_test_functions as tf  # noqa: E402

from study.design.adaptive import threshold_design  # noqa: E402
from study.design.adaptive_candidates import MIN_DISTANCE  # noqa: E402
from study.design.adaptive_model import BEYOND_LIMIT  # noqa: E402

#: The issue's accuracy: 5 % of the speed range.
TOLERANCE_PCT = 5.0


def _assert_thresholds(estimates, truths, speed_range):
    span = speed_range[1] - speed_range[0]
    for estimate, truth in zip(estimates, truths):
        if truth is None:
            assert estimate is None, (estimates, truths)
        else:
            assert estimate is not None, (estimates, truths)
            assert abs(estimate - truth) <= TOLERANCE_PCT / 100 * span, (estimates, truths)


@pytest.mark.parametrize("seed", [0, 1])
def test_trench_thresholds_with_a_third_of_the_grid(seed):
    result = threshold_design(tf.trench_evaluate(seed), tf.TRENCH_VARIABLES, tf.TRENCH_LIMIT, "speed_kmh",
                              budget=21, batch=2, seed=seed)
    assert len(result.points) == len(result.values) == 21
    assert result.batches[:10] == [0] * 10 and result.batches[10:12] == [1, 1] and max(result.batches) == 6
    estimates = [result.threshold(width_m=w) for w in tf.TRENCH_LEVELS]
    truths = [tf.trench_truth(w) for w in tf.TRENCH_LEVELS]
    assert truths[:3] == [None] * 3 and truths[-1] == 7.2  # never reached; already at the lowest speed
    _assert_thresholds(estimates, truths, tf.TRENCH_VARIABLES["speed_kmh"])
    assert estimates[-1] == 7.2
    low, high = result.band(width_m=2.4)
    assert low <= estimates[4] <= high


@pytest.mark.parametrize("seed", [0, 1])
def test_road_ride_limited_speed_of_four_indices_with_14_runs(seed):
    result = threshold_design(tf.road_evaluate(seed), tf.ROAD_VARIABLES, tf.ROAD_LIMITS, "speed_kmh",
                              budget=14, batch=2, seed=seed)
    assert len(result.points) == 14 or (len(result.points) < 14 and result.stop_reason == "tolerance")
    estimates = [result.threshold(gd_n0_m3=g) for g in tf.ROAD_LEVELS]
    truths = [tf.road_truth(g) for g in tf.ROAD_LEVELS]
    assert truths[:2] == [None, None]
    _assert_thresholds(estimates, truths, tf.ROAD_VARIABLES["speed_kmh"])
    # the lowest threshold wins: travel on the roughest road, driver comfort on a middle one
    assert result.threshold_at(gd_n0_m3=tf.ROAD_LEVELS[-1]).response == "y3_travel_rms_m"
    assert result.threshold_at(gd_n0_m3=tf.ROAD_LEVELS[3]).response == "y1_driver_av_mps2"


def test_the_same_seed_and_values_give_the_same_points_and_another_seed_others():
    def run(seed):
        return threshold_design(tf.trench_evaluate(0), tf.TRENCH_VARIABLES, tf.TRENCH_LIMIT, "speed_kmh",
                                budget=14, batch=2, seed=seed)
    first, again, other = run(3), run(3), run(4)
    assert first.points == again.points and first.values == again.values
    assert first.points != other.points


def test_an_interrupted_design_replayed_through_a_cache_proposes_the_same_points():
    cache: dict[tuple, float] = {}
    computed: list[dict] = []
    exact = tf.trench_evaluate(0)

    def cached(calls_allowed):
        calls = {"n": 0}

        def evaluate(points):
            if calls["n"] == calls_allowed:
                raise KeyboardInterrupt
            calls["n"] += 1
            out = []
            for p in points:
                key = tuple(sorted(p.items()))
                if key not in cache:
                    cache[key] = exact([p])[0]
                    computed.append(p)
                out.append(cache[key])
            return out
        return evaluate

    args = (tf.TRENCH_VARIABLES, tf.TRENCH_LIMIT, "speed_kmh")
    with pytest.raises(KeyboardInterrupt):
        threshold_design(cached(3), *args, budget=21, batch=2, seed=0)  # initial design + 2 batches
    assert len(computed) == 14
    resumed = threshold_design(cached(None), *args, budget=21, batch=2, seed=0)
    assert len(computed) == 21  # the 14 finished points were not evaluated again
    straight = threshold_design(exact, *args, budget=21, batch=2, seed=0)
    assert resumed.points == straight.points == computed


def test_failed_and_beyond_the_limit_points_are_information_not_a_crash():
    exact = tf.trench_evaluate(0)
    calls = []

    def evaluate(points):
        calls.append(points)
        out = []
        for p in points:
            if p["width_m"] >= 2.6 and p["speed_kmh"] <= 20.0:
                out.append(BEYOND_LIMIT)  # not passed: hull stuck in the trench
            elif 2.1 <= p["width_m"] <= 2.2 and p["speed_kmh"] >= 40.0:
                out.append(None)  # the solver failed
            else:
                out.append(exact([p])[0])
        return out

    result = threshold_design(evaluate, tf.TRENCH_VARIABLES, tf.TRENCH_LIMIT, "speed_kmh", budget=21, batch=2, seed=0)
    assert len(result.points) == 21 and any(v is None for v in result.values)
    assert any(v == math.inf for v in result.values)
    unit = np.array([[(p["width_m"] - 2.0) / 0.7, (p["speed_kmh"] - 7.2) / 50.4] for p in result.points])
    distances = np.linalg.norm(unit[:, None] - unit[None, :], axis=2) + np.eye(len(unit))
    assert distances.min() >= MIN_DISTANCE - 1e-9  # no point, failed ones included, proposed twice
    estimates = [result.threshold(width_m=w) for w in tf.TRENCH_LEVELS]
    assert estimates[:3] == [None] * 3
    assert estimates[-2:] == [7.2, 7.2]  # not passed at the lowest speed: beyond the limit there


def test_a_design_whose_runs_all_fail_ends_without_a_model():
    result = threshold_design(lambda points: [None] * len(points), tf.TRENCH_VARIABLES, 25.0, "speed_kmh",
                              budget=8, batch=2, initial=4, seed=0)
    assert len(result.points) == 8 and result.models == {}
    assert result.threshold_at(width_m=2.3).status == "no_model"


def test_the_band_stops_the_design_before_the_budget_on_a_smooth_response():
    # y = speed + 20 * width: the threshold 60 is at speed 60 - 20 w (20 km/h at 2.0 m, 6 at 2.7 m)
    variables = {"width_m": (2.0, 2.7), "speed_kmh": (7.2, 57.6)}
    result = threshold_design(lambda pts: [p["speed_kmh"] + 20.0 * p["width_m"] for p in pts], variables, 60.0,
                              "speed_kmh", budget=40, batch=2, seed=0, tolerance=0.05)
    assert result.stop_reason == "tolerance" and len(result.points) < 40
    assert result.history[-1]["widest_band"] <= 0.05 * 50.4
    assert result.threshold(width_m=2.0) == pytest.approx(20.0, abs=0.05 * 50.4)
    assert result.threshold(width_m=2.7) == 7.2  # 6 km/h: already reached at the lowest speed


def test_three_variables():
    # the road problem with a third variable: a seat-suspension factor scaling every index by 0.8..1.2
    variables = dict(tf.ROAD_VARIABLES, seat_factor=(0.8, 1.2))
    road = tf.road_evaluate(0)

    def evaluate(points):
        values = road([{k: p[k] for k in tf.ROAD_VARIABLES} for p in points])
        return [{name: v * p["seat_factor"] for name, v in value.items()} for value, p in zip(values, points)]

    result = threshold_design(evaluate, variables, tf.ROAD_LIMITS, "speed_kmh", budget=30, batch=3, seed=0)
    assert len(result.points) <= 30 and len(result.points[0]) == 3
    for gd in (tf.ROAD_LEVELS[1], tf.ROAD_LEVELS[3], tf.ROAD_LEVELS[5]):
        for factor in (0.8, 1.0, 1.2):
            truths = [tf.exact_threshold(lambda v, n=n, g=gd, f=factor: f * tf.road_exact(v, g)[n],
                                         tf.ROAD_VARIABLES["speed_kmh"], lim) for n, lim in tf.ROAD_LIMITS.items()]
            truth = min((t for t in truths if t is not None), default=None)
            _assert_thresholds([result.threshold(gd_n0_m3=gd, seat_factor=factor)], [truth],
                               tf.ROAD_VARIABLES["speed_kmh"])


@pytest.mark.parametrize("kwargs, message", [
    ({"along": "depth_m"}, "along='depth_m' is not one of the variables"),
    ({"budget": 3, "initial": 5}, "budget \\(3\\) must be at least the initial design"),
    ({"batch": 0}, "batch must be at least 1"),
    ({"limit": float("nan")}, "limit must be a finite number"),
    ({"variables": {"speed_kmh": (7.2, 57.6)}}, "at least two variables"),
    ({"variables": {"width_m": (2.7, 2.0), "speed_kmh": (7.2, 57.6)}}, "min \\(2.7\\) must be below max"),
])
def test_bad_arguments_are_value_errors(kwargs, message):
    args = dict(evaluate=tf.trench_evaluate(0), variables=tf.TRENCH_VARIABLES, limit=25.0, along="speed_kmh",
                budget=21)
    with pytest.raises(ValueError, match=message):
        threshold_design(**dict(args, **kwargs))


def test_an_evaluate_returning_the_wrong_values_is_a_value_error():
    with pytest.raises(ValueError, match="returned 1 values for 10 points"):
        threshold_design(lambda pts: [1.0], tf.TRENCH_VARIABLES, 25.0, "speed_kmh", budget=21)
    with pytest.raises(ValueError, match="expected a number or None"):
        threshold_design(lambda pts: ["fast"] * len(pts), tf.TRENCH_VARIABLES, 25.0, "speed_kmh", budget=21)


def test_threshold_needs_exactly_the_other_variables_within_their_range():
    result = threshold_design(tf.trench_evaluate(0), tf.TRENCH_VARIABLES, 25.0, "speed_kmh", budget=10, seed=0)
    with pytest.raises(ValueError, match="missing \\['width_m'\\]"):
        result.threshold()
    with pytest.raises(ValueError, match="outside its range"):
        result.threshold(width_m=3.0)
    curve = result.curve(count=8)
    assert len(curve["width_m"]) == len(curve["threshold"]) == 8
