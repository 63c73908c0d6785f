"""Adaptive threshold designs: spend the evaluations where a response reaches its limit.

What a study wants is a threshold curve: the lowest value of one variable (``along``, usually
``speed_kmh``) at which a response reaches its limit, as a function of the other variables (trench
width, road roughness, ...). :func:`threshold_design` finds that curve with few evaluations:

1. an initial Latin hypercube of ``initial`` points that reaches the box's faces
   (``scipy.stats.qmc.LatinHypercube``, unscrambled, centred-discrepancy optimised, seeded by
   ``numpy.random.default_rng(seed)``; the stratum centres ``(k + 1/2) / n`` are stretched to
   ``k / (n - 1)``, so every variable's min and max are sampled: thresholds at the edge of the range,
   the widest trench or the roughest road, are otherwise extrapolated), evaluated in one call;
2. a Gaussian-process model of each response with a fitted noise term: amplitude x anisotropic
   squared exponential + one homoscedastic noise variance (``WhiteKernel``, bounds
   :data:`~.adaptive_model.NOISE_BOUNDS`), all estimated by maximum likelihood with seeded
   restarts (the amplitude and length-scale bounds and the jitter of :mod:`study.surrogates.kriging`),
   on inputs scaled to the unit cube by the variables' ranges. No replicates are needed (the
   simulation is deterministic: a point run again gives the same value; its scatter is from point
   to point).
   The threshold is that of the model's **mean**, the latent (noise-free) response, and its band
   is that of the mean's posterior, not of a new noisy observation: the level set of the latent
   mean, as in noisy contour finding (Lyu, Binois & Ludkovski 2021, "Evaluating Gaussian process
   metamodels and sequential designs for noisy level set estimation", Statistics and Computing
   31, 43). Two transformations make a response's scatter and trend fit that model:
   the model is of ``ln y`` when every finite value and the limit are positive (a multiplicative
   scatter, a few % to a factor of 2 on the wall's shock peak, becomes one additive variance, and
   the threshold is that of the median), and ``along`` enters on a log scale when its range is
   positive (a response growing as a power of speed is then smooth on one length scale; on a linear
   speed scale ``ln y`` of the wall's response changes 8 times faster at 3.6 than at 28.8 km/h).
   On the wall-like test function (Table 10's trend and its scatter of sd 0.30 in ``ln y5``; 16
   runs, 20 seeds, benchmarks/RESULTS.md 2026-12-17) this model put 82 of 120 thresholds within 5 %
   of the speed range, the earlier one (Matern 5/2 on ``y``, nugget relative to the amplitude) 40.
   Tried and left out, each no better there over 60 seeds and worse or slower elsewhere: Matern
   5/2 instead of the squared exponential (194 of 360 against 213), a log scale for every positive
   variable, choosing the transformations by likelihood, log-normal priors on length scales or
   noise (better band coverage on the wall, worse on the trench's step), a length-scale floor at
   the design's spacing, and the targeted IMSE criterion of Picheny, Ginsbourger, Roustant, Haftka
   & Kim (2010, "Adaptive designs of experiments for accurate approximation of a target region",
   Journal of Mechanical Design 132(7) 071008), which weighs the noise in the choice of points
   (65 of 120 against 82 with EFF, 3 times slower);
3. then, batch after batch, the candidate of a fixed grid with the highest **expected feasibility
   function (EFF) of EGRA** (Bichon, Eldred, Swiler, Mahadevan & McFarland 2008, "Efficient global
   reliability analysis for nonlinear implicit performance functions", AIAA Journal 46(10)
   2459-2468): the expected amount by which the response falls within ``epsilon = 2 sigma`` of the
   limit. Unlike the U function of AK-MCS (``|mu - limit| / sigma``, Echard, Gayton & Lemaire 2011),
   which is zero on the predicted contour whatever sigma, EFF grows with sigma there, so it does not
   keep sampling contour points the model already knows. On the test functions of
   ``benchmarks/adaptive_test_functions.py`` (10 seeds, this initial design) U put one trench
   threshold of 80 beyond 5 % of the speed range and one on the wrong side of None; EFF none.

Adaptations, each for a reason of this problem:

- **Several responses, the lowest threshold wins** (a series system: the point is beyond when any
  response is). At each candidate the governing response is the one with the largest margin
  ``(mu_r - limit_r) / s_r`` (``s_r``: the spread of its values), and the candidate's EFF is that
  response's, divided by ``s_r``: the composite EFF of Bichon, McFarland & Mahadevan (2011,
  "Efficient surrogate models for reliability analysis of systems with multiple failure modes",
  Reliability Engineering & System Safety 96(10) 1386-1395) for a series system.
- **Only the first crossing matters.** Candidates beyond the speed where the response is already
  surely above its limit (the first crossing of ``mu - k_sigma * sigma``) cannot move the
  threshold, so they are not candidates: no evaluations are spent on the falling side of a
  trench response that rises and then falls with speed.
- **Batches** (``batch`` points per call of ``evaluate``, run in parallel) by the "Kriging
  believer" of Ginsbourger, Le Riche & Carraro (2010, "Kriging is well-suited to parallelize
  optimization"): each chosen point is added with its predicted mean, the posterior is
  re-conditioned with the hyperparameters fixed, and the next point is chosen on it.
- **Noise** (run-to-run scatter): EFF and the band use the posterior std of the latent response,
  without the fitted noise, so that the band can shrink below the scatter;
  :meth:`~.adaptive_result.AdaptiveResult.noise` gives the fitted scatter.
- **Failed runs** (``None`` or NaN) carry no response value; they are kept in the result, and no
  candidate within :data:`~.adaptive_candidates.FAILED_DISTANCE` of them (nor within
  :data:`~.adaptive_candidates.MIN_DISTANCE` of any evaluated point) is proposed: failures tend to
  come in regions, and a design that kept proposing points next to a failure would spend its
  budget there.
- **Beyond the limit** (``math.inf``, :data:`~.adaptive_model.BEYOND_LIMIT`: e.g. a not_passed
  obstacle run) is a censored observation: it enters the model as ``max(limit, highest finite
  value) +`` :data:`~.adaptive_model.IMPUTE_MARGIN` ``* spread`` (spread: the range of the finite
  values; all in the model's units, of ``ln y`` for a log model), a value on the far side of the limit.

Stopping rule: the threshold band is, at each value of the other variables, the first crossings of
``mu + k_sigma * sigma`` (low) and ``mu - k_sigma * sigma`` (high), "not reached in the range"
counting as the range's top. The design stops before the budget when the widest band over the
grid of other values is at most ``tolerance`` x the range of ``along`` at two successive fits.

Determinism: the same arguments and the same values returned by ``evaluate`` give the same points
in the same order (seeded design, seeded restarts, ties broken by grid order), so an interrupted
study replayed through a cache proposes the same next points. Values in a point are rounded to
:data:`study.design.points.SIGNIFICANT_DIGITS` significant digits, as the other designs'.

Units: those of the variables' names (``speed_kmh`` in km/h, ``width_m`` in m); responses in their
own units, limits in the same.

The parts: :mod:`~study.design.adaptive_model` (the response model, step 2, and the conventions of a
point and its values), :mod:`~study.design.adaptive_candidates` (the candidate grid and EFF, step 3),
:mod:`~study.design.adaptive_result` (the result and its thresholds); this module runs the loop.
"""
from __future__ import annotations

import math
import numbers
from typing import Callable, Mapping, Sequence

import numpy as np

from study.design.adaptive_candidates import CandidateGrid, admissible_indices, choose
from study.design.adaptive_model import Point, ResponseModel, from_unit, response_value, to_unit
from study.design.adaptive_result import AdaptiveResult

#: Name of the response when ``limit`` is one number.
SINGLE_RESPONSE = "response"
#: Posterior standard deviations on each side of the mean that make the threshold band (about 95 %).
K_SIGMA = 2.0
#: Widest band, as a fraction of the range of ``along``, at which the design may stop early.
TOLERANCE = 0.05
#: Least number of finite values a response model is fitted on.
MIN_FIT_POINTS = 3

Evaluate = Callable[[list[Point]], Sequence]


def threshold_design(evaluate: Evaluate, variables: Mapping[str, tuple[float, float]],
                     limit: float | Mapping[str, float], along: str, budget: int, batch: int = 1,
                     seed: int = 0, initial: int | None = None, tolerance: float = TOLERANCE,
                     k_sigma: float = K_SIGMA, log: Callable[[str], None] | None = None) -> AdaptiveResult:
    """Choose and evaluate up to ``budget`` points so as to locate the threshold along ``along``.

    ``evaluate(points) -> values``: ``points`` is a list of ``{name: value}``; it returns one value
    per point: a float (one response), or a ``{response: float}`` dict when ``limit`` is a dict
    ``{response: limit}``; None or NaN for a failed run (for a whole point or one response),
    :data:`~.adaptive_model.BEYOND_LIMIT` for a point known to lie beyond the limit.
    ``variables``: ``{name: (min, max)}``, two or more, ``along`` one of them. ``initial``: points
    of the initial design (default: five per variable, at most half the budget, at least three).
    ``batch``: points per later call. ``tolerance``: the stopping rule's widest band, as a fraction of ``along``'s
    range. Raises ``ValueError`` for bad arguments or an ``evaluate`` returning the wrong number
    or kind of values.
    """
    bounds = _check_variables(variables, along)
    limits = dict(limit) if isinstance(limit, Mapping) else {SINGLE_RESPONSE: float(limit)}
    if not limits or not all(isinstance(v, numbers.Real) and math.isfinite(v) for v in limits.values()):
        raise ValueError(f"limit must be a finite number or a non-empty {{response: number}} dict, not {limit!r}")
    dims = len(bounds)
    initial = _initial_count(budget, dims) if initial is None else initial
    _check_counts(budget, batch, initial, tolerance, k_sigma)
    log = log or (lambda message: None)
    result = AdaptiveResult(bounds, along, {k: float(v) for k, v in limits.items()}, float(k_sigma))
    grid = CandidateGrid(bounds, along, seed)
    along_span = bounds[along][1] - bounds[along][0]

    points = _initial_design(bounds, initial, seed)
    _evaluate_batch(evaluate, points, 0, result, isinstance(limit, Mapping))
    narrow_in_a_row = 0
    call = 0
    while True:
        models = _fit_models(result, seed)
        state = grid.assess(models, k_sigma)
        widest = state.widest_band * along_span
        result.models = models
        result.history.append({"points": len(result.points), "widest_band": widest,
                               "best_eff": state.best(admissible_indices(grid, state, result))})
        log(f"adaptive: {len(result.points)} points, widest threshold band {widest:.4g} "
            f"({state.widest_band:.1%} of the {along} range)")
        narrow_in_a_row = narrow_in_a_row + 1 if models and state.widest_band <= tolerance else 0
        if narrow_in_a_row >= 2:
            result.stop_reason = "tolerance"
            break
        if len(result.points) >= budget:
            result.stop_reason = "budget"
            break
        chosen = choose(grid, state, models, result, min(batch, budget - len(result.points)), k_sigma)
        if not chosen:
            result.stop_reason = "candidates"
            break
        call += 1
        _evaluate_batch(evaluate, chosen, call, result, isinstance(limit, Mapping))
    return result


def threshold_model(points: Sequence[Point], values: Sequence, variables: Mapping[str, tuple[float, float]],
                    limit: float | Mapping[str, float], along: str, seed: int = 0,
                    k_sigma: float = K_SIGMA) -> AdaptiveResult:
    """The models, thresholds and bands of evaluations chosen elsewhere (a grid, a Latin
    hypercube): what :func:`threshold_design` would end with on these ``points`` and ``values``
    (its conventions for both), all in batch 0 and no history."""
    bounds = _check_variables(variables, along)
    limits = dict(limit) if isinstance(limit, Mapping) else {SINGLE_RESPONSE: float(limit)}
    result = AdaptiveResult(bounds, along, {k: float(v) for k, v in limits.items()}, float(k_sigma))
    values = list(values)
    _evaluate_batch(lambda pts: values, [{name: float(p[name]) for name in bounds} for p in points], 0, result,
                    isinstance(limit, Mapping))
    result.models = _fit_models(result, seed)
    return result


# -- internals -----------------------------------------------------------------------------------

def _fit_models(result: AdaptiveResult, seed: int) -> dict[str, ResponseModel]:
    """A model per response with enough distinct finite (or censored) values; others are left out."""
    names = list(result.variables)
    lo, hi = result.variables[result.along]
    log_columns = [(names.index(result.along), lo, hi)] if lo > 0 else []
    models = {}
    for response, limit in result.limits.items():
        X, y = [], []
        for point, value in zip(result.points, result.values):
            v = response_value(value, response)
            if v is not None:
                X.append([point[n] for n in names])
                y.append(v)
        y_arr = np.array(y, dtype=float)
        if len(y_arr) < MIN_FIT_POINTS or len(set(y_arr.tolist())) < 2:
            continue
        models[response] = ResponseModel(to_unit(result.variables, np.array(X)), y_arr, limit, seed, log_columns)
    return models


def _evaluate_batch(evaluate: Evaluate, points: list[Point], call: int, result: AdaptiveResult,
                    per_response: bool) -> None:
    values = list(evaluate([dict(p) for p in points]))
    if len(values) != len(points):
        raise ValueError(f"evaluate returned {len(values)} values for {len(points)} points")
    for value in values:
        _check_value(value, per_response, result.limits)
    result.points.extend(points)
    result.values.extend(values)
    result.batches.extend([call] * len(points))


def _check_value(value, per_response: bool, limits: dict) -> None:
    def scalar_ok(v):
        return v is None or (isinstance(v, numbers.Real) and not isinstance(v, bool))

    if per_response and isinstance(value, Mapping):
        bad = {k: v for k, v in value.items() if k in limits and not scalar_ok(v)}
        if bad:
            raise ValueError(f"evaluate returned non-numeric response values {bad}")
        return
    if not scalar_ok(value):
        expected = "a {response: number} dict, a number or None" if per_response else "a number or None"
        raise ValueError(f"evaluate returned {value!r}; expected {expected} per point")


def _initial_design(bounds: dict[str, tuple[float, float]], count: int, seed: int) -> list[Point]:
    from scipy.stats import qmc

    centred = qmc.LatinHypercube(d=len(bounds), scramble=False, optimization="random-cd",
                                 rng=np.random.default_rng(seed)).random(count)
    unit = (centred * count - 0.5) / (count - 1)  # stratum centres (k + 1/2) / n -> k / (n - 1)
    return [from_unit(bounds, u) for u in unit]


def _initial_count(budget: int, dims: int) -> int:
    return max(MIN_FIT_POINTS, min(5 * dims, budget // 2))


def _check_variables(variables: Mapping[str, tuple[float, float]], along: str) -> dict[str, tuple[float, float]]:
    bounds = {}
    for name, bound in dict(variables).items():
        try:
            lo, hi = (float(v) for v in bound)
        except (TypeError, ValueError):
            raise ValueError(f"variable {name!r}: expected a (min, max) pair, not {bound!r}") from None
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise ValueError(f"variable {name!r}: min ({lo}) must be below max ({hi})")
        bounds[str(name)] = (lo, hi)
    if len(bounds) < 2:
        raise ValueError(f"a threshold design needs at least two variables, got {list(bounds)}")
    if along not in bounds:
        raise ValueError(f"along={along!r} is not one of the variables {list(bounds)}")
    return bounds


def _check_counts(budget: int, batch: int, initial: int, tolerance: float, k_sigma: float) -> None:
    if batch < 1:
        raise ValueError(f"batch must be at least 1, not {batch}")
    if initial < MIN_FIT_POINTS:
        raise ValueError(f"initial must be at least {MIN_FIT_POINTS} points, not {initial}")
    if budget < initial:
        raise ValueError(f"budget ({budget}) must be at least the initial design ({initial} points)")
    if not tolerance > 0:
        raise ValueError(f"tolerance must be positive, not {tolerance}")
    if not k_sigma > 0:
        raise ValueError(f"k_sigma must be positive, not {k_sigma}")
