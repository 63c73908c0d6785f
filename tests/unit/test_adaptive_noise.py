"""Scatter in adaptive threshold designs (study.design.adaptive): the fitted noise, the log model, the
thresholds of the median on the wall-like test function of benchmarks/adaptive_test_functions.py
(Table 10's trend with its log-normal scatter, sd 0.30 of ln y5).
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import adaptive_test_functions as tf  # noqa: E402

from study.design.adaptive import threshold_design, threshold_model  # noqa: E402

VARIABLES = {"width_m": (0.0, 1.0), "speed_kmh": (10.0, 50.0)}
#: Points of the synthetic noise checks: a 12 x 12 grid.
GRID = tf.grid_points(VARIABLES, {"width_m": 12, "speed_kmh": 12})
#: The maximum-likelihood sd of n residuals about a fit with p effective parameters has a relative
#: sd of about 1 / sqrt(2 (n - p)): 0.062 for n = 144, p <= 14 (a smooth 2-D trend), and a bias of
#: about sqrt((n - p) / n) - 1 = -5 %. Three sd and the bias: 0.25.
NOISE_RELATIVE_TOLERANCE = 0.25


def _trend(p: dict) -> float:
    """A smooth trend reaching 25 at ``20 + 10 width`` km/h: ``25 exp(0.08 (v - 20 - 10 w))``."""
    return 25.0 * math.exp(0.08 * (p["speed_kmh"] - 20.0 - 10.0 * p["width_m"]))


@pytest.mark.parametrize("log_sd", [0.05, 0.3])
def test_the_fitted_log_scatter_of_a_log_normal_response_is_its_sd(log_sd):
    values = [_trend(p) * math.exp(log_sd * (tf.scatter(p, 0, 1.0) - 1.0)) for p in GRID]
    result = threshold_model(GRID, values, VARIABLES, 25.0, "speed_kmh")
    noise = result.noise()["response"]
    assert noise["log"] is True
    assert noise["sd"] == pytest.approx(log_sd, rel=NOISE_RELATIVE_TOLERANCE)
    # the threshold of the median: 144 runs place it to about sd / (0.08 sqrt(n_near)), a fraction of a km/h
    for width in (0.0, 0.5, 1.0):
        assert result.threshold(width_m=width) == pytest.approx(20.0 + 10.0 * width, abs=0.05 * 40.0)


def test_a_response_with_values_at_or_below_zero_is_modelled_on_its_own_scale():
    # a margin-like response, y = trend - 25 + 2 z: additive scatter of sd 2 in the response's unit
    values = [_trend(p) - 25.0 + 2.0 * (tf.scatter(p, 0, 1.0) - 1.0) for p in GRID]
    result = threshold_model(GRID, values, VARIABLES, 0.0, "speed_kmh")
    noise = result.noise()["response"]
    assert noise["log"] is False
    assert noise["sd"] == pytest.approx(2.0, rel=NOISE_RELATIVE_TOLERANCE)


def test_threshold_model_on_a_designs_points_gives_the_designs_thresholds():
    design = threshold_design(tf.wall_evaluate(0), tf.WALL_VARIABLES, tf.WALL_LIMIT, "speed_kmh",
                              budget=12, batch=2, initial=8, seed=0)
    again = threshold_model(design.points, design.values, tf.WALL_VARIABLES, tf.WALL_LIMIT, "speed_kmh", seed=0)
    for height in tf.WALL_LEVELS:
        assert again.threshold_at(height_m=height) == design.threshold_at(height_m=height)


def test_wall_thresholds_with_the_wall_studys_16_runs_are_within_what_the_scatter_allows():
    """The wall study's design (16 runs: 8 initial, batches of 2, seed 0) on the wall-like function.

    What 16 runs can promise at this scatter: all 16 at one height would place its threshold to
    ``wall_scatter.error_bound_pct(h, 16)`` (1 sd: 7.6 % of the speed range at 0.4 m down to 1.5 %
    at 0.9 m); shared evenly by the six heights, each has sqrt(6) times that. The tolerance is two
    of those sd, 37 % at 0.4 m down to 7.5 % at 0.9 m: the 5 % of the issue is beyond any design at
    0.4-0.6 m (benchmarks/RESULTS.md, 2026-12-17)."""
    import wall_scatter

    result = threshold_design(tf.wall_evaluate(0), tf.WALL_VARIABLES, tf.WALL_LIMIT, "speed_kmh",
                              budget=16, batch=2, initial=8, seed=0)
    assert len(result.points) == 16 and result.stop_reason == "budget"
    span = tf.WALL_VARIABLES["speed_kmh"][1] - tf.WALL_VARIABLES["speed_kmh"][0]
    for height in tf.WALL_LEVELS:
        estimate, truth = result.threshold(height_m=height), tf.wall_truth(height)
        tolerance_pct = 2.0 * math.sqrt(len(tf.WALL_LEVELS)) * wall_scatter.error_bound_pct(height, 16)
        assert estimate is not None, height
        assert 100.0 * abs(estimate - truth) / span <= tolerance_pct, (height, estimate, truth)
    # the scatter is found: 16 values, 11 residual degrees of freedom or so, relative sd 0.2 of the estimate
    assert 0.5 * tf.WALL_LOG_SCATTER <= result.noise()["response"]["sd"] <= 1.5 * tf.WALL_LOG_SCATTER
