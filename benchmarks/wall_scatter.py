"""The wall study's scatter, and what it lets any design reach at the adaptive and the grid budget.

Usage: python benchmarks/wall_scatter.py [--seeds 200] [--append]

1. The scatter of Table 10 (y5 of the full model's 6 x 8 wall grid, benchmarks/RESULTS.md,
   2026-12-15) in log space, three ways: the residual sd of a full quadratic in (height, speed)
   fitted to ln y5 by least squares (48 cells, 6 coefficients); the fitted noise of
   :func:`study.design.adaptive.threshold_model` on the 48 cells (a Gaussian process of ln y5); the second
   differences of ln y5 along speed and along height (``(a - 2b + c) / sqrt(6)`` has the sd of one
   cell's scatter where the trend is locally linear). The test function's scatter,
   ``adaptive_test_functions.WALL_LOG_SCATTER``, is their common value.
2. A lower bound on a threshold's error: n runs with log scatter sigma tell the log-median at one
   point at best to ``sigma / sqrt(n)`` (all n runs there, the trend's shape known: the variance of
   a mean of n, and the Cramer-Rao bound of any unbiased estimate of a model with an unknown
   level), and the threshold moves by ``delta ln y / (d ln y / dv)`` along speed. Per height the
   bound's 1-sigma error in % of the speed range and the largest fraction of seeds within 5 % it
   allows, for 16 and 48 runs.
3. The best case of a real design: the wall's own 5-parameter trend form (which no study knows)
   fitted by least squares to 16 runs placed about the true threshold curve (8 heights, at the
   speeds where ln y is 0.4 below and above ln 25) and to the 6 x 8 grid, over ``--seeds`` noise
   seeds: per height the fraction within 5 %, and the fraction of seeds with every height within 5 %.

It also prints the thresholds :func:`study.design.adaptive.threshold_model` gives on Table 10 itself.
"""
from __future__ import annotations

import argparse
import itertools
import math
import os
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares
from scipy.stats import norm

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "benchmarks"))

import adaptive_test_functions as tf  # noqa: E402
from study.design.adaptive import threshold_model  # noqa: E402

#: Table 10: y5 [m/s^2] of the wall grid at model 0.4.0, heights x speeds.
TABLE10_HEIGHTS_M = [0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
TABLE10_SPEEDS_KMH = [3.6, 7.2, 10.8, 14.4, 18.0, 21.6, 25.2, 28.8]
TABLE10_Y5_MPS2 = [
    [4.1, 7.9, 11.3, 14.8, 17.3, 14.7, 16.0, 28.3],
    [13.1, 20.5, 25.6, 37.4, 31.7, 32.1, 29.7, 76.3],
    [16.6, 30.1, 24.8, 25.1, 52.3, 63.2, 132.2, 98.8],
    [10.4, 19.0, 20.3, 46.7, 52.7, 117.7, 122.6, 87.0],
    [13.0, 25.5, 32.1, 39.8, 103.5, 137.1, 166.0, 160.5],
    [11.7, 21.9, 66.1, 29.8, 57.7, 136.4, 163.2, 181.2],
]
#: The oracle design's distance from the threshold curve, in ln y on each side.
ORACLE_OFFSET = 0.4
ORACLE_HEIGHTS = 8
TOLERANCE_PCT = 5.0


def table10_points_and_log_values() -> tuple[list[dict], np.ndarray]:
    points = [{"height_m": h, "speed_kmh": v} for h, v in itertools.product(TABLE10_HEIGHTS_M, TABLE10_SPEEDS_KMH)]
    return points, np.log(np.array(TABLE10_Y5_MPS2, dtype=float).ravel())


def quadratic_residual_sd() -> tuple[float, int]:
    """Residual sd of ln y5 about a least-squares quadratic in (height, speed) and its degrees of freedom."""
    points, log_y = table10_points_and_log_values()
    h = np.array([p["height_m"] for p in points])
    v = np.array([p["speed_kmh"] for p in points])
    basis = np.column_stack([np.ones_like(h), h, v, h * v, h ** 2, v ** 2])
    coefficients = np.linalg.lstsq(basis, log_y, rcond=None)[0]
    residual = log_y - basis @ coefficients
    dof = len(log_y) - basis.shape[1]
    return float(math.sqrt(residual @ residual / dof)), dof


def gaussian_process_noise_sd() -> float:
    """The noise sd of ln y5 that :func:`study.design.adaptive.threshold_model` fits to the 48 cells."""
    points, log_y = table10_points_and_log_values()
    result = threshold_model(points, list(np.exp(log_y)), tf.WALL_VARIABLES, tf.WALL_LIMIT, "speed_kmh")
    return result.noise()["response"]["sd"]


def table10_thresholds() -> list[tuple[float, float | None, float | None, float | None]]:
    """``(height, threshold, low, high)`` [km/h] of :func:`study.design.adaptive.threshold_model` on the 48 cells."""
    points, log_y = table10_points_and_log_values()
    result = threshold_model(points, list(np.exp(log_y)), tf.WALL_VARIABLES, tf.WALL_LIMIT, "speed_kmh")
    return [(h, *(lambda t: (t.value, t.low, t.high))(result.threshold_at(height_m=h))) for h in TABLE10_HEIGHTS_M]


def second_difference_sd() -> tuple[float, float]:
    """The scatter sd from second differences of ln y5 along speed and along height."""
    log_y = np.log(np.array(TABLE10_Y5_MPS2, dtype=float))
    along_speed = log_y[:, 2:] - 2 * log_y[:, 1:-1] + log_y[:, :-2]
    along_height = log_y[2:] - 2 * log_y[1:-1] + log_y[:-2]
    return (float(np.sqrt(np.mean(along_speed ** 2) / 6)), float(np.sqrt(np.mean(along_height ** 2) / 6)))


def log_slope(height_m: float, speed_kmh: float, step_kmh: float = 1e-4) -> float:
    """d ln y / d speed of the wall trend [1/(km/h)]."""
    up, down = tf.wall_exact(height_m, speed_kmh + step_kmh), tf.wall_exact(height_m, speed_kmh - step_kmh)
    return (math.log(up) - math.log(down)) / (2 * step_kmh)


def error_bound_pct(height_m: float, runs: int) -> float:
    """The 1-sigma threshold error [% of the speed range] of ``runs`` runs all at the threshold."""
    truth = tf.wall_truth(height_m)
    lo, hi = tf.WALL_VARIABLES["speed_kmh"]
    return 100.0 * tf.WALL_LOG_SCATTER / math.sqrt(runs) / log_slope(height_m, truth) / (hi - lo)


def trend_form(parameters: np.ndarray, h: np.ndarray, v: np.ndarray) -> np.ndarray:
    """ln y of :func:`adaptive_test_functions.wall_exact`'s form with free parameters
    ``(v_inf, a, h_c, q_0, q_1)``: ``ln 25 + q(h) ln(v / (v_inf + a exp(-(h - 0.4) / h_c)))``."""
    v_inf, a, h_c, q0, q1 = parameters
    return math.log(tf.WALL_LIMIT) + (q0 + q1 * (h - 0.4) / 0.5) * np.log(v / (v_inf + a * np.exp(-(h - 0.4) / h_c)))


TREND_PARAMETERS = np.array([6.3, 19.4, 0.125, 1.0, 0.3])


def oracle_design() -> list[dict]:
    """16 runs about the true threshold curve: 8 heights, at ln y = ln 25 -+ ORACLE_OFFSET."""
    lo, hi = tf.WALL_VARIABLES["speed_kmh"]
    points = []
    for h in np.linspace(*tf.WALL_VARIABLES["height_m"], ORACLE_HEIGHTS):
        threshold, slope_exponent = tf.wall_truth(h), 1.0 + 0.3 * (h - 0.4) / 0.5
        for offset in (-ORACLE_OFFSET, ORACLE_OFFSET):
            speed = threshold * math.exp(offset / slope_exponent)
            points.append({"height_m": float(h), "speed_kmh": float(np.clip(speed, lo, hi))})
    return points


def oracle_errors_pct(points: list[dict], seeds: int) -> np.ndarray:
    """``(seeds, levels)`` errors [% of the speed range] of the trend form fitted to ``points``;
    100 where the fit never reaches the limit in the range."""
    lo, hi = tf.WALL_VARIABLES["speed_kmh"]
    h = np.array([p["height_m"] for p in points])
    v = np.array([p["speed_kmh"] for p in points])
    speeds = np.linspace(lo, hi, 2001)
    truths = np.array([tf.wall_truth(level) for level in tf.WALL_LEVELS])
    errors = np.empty((seeds, len(truths)))
    for seed in range(seeds):
        log_y = np.log(tf.wall_evaluate(seed)(points))
        fit = least_squares(lambda p: trend_form(p, h, v) - log_y, TREND_PARAMETERS,
                            bounds=([0.0, 0.0, 0.01, 0.1, -2.0], [30.0, 100.0, 2.0, 5.0, 2.0])).x
        for k, level in enumerate(tf.WALL_LEVELS):
            reached = np.flatnonzero(trend_form(fit, np.full_like(speeds, level), speeds) >= math.log(tf.WALL_LIMIT))
            errors[seed, k] = 100.0 * abs(speeds[reached[0]] - truths[k]) / (hi - lo) if reached.size else 100.0
    return errors


def report(seeds: int) -> str:
    quadratic, dof = quadratic_residual_sd()
    gp = gaussian_process_noise_sd()
    along_speed, along_height = second_difference_sd()
    lines = [f"Table 10 scatter, sd of ln y5: quadratic least squares {quadratic:.3f} ({dof} degrees of freedom), "
             f"Gaussian process of threshold_model {gp:.3f}, second differences along speed {along_speed:.3f} and "
             f"along height {along_height:.3f}; the test function uses {tf.WALL_LOG_SCATTER:.2f}.",
             "",
             "| height | truth [km/h] | d ln y / dv at it [1/(km/h)] | bound, 16 runs: 1-sigma % / largest fraction "
             "within 5 % | bound, 48 runs | oracle, 16 runs about the curve: within 5 % | oracle, 6 x 8 grid |",
             "|---|---|---|---|---|---|---|"]
    oracle16 = oracle_errors_pct(oracle_design(), seeds)
    grid48 = oracle_errors_pct(tf.grid_points(tf.WALL_VARIABLES, {"height_m": 6, "speed_kmh": 8}), seeds)
    for k, level in enumerate(tf.WALL_LEVELS):
        truth = tf.wall_truth(level)
        cells = []
        for runs in (16, 48):
            bound = error_bound_pct(level, runs)
            cells.append(f"{bound:.1f} % / {2 * norm.cdf(TOLERANCE_PCT / bound) - 1:.2f}")
        lines.append(f"| {level} m | {truth:.2f} | {log_slope(level, truth):.3f} | {cells[0]} | {cells[1]} | "
                     f"{np.mean(oracle16[:, k] <= TOLERANCE_PCT):.2f} | {np.mean(grid48[:, k] <= TOLERANCE_PCT):.2f} |")
    lines.append("")
    lines.append("threshold_model on Table 10 itself (ln y5, fitted noise), threshold [band] per height: " + "; ".join(
        f"{h} m {_kmh(t)} [{_kmh(lo)}-{_kmh(hi)}]" for h, t, lo, hi in table10_thresholds()) + " km/h.")
    lines.append("")
    lines.append(f"Oracle fits ({seeds} noise seeds), every height within 5 %: 16 runs about the curve "
                 f"{np.mean(np.all(oracle16 <= TOLERANCE_PCT, axis=1)):.2f} of the seeds, the 6 x 8 grid "
                 f"{np.mean(np.all(grid48 <= TOLERANCE_PCT, axis=1)):.2f}; levels within 5 %: "
                 f"{int(np.sum(oracle16 <= TOLERANCE_PCT))}/{oracle16.size} and "
                 f"{int(np.sum(grid48 <= TOLERANCE_PCT))}/{grid48.size}.")
    return "\n".join(lines)


def _kmh(value: float | None) -> str:
    return "none" if value is None else f"{value:.1f}"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=200, help="noise seeds of the oracle fits")
    parser.add_argument("--append", action="store_true", help="append the result to benchmarks/RESULTS.md")
    args = parser.parse_args(argv)
    text = report(args.seeds)
    text += f"\n\nload average: {os.getloadavg()[0]:.2f} (2 cores)"
    print(text)
    if args.append:
        from results_log import append_results

        append_results("wall_scatter.py", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
