"""Adaptive threshold designs against grid + Kriging on test functions with known threshold curves.

Usage: python benchmarks/adaptive_test_functions.py [--seeds 10] [--problems trench,road,wall] [--append]

Three test problems shaped like the paper's studies, each with its exact threshold curve:

- **trench**: ``y5(width_m, speed_kmh)``, width 2.0-2.7 m x speed 7.2-57.6 km/h, limit 25 m/s^2.
  The shock peak rises then falls with speed (a peak ``A(w)`` at ``v_p(w)``: 15 m/s^2 at 122 km/h,
  beyond the range, on the narrowest trench; 45 m/s^2 at 22 km/h on the widest), times ``1 + 0.03 z``
  with ``z`` standard normal, seeded by the point and the noise seed (3 % run-to-run scatter, the
  same value every time the same point is run). Narrow trenches never reach the limit (None); the
  widest reach it at the lowest speed (the lower bound).
- **road**: y1..y4(speed_kmh, gd_n0_m3), speed 10-60 km/h x Gd(n0) 6.4e-5-1.024e-3 m^3, the paper's
  limits (1.0, 0.69, 0.12, 0.75), each a power law in speed and roughness, with 2 % scatter; the
  smoothest roads never reach a limit, the roughest are limited by the travel y3, the middle ones
  by y1.
- **wall**: ``y5(height_m, speed_kmh)``, height 0.4-0.9 m x speed 3.6-28.8 km/h, limit 25 m/s^2,
  the trend of the full model's Table 10 (:func:`wall_exact`: rising with speed and height, the
  limit reached at 25.7 km/h on the 0.4 m wall down to 6.66 km/h on the 0.9 m one) times the
  log-normal ``exp(0.30 z)``: Table 10's cell-to-cell scatter (:data:`WALL_LOG_SCATTER`; 95 % of
  values within a factor 1.8 of the trend). The truth is the threshold of the trend, which is the
  median response. Levels: the study's six heights.

Every level peaks at most 0.85 or at least 1.12 times its limit over the speed range: near a
tangency of response and limit the threshold is ill-conditioned whatever the design. The wall's
0.4 m level peaks at 1.12 times the limit (Table 10: 28.3 m/s^2 at 28.8 km/h), which its 30 %
scatter makes about a tangency: ``benchmarks/wall_scatter.py`` gives what any design can reach there.

Methods, per problem and noise seed:

- ``adaptive``: :func:`study.design.adaptive.threshold_design` with a third of the paper's runs (21 of the
  trench's 64, 14 of the road's 40, 16 of the wall's 48 with the wall study's initial 8), batches of 2;
- ``grid+kriging full``: the paper's design (8 x 8 and 6 x 8 grids; 40-point Latin hypercube) and the
  project's Kriging (:class:`study.surrogates.kriging.Kriging`) with the thresholds of
  :mod:`study.surrogates.thresholds`;
- ``grid+kriging same``: a grid of the adaptive budget (trench 3 x 7; wall 4 x 4);
- ``lhs+kriging same``: a Latin hypercube of the adaptive budget with the same Kriging;
- wall only, ``grid+adaptive model full`` and ``lhs+adaptive model same budget``: the adaptive
  design's own model (:func:`study.design.adaptive.threshold_model`: ``ln y``, fitted noise) on the 6 x 8
  grid and on a 16-point Latin hypercube: the design's share of the result apart from the model's.

Error: per level (the trench's 8 widths, the road's 6 roughness values, the wall's 6 heights) the
threshold's distance from the truth in % of the speed range; a level where exactly one of truth and
estimate is None counts as a miss. Prints per method the worst and the mean error over levels and
seeds, the levels within 5 % in all and per level, the misses, the evaluations used, and for the
methods with a band (``threshold_design``'s mean +- 2 posterior std of the mean) the fraction of
levels whose band contains the truth.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import time
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

import numpy as np
from scipy.optimize import brentq

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from study.design.adaptive import threshold_design, threshold_model  # noqa: E402

TRENCH_VARIABLES = {"width_m": (2.0, 2.7), "speed_kmh": (7.2, 57.6)}
TRENCH_LIMIT = 25.0
TRENCH_LEVELS = [round(2.0 + 0.1 * i, 10) for i in range(8)]
TRENCH_SCATTER = 0.03

ROAD_VARIABLES = {"speed_kmh": (10.0, 60.0), "gd_n0_m3": (6.4e-5, 1.024e-3)}
ROAD_LIMITS = {"y1_driver_av_mps2": 1.0, "y2_driver_awz_mps2": 0.69, "y3_travel_rms_m": 0.12,
               "y4_gunner_av_mps2": 0.75}
ROAD_LEVELS = list(np.linspace(6.4e-5, 1.024e-3, 6))
ROAD_SCATTER = 0.02
#: (amplitude, roughness exponent, speed exponent) of each road response: a * s**p * (v / 60)**q
#: with s = sqrt(Gd / 1.024e-3)
ROAD_LAWS = {"y1_driver_av_mps2": (1.7, 1.0, 0.8), "y2_driver_awz_mps2": (0.9, 1.0, 1.0),
             "y3_travel_rms_m": (0.18, 2.0, 0.5), "y4_gunner_av_mps2": (1.1, 1.0, 0.9)}

WALL_VARIABLES = {"height_m": (0.4, 0.9), "speed_kmh": (3.6, 28.8)}
WALL_LIMIT = 25.0
WALL_LEVELS = [round(0.4 + 0.1 * i, 10) for i in range(6)]
#: Standard deviation of the natural log of the wall's multiplicative scatter [-]: Table 10's
#: residual in log space about a full quadratic in (height, speed) fitted by least squares (0.31,
#: 42 degrees of freedom; chi-square 95 % interval 0.26-0.39), the fitted nugget of a Gaussian
#: process on log y5 (0.28-0.30) and the second differences of log y5 along speed and height
#: (0.26-0.29) agree on 0.3 (benchmarks/RESULTS.md, 2026-12-17).
WALL_LOG_SCATTER = 0.30

#: Adaptive budgets: a third of the paper's runs.
TRENCH_BUDGET = 21
ROAD_BUDGET = 14
WALL_BUDGET = 16
#: The wall study's initial design (scenarios/paper/wall_adaptive.yaml).
WALL_INITIAL = 8
BATCH = 2


def scatter(point: dict, seed: int, relative: float) -> float:
    """``1 + relative * z``, z standard normal, the same for the same point and seed."""
    text = repr(sorted((k, float(v)) for k, v in point.items()))
    rng = np.random.default_rng([seed, zlib.crc32(text.encode())])
    return 1.0 + relative * float(rng.standard_normal())


def trench_exact(width_m: float, speed_kmh: float) -> float:
    """The noise-free trench-like shock peak [m/s^2]: ``A(w) r exp(1 - r)``, ``r = v / v_p(w)``; the
    peak ``A`` steps up around 2.27 m (a logistic of 0.05 m scale), where the response changes from
    rising with speed to rising then falling."""
    amplitude = 16.0 + 30.0 / (1.0 + math.exp(-(width_m - 2.27) / 0.05))
    peak_speed = 122.0 - 100.0 * (width_m - 2.0) / 0.7
    r = speed_kmh / peak_speed
    return amplitude * r * math.exp(1.0 - r)


def wall_exact(height_m: float, speed_kmh: float) -> float:
    """The wall-like shock peak's median [m/s^2]: ``25 (v / v_25(h)) ** q(h)``, reaching the limit
    25 m/s^2 at ``v_25(h) = 6.3 + 19.4 exp(-(h - 0.4) / 0.125)`` km/h (25.7 km/h at 0.4 m, 6.66 at
    0.9 m) with the speed exponent ``q(h) = 1 + 0.3 (h - 0.4) / 0.5``. Fitted by eye to Table 10
    (log-space RMS 0.35 against it: the scatter and the table's departure from a power law); rises
    with speed and height over the whole box; 1.12 times the limit at 0.4 m and 28.8 km/h."""
    threshold_kmh = 6.3 + 19.4 * math.exp(-(height_m - 0.4) / 0.125)
    exponent = 1.0 + 0.3 * (height_m - 0.4) / 0.5
    return WALL_LIMIT * (speed_kmh / threshold_kmh) ** exponent


def wall_evaluate(seed: int):
    """The wall-like shock peak times ``exp(WALL_LOG_SCATTER z)`` (log-normal, median 1)."""
    def evaluate(points):
        return [wall_exact(p["height_m"], p["speed_kmh"]) * math.exp(WALL_LOG_SCATTER * (scatter(p, seed, 1.0) - 1.0))
                for p in points]
    return evaluate


def trench_evaluate(seed: int):
    def evaluate(points):
        return [trench_exact(p["width_m"], p["speed_kmh"]) * scatter(p, seed, TRENCH_SCATTER) for p in points]
    return evaluate


def road_exact(speed_kmh: float, gd_n0_m3: float) -> dict[str, float]:
    s = math.sqrt(gd_n0_m3 / 1.024e-3)
    return {name: a * s ** p * (speed_kmh / 60.0) ** q for name, (a, p, q) in ROAD_LAWS.items()}


def road_evaluate(seed: int):
    def evaluate(points):
        out = []
        for p in points:
            exact = road_exact(p["speed_kmh"], p["gd_n0_m3"])
            out.append({name: v * scatter(dict(p, response=hash_name(name)), seed, ROAD_SCATTER)
                        for name, v in exact.items()})
        return out
    return evaluate


def hash_name(name: str) -> float:
    return float(zlib.crc32(name.encode()))


def exact_threshold(fn, speed_range: tuple[float, float], limit: float, n: int = 2001) -> float | None:
    """The lowest speed where ``fn(speed) >= limit`` (None: never; the lower bound: already)."""
    speeds = np.linspace(*speed_range, n)
    excess = np.array([fn(v) for v in speeds]) - limit
    reached = np.flatnonzero(excess >= 0)
    if reached.size == 0:
        return None
    i = int(reached[0])
    if i == 0:
        return float(speeds[0])
    return float(brentq(lambda v: fn(v) - limit, speeds[i - 1], speeds[i]))


def trench_truth(width_m: float) -> float | None:
    return exact_threshold(lambda v: trench_exact(width_m, v), TRENCH_VARIABLES["speed_kmh"], TRENCH_LIMIT)


def road_truth(gd_n0_m3: float) -> float | None:
    found = [exact_threshold(lambda v, n=name: road_exact(v, gd_n0_m3)[n], ROAD_VARIABLES["speed_kmh"], limit)
             for name, limit in ROAD_LIMITS.items()]
    found = [v for v in found if v is not None]
    return min(found) if found else None


def errors_pct(estimates: list, truths: list, speed_range: tuple[float, float]) -> tuple[list[float], int]:
    """Errors in % of the speed range (levels where both have a value) and the number of misses
    (one None and the other not, or one at the lower bound and the other not within 5 %)."""
    span = speed_range[1] - speed_range[0]
    errors, misses = [], 0
    for estimate, truth in zip(estimates, truths):
        if estimate is None and truth is None:
            errors.append(0.0)
        elif estimate is None or truth is None:
            misses += 1
        else:
            errors.append(100.0 * abs(estimate - truth) / span)
    return errors, misses


def wall_truth(height_m: float) -> float | None:
    return exact_threshold(lambda v: wall_exact(height_m, v), WALL_VARIABLES["speed_kmh"], WALL_LIMIT)


def band_covers(band: tuple, truth: float | None) -> bool:
    """Whether a ``(low, high)`` band (None: not reached in the range) contains the truth (None: idem)."""
    low, high = (math.inf if v is None else v for v in band)
    return low <= (math.inf if truth is None else truth) <= high


@dataclass(frozen=True)
class Problem:
    """A test problem: the variables, limit(s), the levels of the other variable, the evaluations."""

    name: str
    variables: dict
    limit: float | dict
    level_name: str
    levels: list
    evaluate: Callable
    truth: Callable
    budget: int
    initial: int | None = None

    @property
    def span(self) -> tuple[float, float]:
        return self.variables["speed_kmh"]


PROBLEMS = {
    "trench": Problem("trench", TRENCH_VARIABLES, TRENCH_LIMIT, "width_m", TRENCH_LEVELS, trench_evaluate,
                      trench_truth, TRENCH_BUDGET),
    "road": Problem("road", ROAD_VARIABLES, ROAD_LIMITS, "gd_n0_m3", ROAD_LEVELS, road_evaluate, road_truth,
                    ROAD_BUDGET),
    "wall": Problem("wall", WALL_VARIABLES, WALL_LIMIT, "height_m", WALL_LEVELS, wall_evaluate, wall_truth,
                    WALL_BUDGET, WALL_INITIAL),
}


@dataclass
class Estimate:
    """One method's thresholds at a problem's levels, their bands (None: the method gives none) and
    the evaluations it used."""

    thresholds: list
    bands: list | None
    evaluations: int


# -- the methods ----------------------------------------------------------------------------------

def adaptive(problem: Problem, seed: int) -> Estimate:
    """:func:`study.design.adaptive.threshold_design` with the problem's budget, batches of 2."""
    result = threshold_design(problem.evaluate(seed), problem.variables, problem.limit, "speed_kmh",
                              budget=problem.budget, batch=BATCH, seed=seed, initial=problem.initial)
    return _estimate_of(result, problem)


def adaptive_model(problem: Problem, points: list[dict], seed: int) -> Estimate:
    """The adaptive design's model (:func:`study.design.adaptive.threshold_model`) on ``points`` chosen elsewhere."""
    result = threshold_model(points, problem.evaluate(seed)(points), problem.variables, problem.limit,
                             "speed_kmh", seed=seed)
    return _estimate_of(result, problem)


def _estimate_of(result, problem: Problem) -> Estimate:
    rows = [result.threshold_at(**{problem.level_name: level}) for level in problem.levels]
    return Estimate([r.value for r in rows], [(r.low, r.high) for r in rows], len(result.points))


def kriging(problem: Problem, points: list[dict], seed: int) -> Estimate:
    """The project's Kriging (:class:`study.surrogates.kriging.Kriging`) of each response on
    ``points`` and the thresholds of :mod:`study.surrogates.thresholds`, as a grid study gets them."""
    from study.surrogates import thresholds as th
    from study.surrogates.kriging import Kriging

    names = list(problem.variables)
    X = np.array([[p[n] for n in names] for p in points])
    values = problem.evaluate(seed)(points)
    lower = problem.span[0]
    if isinstance(problem.limit, dict):
        models = {r: Kriging(random_state=0).fit(X, np.array([v[r] for v in values])) for r in problem.limit}
        rows = th.ride_limited_speeds(models, problem.levels, problem.span, problem.limit, input_names=names)
        thresholds = [_project_convention(row, lower) for row in rows]
    else:
        model = Kriging(random_state=0).fit(X, np.array(values))
        rows = th.obstacle_rated_speeds(model, problem.levels, problem.span, problem.limit, input_names=names)
        thresholds = [_project_convention(row.result, lower) for row in rows]
    return Estimate(thresholds, None, len(points))


def _project_convention(result, lower_bound: float):
    """study.surrogates.thresholds' result as threshold_design reports it (None: never; lower bound: already)."""
    from study.surrogates import thresholds as th

    if result.status == th.ABOVE_STUDIED_RANGE:
        return None
    if result.status == th.BELOW_STUDIED_RANGE:
        return lower_bound
    return result.speed_kmh


def grid_points(variables: dict, levels: dict[str, int]) -> list[dict]:
    import itertools

    axes = [np.linspace(*variables[n], levels[n]) for n in variables]
    return [dict(zip(variables, (float(x) for x in row))) for row in itertools.product(*axes)]


def lhs_points(variables: dict, count: int, seed: int) -> list[dict]:
    from scipy.stats import qmc

    unit = qmc.LatinHypercube(d=len(variables), rng=np.random.default_rng(seed)).random(count)
    return [{n: lo + u * (hi - lo) for (n, (lo, hi)), u in zip(variables.items(), row)} for row in unit]


def methods(problem: Problem) -> dict[str, Callable[[int], Estimate]]:
    """The methods compared on ``problem``: name -> (seed -> Estimate)."""
    v, n = problem.variables, problem.budget
    if problem.name == "trench":
        full, same = {"width_m": 8, "speed_kmh": 8}, {"width_m": 3, "speed_kmh": 7}
    elif problem.name == "wall":
        full, same = {"height_m": 6, "speed_kmh": 8}, {"height_m": 4, "speed_kmh": 4}
    else:  # the road study's design is a 40-point Latin hypercube
        return {"adaptive": lambda s: adaptive(problem, s),
                "lhs+kriging full (40)": lambda s: kriging(problem, lhs_points(v, 40, s), s),
                "lhs+kriging same budget": lambda s: kriging(problem, lhs_points(v, n, s), s)}
    label = {k: "x".join(str(c) for c in levels.values()) for k, levels in (("full", full), ("same", same))}
    rows = {"adaptive": lambda s: adaptive(problem, s),
            f"grid+kriging full ({label['full']})": lambda s: kriging(problem, grid_points(v, full), s),
            f"grid+kriging same budget ({label['same']})": lambda s: kriging(problem, grid_points(v, same), s),
            "lhs+kriging same budget": lambda s: kriging(problem, lhs_points(v, n, s), s)}
    if problem.name == "wall":  # the adaptive design's own model (log y, fitted noise) on the other designs
        rows[f"grid+adaptive model full ({label['full']})"] = lambda s: adaptive_model(problem, grid_points(v, full), s)
        rows["lhs+adaptive model same budget"] = lambda s: adaptive_model(problem, lhs_points(v, n, s), s)
    return rows


def compare(seeds: int, problems: Sequence[str] = tuple(PROBLEMS)) -> list[dict]:
    """Rows of the comparison table: problem, method, evaluations, worst and mean error, levels
    within 5 % (in all and per level), misses, the fraction of bands containing the truth."""
    rows = []
    for problem in (PROBLEMS[name] for name in problems):
        truths = [problem.truth(level) for level in problem.levels]
        for method, run in methods(problem).items():
            all_errors, misses, used, covered, started = [], 0, [], [], time.perf_counter()
            per_level = np.zeros(len(truths), dtype=int)
            for seed in range(seeds):
                estimate = run(seed)
                for k, (value, truth) in enumerate(zip(estimate.thresholds, truths)):
                    errors, missed = errors_pct([value], [truth], problem.span)
                    all_errors += errors
                    misses += missed
                    per_level[k] += sum(e <= 5.0 for e in errors)
                if estimate.bands is not None:
                    covered += [band_covers(b, t) for b, t in zip(estimate.bands, truths)]
                used.append(estimate.evaluations)
            rows.append({"problem": problem.name, "method": method, "evaluations": float(np.mean(used)),
                         "worst_pct": max(all_errors) if all_errors else float("nan"),
                         "mean_pct": float(np.mean(all_errors)) if all_errors else float("nan"),
                         "within_5_pct": int(per_level.sum()), "levels": len(truths) * seeds,
                         "per_level": per_level.tolist(), "misses": misses,
                         "band_covers": float(np.mean(covered)) if covered else None,
                         "seconds": time.perf_counter() - started})
    return rows


def table_text(rows: list[dict], seeds: int) -> str:
    lines = [f"threshold error in % of the speed range, {seeds} noise/design seeds per method",
             "| problem | method | evaluations | worst % | mean % | levels within 5 % | per level within 5 % "
             "| misses (None/value) | band covers truth | time s |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        covers = "-" if r["band_covers"] is None else f"{r['band_covers']:.2f}"
        lines.append(f"| {r['problem']} | {r['method']} | {r['evaluations']:.1f} | {r['worst_pct']:.2f} | "
                     f"{r['mean_pct']:.2f} | {r['within_5_pct']}/{r['levels']} | {' '.join(map(str, r['per_level']))} | "
                     f"{r['misses']} | {covers} | {r['seconds']:.1f} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10, help="noise and design seeds per method")
    parser.add_argument("--problems", default=",".join(PROBLEMS), help="comma-separated: " + ", ".join(PROBLEMS))
    parser.add_argument("--append", action="store_true", help="append the table to benchmarks/RESULTS.md")
    args = parser.parse_args(argv)
    problems = args.problems.split(",")
    unknown = sorted(set(problems) - set(PROBLEMS))
    if unknown:
        parser.error(f"unknown problems {unknown}; choose from {list(PROBLEMS)}")
    for name in problems:
        problem = PROBLEMS[name]
        print(f"truth, {name}:", {f"{level:.3g}": problem.truth(level) for level in problem.levels})
    load = os.getloadavg()
    text = table_text(compare(args.seeds, problems), args.seeds)
    text += f"\n\nload average before: {load[0]:.2f}, after: {os.getloadavg()[0]:.2f} (2 cores)"
    print(text)
    if args.append:
        from results_log import append_results

        append_results("adaptive_test_functions.py", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
