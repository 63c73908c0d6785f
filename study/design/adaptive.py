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
   :data:`NOISE_BOUNDS`), all estimated by maximum likelihood with seeded restarts (the amplitude
   and length-scale bounds and the jitter of :mod:`study.surrogates.kriging`), on inputs scaled to
   the unit cube by the variables' ranges. No replicates are needed (the simulation is
   deterministic: a point run again gives the same value; its scatter is from point to point).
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
  without the fitted noise, so that the band can shrink below the scatter; :meth:`AdaptiveResult.noise`
  gives the fitted scatter.
- **Failed runs** (``None`` or NaN) carry no response value; they are kept in the result, and no
  candidate within :data:`FAILED_DISTANCE` of them (nor within :data:`MIN_DISTANCE` of any
  evaluated point) is proposed: failures tend to come in regions, and a design that kept
  proposing points next to a failure would spend its budget there.
- **Beyond the limit** (``math.inf``, :data:`BEYOND_LIMIT`: e.g. a not_passed obstacle run) is a
  censored observation: it enters the model as ``max(limit, highest finite value) +``
  :data:`IMPUTE_MARGIN` ``* spread`` (spread: the range of the finite values; all in the model's
  units, of ``ln y`` for a log model), a value on the far side of the limit.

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
"""
from __future__ import annotations

import copy
import math
import numbers
import warnings
from dataclasses import dataclass, field
from typing import Callable, Mapping, Sequence

import numpy as np
from scipy.stats import norm
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

from study.design.points import round_value
from study.surrogates.data import single_threaded_blas
from study.surrogates.kriging import AMPLITUDE_BOUNDS, JITTER, LENGTH_SCALE_BOUNDS
from study.surrogates.thresholds import ABOVE_STUDIED_RANGE, BELOW_STUDIED_RANGE, threshold_speed

#: The value ``evaluate`` returns for a point known to lie beyond the limit without a response value.
BEYOND_LIMIT = math.inf
#: Name of the response when ``limit`` is one number.
SINGLE_RESPONSE = "response"
#: Posterior standard deviations on each side of the mean that make the threshold band (about 95 %).
K_SIGMA = 2.0
#: Widest band, as a fraction of the range of ``along``, at which the design may stop early.
TOLERANCE = 0.05
#: Least unit-cube distance between a proposed point and any evaluated point [-].
MIN_DISTANCE = 0.02
#: Least unit-cube distance between a proposed point and a failed one: a failure (a solver that
#: diverged) tends to repeat nearby, so the design looks elsewhere rather than failing again [-].
FAILED_DISTANCE = 0.1
#: Censored "beyond the limit" values enter the model this fraction of the response spread beyond the limit.
IMPUTE_MARGIN = 0.25
#: Bounds of the fitted noise variance, relative to the variance of the values the model is fitted
#: on: from a noise-free simulation (1e-8, the floor of study.surrogates.kriging's nugget) to noise as
#: large as the whole spread; and where the first optimiser start puts it (an sd a tenth of theirs).
NOISE_BOUNDS = (1e-8, 1.0)
NOISE_START = 1e-2
#: Random restarts of the likelihood optimiser beyond the first, per fit.
RESTARTS = 4
#: Grid of the other variables: points of a 1-D grid, or of a scrambled Sobol set in 2 and more dimensions.
FIXED_POINTS_1D = 41
FIXED_POINTS_ND = 256
#: Values of ``along`` per candidate line (equally spaced, ends included).
ALONG_POINTS = 101
#: Least number of finite values a response model is fitted on.
MIN_FIT_POINTS = 3

Point = dict[str, float]
Evaluate = Callable[[list[Point]], Sequence]


@dataclass(frozen=True)
class Threshold:
    """The threshold at one value of the other variables.

    ``value``: the lowest value of ``along`` at which the (lowest-threshold) response reaches its
    limit; None where it does not within the range; the range's lower bound where it is already
    reached there (``status`` tells which: within_range, above_studied_range, below_studied_range;
    no_model while no response could be fitted, e.g. every run failed).
    ``low``/``high``: the band, the same for the model's mean plus and minus ``k_sigma`` posterior
    std (None: not reached in the range). ``response``: which response sets ``value``.
    """

    value: float | None
    status: str
    low: float | None
    high: float | None
    response: str | None


@dataclass
class AdaptiveResult:
    """Every evaluated point, in the order chosen, and the final models.

    ``points``: ``[{name: value}]``; ``values``: what ``evaluate`` returned for each (floats, or
    dicts per response, with None for a failed run); ``batches``: the call of ``evaluate`` each
    point came from (0: the initial design); ``history``: per model fit, the number of points,
    the widest band (in the unit of ``along``) and the highest expected feasibility among the
    admissible candidates (``best_eff``, in units of the governing response's spread);
    ``stop_reason``: ``tolerance`` (the band became narrow enough), ``budget`` or ``candidates``
    (no admissible candidate left).
    """

    variables: dict[str, tuple[float, float]]
    along: str
    limits: dict[str, float]
    k_sigma: float
    points: list[Point] = field(default_factory=list)
    values: list = field(default_factory=list)
    batches: list[int] = field(default_factory=list)
    history: list[dict] = field(default_factory=list)
    stop_reason: str = "budget"
    models: dict = field(default_factory=dict, repr=False)

    def noise(self) -> dict[str, dict]:
        """Per modelled response, the fitted scatter of one value about the mean: ``{"log": True,
        "sd": ...}`` for a model of ``ln y`` (sd of ``ln y``: 0.1 is about 10 % scatter), ``{"log":
        False, "sd": ...}`` (in the response's unit) otherwise."""
        return {response: {"log": model.log_response, "sd": model.noise_sd} for response, model in self.models.items()}

    @property
    def fixed_names(self) -> list[str]:
        """The variables other than ``along``, in the order given."""
        return [name for name in self.variables if name != self.along]

    def threshold(self, **fixed: float) -> float | None:
        """Lowest value of ``along`` where the response reaches its limit at the other variables
        ``fixed`` (None: not within the range; the lower bound: already at it)."""
        return self.threshold_at(**fixed).value

    def band(self, **fixed: float) -> tuple[float | None, float | None]:
        """``(low, high)`` of the threshold at ``fixed`` (see :class:`Threshold`)."""
        t = self.threshold_at(**fixed)
        return t.low, t.high

    def threshold_at(self, **fixed: float) -> Threshold:
        """The threshold with its status, band and limiting response (crossings refined by brentq)."""
        missing = sorted(set(self.fixed_names) - set(fixed))
        unknown = sorted(set(fixed) - set(self.fixed_names))
        if missing or unknown:
            raise ValueError(f"threshold() needs exactly the variables {self.fixed_names}; "
                             f"missing {missing}, unknown {unknown}")
        for name, value in fixed.items():
            lo, hi = self.variables[name]
            if not lo <= float(value) <= hi:
                raise ValueError(f"{name}={value} is outside its range [{lo}, {hi}]")
        along_range = self.variables[self.along]
        names = list(self.variables)
        column = names.index(self.along)

        def unit_points(values: np.ndarray) -> np.ndarray:
            X = np.empty((len(values), len(names)))
            for j, name in enumerate(names):
                X[:, j] = values if j == column else float(fixed[name])
            return _to_unit(self.variables, X)

        def envelope(model: _ResponseModel, sign: float):
            def fn(values):
                margin, std = model.margin(unit_points(np.atleast_1d(values)))
                return margin + sign * self.k_sigma * std
            return fn

        per_response = {response: [threshold_speed(envelope(model, sign), along_range, 0.0) for sign in (0.0, 1.0, -1.0)]
                        for response, model in self.models.items()}
        if not per_response:
            return Threshold(None, "no_model", None, None, None)
        lowest = {r: [_as_value(t, along_range[0]) for t in ts] for r, ts in per_response.items()}
        limiting = min(lowest, key=lambda r: _sort_key(lowest[r][0]))
        status = per_response[limiting][0].status
        return Threshold(lowest[limiting][0], status,
                         min((v[1] for v in lowest.values()), key=_sort_key),
                         min((v[2] for v in lowest.values()), key=_sort_key),
                         limiting if status != ABOVE_STUDIED_RANGE else None)

    def curve(self, count: int = FIXED_POINTS_1D) -> dict:
        """The threshold curve of a two-variable design: ``count`` equally spaced values of the
        other variable with the threshold, its band and status at each (lists, None as above)."""
        if len(self.fixed_names) != 1:
            raise ValueError(f"curve() needs two variables, this design has {len(self.variables)}")
        name = self.fixed_names[0]
        lo, hi = self.variables[name]
        rows = [self.threshold_at(**{name: round_value(v)}) for v in np.linspace(lo, hi, count)]
        return {name: [round_value(v) for v in np.linspace(lo, hi, count)],
                "threshold": [r.value for r in rows], "low": [r.low for r in rows],
                "high": [r.high for r in rows], "status": [r.status for r in rows],
                "response": [r.response for r in rows]}


def threshold_design(evaluate: Evaluate, variables: Mapping[str, tuple[float, float]],
                     limit: float | Mapping[str, float], along: str, budget: int, batch: int = 1,
                     seed: int = 0, initial: int | None = None, tolerance: float = TOLERANCE,
                     k_sigma: float = K_SIGMA, log: Callable[[str], None] | None = None) -> AdaptiveResult:
    """Choose and evaluate up to ``budget`` points so as to locate the threshold along ``along``.

    ``evaluate(points) -> values``: ``points`` is a list of ``{name: value}``; it returns one value
    per point: a float (one response), or a ``{response: float}`` dict when ``limit`` is a dict
    ``{response: limit}``; None or NaN for a failed run (for a whole point or one response),
    :data:`BEYOND_LIMIT` for a point known to lie beyond the limit. ``variables``: ``{name: (min,
    max)}``, two or more, ``along`` one of them. ``initial``: points of the initial design
    (default: five per variable, at most half the budget, at least three). ``batch``: points per
    later call. ``tolerance``: the stopping rule's widest band, as a fraction of ``along``'s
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
    grid = _CandidateGrid(bounds, along, seed)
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
                               "best_eff": state.best(_admissible(grid, state, result))})
        log(f"adaptive: {len(result.points)} points, widest threshold band {widest:.4g} "
            f"({state.widest_band:.1%} of the {along} range)")
        narrow_in_a_row = narrow_in_a_row + 1 if models and state.widest_band <= tolerance else 0
        if narrow_in_a_row >= 2:
            result.stop_reason = "tolerance"
            break
        if len(result.points) >= budget:
            result.stop_reason = "budget"
            break
        chosen = _choose(grid, state, models, result, min(batch, budget - len(result.points)), k_sigma)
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

class _ResponseModel:
    """A Gaussian process of one response on unit-cube inputs: ``margin(X) -> (mean - limit, latent std)``.

    ``y``: the response values, :data:`BEYOND_LIMIT` for censored ones. The model is of ``ln y``
    when every finite value and the limit are positive (``log_response``), of ``y`` otherwise; the
    columns ``log_columns`` (``(index, min, max)`` of a variable with a positive range) enter on a
    log scale, stretched back to [0, 1]. ``noise_sd``: the fitted scatter of one value about the
    mean, in the model's units (of ``ln y``: about the relative scatter)."""

    def __init__(self, X: np.ndarray, y: np.ndarray, limit: float, seed: int,
                 log_columns: Sequence[tuple[int, float, float]] = ()):
        beyond = y == BEYOND_LIMIT
        finite = y[~beyond]
        self.log_response = limit > 0 and bool(np.all(finite > 0))
        t = np.log(np.where(beyond, 1.0, y)) if self.log_response else np.where(beyond, 0.0, y)
        self.limit_t = math.log(limit) if self.log_response else limit
        if beyond.any():
            finite_t = t[~beyond]
            spread = float(np.ptp(finite_t)) if len(finite_t) >= 2 else 0.0
            top = max(self.limit_t, float(finite_t.max())) if len(finite_t) else self.limit_t
            t[beyond] = top + IMPUTE_MARGIN * (spread or abs(self.limit_t) or 1.0)
        self.X, self.t, self.log_columns = X, t, tuple(log_columns)
        self.offset = float(np.mean(self.t))
        self.scale = float(np.std(self.t)) or 1.0
        d = X.shape[1]
        kernel = (ConstantKernel(1.0, AMPLITUDE_BOUNDS)
                  * RBF(length_scale=np.full(d, 0.5), length_scale_bounds=LENGTH_SCALE_BOUNDS)
                  + WhiteKernel(noise_level=NOISE_START, noise_level_bounds=NOISE_BOUNDS))
        self.gp = GaussianProcessRegressor(kernel=kernel, alpha=JITTER, normalize_y=False,
                                           n_restarts_optimizer=RESTARTS, random_state=seed)
        with warnings.catch_warnings(), single_threaded_blas():
            warnings.simplefilter("ignore", ConvergenceWarning)
            self.gp.fit(self._inputs(X), (self.t - self.offset) / self.scale)
        self.noise_variance = float(self.gp.kernel_.k2.noise_level)  # of the normalised response

    @property
    def noise_sd(self) -> float:
        return self.scale * math.sqrt(self.noise_variance)

    def _inputs(self, X: np.ndarray) -> np.ndarray:
        """Unit-cube points as the Gaussian process sees them: ``log_columns`` on a log scale."""
        if not self.log_columns:
            return X
        Z = np.array(X, dtype=float)
        for j, lo, hi in self.log_columns:
            Z[:, j] = np.log((lo + Z[:, j] * (hi - lo)) / lo) / math.log(hi / lo)
        return Z

    def margin(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Mean ``(n,)`` of the (transformed) response minus the limit and the latent std ``(n,)``
        at unit-cube points ``X (n, d)``: positive margins lie beyond the limit."""
        with single_threaded_blas():
            mean, std = self.gp.predict(self._inputs(X), return_std=True)
        latent = np.sqrt(np.maximum(std ** 2 - self.noise_variance, 1e-18))
        return self.offset + self.scale * mean - self.limit_t, self.scale * latent

    def believing(self, X_new: np.ndarray) -> "_ResponseModel":
        """The same model conditioned on its own mean at ``X_new`` (hyperparameters fixed)."""
        margin, _ = self.margin(X_new)
        believer = copy.copy(self)
        believer.X, believer.t = np.vstack([self.X, X_new]), np.concatenate([self.t, margin + self.limit_t])
        believer.gp = GaussianProcessRegressor(kernel=self.gp.kernel_, alpha=JITTER, normalize_y=False, optimizer=None)
        with single_threaded_blas():
            believer.gp.fit(self._inputs(believer.X), (believer.t - self.offset) / self.scale)
        return believer


class _CandidateGrid:
    """Candidate points: lines along ``along`` (``ALONG_POINTS`` values) at a fixed set of values of
    the other variables. ``unit``: ``(n_fixed * ALONG_POINTS, d)`` unit-cube points, line by line."""

    def __init__(self, bounds: dict[str, tuple[float, float]], along: str, seed: int):
        names = list(bounds)
        self.column = names.index(along)
        others = len(names) - 1
        if others == 1:
            fixed = np.linspace(0.0, 1.0, FIXED_POINTS_1D).reshape(-1, 1)
        else:
            from scipy.stats import qmc

            fixed = qmc.Sobol(d=others, scramble=True, rng=np.random.default_rng(seed)).random(FIXED_POINTS_ND)
        self.n_fixed = len(fixed)
        self.along_unit = np.linspace(0.0, 1.0, ALONG_POINTS)
        unit = np.empty((self.n_fixed, ALONG_POINTS, len(names)))
        unit[:, :, self.column] = self.along_unit
        others_columns = [j for j in range(len(names)) if j != self.column]
        for k, j in enumerate(others_columns):
            unit[:, :, j] = fixed[:, k:k + 1]
        self.unit = unit.reshape(-1, len(names))

    def assess(self, models: dict, k_sigma: float) -> "_GridState":
        """Expected feasibility of the governing response, threshold band and admissible region on the grid."""
        shape = (self.n_fixed, ALONG_POINTS)
        if not models:
            return _GridState(np.zeros(shape), np.zeros(self.n_fixed, dtype=int) + ALONG_POINTS - 1, 1.0,
                              np.ones(self.n_fixed))
        low = np.full(self.n_fixed, np.inf)
        high = np.full(self.n_fixed, np.inf)
        governing = np.full(shape, -np.inf)
        eff = np.zeros(shape)
        for response, model in models.items():
            margin, std = model.margin(self.unit)
            margin, std = margin.reshape(shape), std.reshape(shape)
            low = np.minimum(low, _first_crossing(margin + k_sigma * std, self.along_unit))
            high = np.minimum(high, _first_crossing(margin - k_sigma * std, self.along_unit))
            relative = margin / model.scale
            wins = relative > governing
            governing = np.where(wins, relative, governing)
            eff = np.where(wins, _expected_feasibility(margin, std) / model.scale, eff)
        widths = np.minimum(high, 1.0) - np.minimum(low, 1.0)
        # the line's last index that can move the threshold: up to the first sure exceedance
        last = np.where(np.isfinite(high), np.ceil(np.minimum(high, 1.0) * (ALONG_POINTS - 1)),
                        ALONG_POINTS - 1).astype(int)
        return _GridState(eff, last, float(np.max(widths)), widths)


@dataclass
class _GridState:
    eff: np.ndarray  # (n_fixed, ALONG_POINTS) expected feasibility, in units of each response's scale
    last: np.ndarray  # (n_fixed,) last admissible along-index per line
    widest_band: float  # [-], fraction of the along range
    widths: np.ndarray  # (n_fixed,) band width per line [-]

    def best(self, admissible: np.ndarray) -> float | None:
        """The highest expected feasibility among the admissible candidates (None: none left)."""
        values = self.eff.reshape(-1)[admissible]
        return float(values.max()) if values.size else None


def _expected_feasibility(margin: np.ndarray, std: np.ndarray) -> np.ndarray:
    """EFF of Bichon et al. (2008) with epsilon = 2 std, for ``margin = mean - limit``."""
    eps = 2.0 * std
    t0 = -margin / std
    tm = (-eps - margin) / std
    tp = (eps - margin) / std
    return (margin * (2 * norm.cdf(t0) - norm.cdf(tm) - norm.cdf(tp))
            - std * (2 * norm.pdf(t0) - norm.pdf(tm) - norm.pdf(tp))
            + eps * (norm.cdf(tp) - norm.cdf(tm)))


def _first_crossing(excess: np.ndarray, along_unit: np.ndarray) -> np.ndarray:
    """Per row of ``excess (n_lines, n_along)``, the unit along-value of the first crossing of 0
    (linear between grid values; 0 when already >= 0 at the start, inf when never)."""
    reached = excess >= 0.0
    any_reached = reached.any(axis=1)
    i = np.argmax(reached, axis=1)
    out = np.full(len(excess), np.inf)
    rows = np.flatnonzero(any_reached)
    at_start = rows[i[rows] == 0]
    out[at_start] = along_unit[0]
    inside = rows[i[rows] > 0]
    j = i[inside]
    e0, e1 = excess[inside, j - 1], excess[inside, j]
    fraction = e0 / (e0 - e1)
    out[inside] = along_unit[j - 1] + fraction * (along_unit[j] - along_unit[j - 1])
    return out


def _admissible(grid: _CandidateGrid, state: _GridState, result: AdaptiveResult) -> np.ndarray:
    """Flat indices of the candidates that may be proposed: up to each line's first sure
    exceedance, not within MIN_DISTANCE of an evaluated point nor within FAILED_DISTANCE of a
    failed one."""
    index = np.arange(ALONG_POINTS)
    in_region = (index[None, :] <= state.last[:, None]).reshape(-1)
    taken = _to_unit(result.variables, np.array([[p[n] for n in result.variables] for p in result.points]))
    failed = np.array([all(_response_value(v, r) is None for r in result.limits) for v in result.values], dtype=bool)
    far = _far_from(grid.unit, taken) & _far_from(grid.unit, taken[failed], FAILED_DISTANCE)
    return np.flatnonzero(in_region & far)


def _far_from(candidates: np.ndarray, taken: np.ndarray, distance: float = MIN_DISTANCE) -> np.ndarray:
    """Which ``candidates (n, d)`` lie at least ``distance`` from every row of ``taken (m, d)`` (unit cube)."""
    if len(taken) == 0:
        return np.ones(len(candidates), dtype=bool)
    d2 = ((candidates[:, None, :] - taken[None, :, :]) ** 2).sum(axis=2)
    return d2.min(axis=1) >= distance ** 2


def _choose(grid: _CandidateGrid, state: _GridState, models: dict, result: AdaptiveResult,
            count: int, k_sigma: float) -> list[Point]:
    """``count`` points of highest expected feasibility, one by one on Kriging-believer posteriors; space-filling
    (farthest from every evaluated point) while no response model can be fitted."""
    chosen_unit: list[np.ndarray] = []
    for _ in range(count):
        admissible = _admissible(grid, state, result)
        if chosen_unit:
            admissible = admissible[_far_from(grid.unit[admissible], np.array(chosen_unit))]
        if admissible.size == 0:
            break
        if models:
            best = admissible[int(np.argmax(state.eff.reshape(-1)[admissible]))]
        else:
            taken = _to_unit(result.variables, np.array([[p[n] for n in result.variables] for p in result.points]))
            taken = np.vstack([taken, *chosen_unit]) if chosen_unit else taken
            d2 = ((grid.unit[admissible][:, None, :] - taken[None, :, :]) ** 2).sum(axis=2).min(axis=1)
            best = admissible[int(np.argmax(d2))]
        chosen_unit.append(grid.unit[best])
        if models and len(chosen_unit) < count:
            models = {r: m.believing(grid.unit[best][None, :]) for r, m in models.items()}
            state = grid.assess(models, k_sigma)
    return [_from_unit(result.variables, u) for u in chosen_unit]


def _fit_models(result: AdaptiveResult, seed: int) -> dict[str, _ResponseModel]:
    """A model per response with enough distinct finite (or censored) values; others are left out."""
    names = list(result.variables)
    lo, hi = result.variables[result.along]
    log_columns = [(names.index(result.along), lo, hi)] if lo > 0 else []
    models = {}
    for response, limit in result.limits.items():
        X, y = [], []
        for point, value in zip(result.points, result.values):
            v = _response_value(value, response)
            if v is not None:
                X.append([point[n] for n in names])
                y.append(v)
        y_arr = np.array(y, dtype=float)
        if len(y_arr) < MIN_FIT_POINTS or len(set(y_arr.tolist())) < 2:
            continue
        models[response] = _ResponseModel(_to_unit(result.variables, np.array(X)), y_arr, limit, seed, log_columns)
    return models


def _response_value(value, response: str) -> float | None:
    """One response's value of an evaluation result: a float, BEYOND_LIMIT, or None (failed)."""
    if isinstance(value, Mapping):
        value = value.get(response)
    if value is None:
        return None
    v = float(value)
    if math.isnan(v):
        return None
    return BEYOND_LIMIT if v == math.inf else v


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
    return [_from_unit(bounds, u) for u in unit]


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


def _to_unit(bounds: dict[str, tuple[float, float]], X: np.ndarray) -> np.ndarray:
    """Points ``(n, d)`` in the variables' units -> the unit cube."""
    lo = np.array([b[0] for b in bounds.values()])
    hi = np.array([b[1] for b in bounds.values()])
    return (np.asarray(X, dtype=float).reshape(-1, len(bounds)) - lo) / (hi - lo)


def _from_unit(bounds: dict[str, tuple[float, float]], unit_row: np.ndarray) -> Point:
    return {name: round_value(lo + u * (hi - lo)) for (name, (lo, hi)), u in zip(bounds.items(), unit_row)}


def _as_value(result, lower_bound: float) -> float | None:
    """A study.surrogates.thresholds result in this module's convention: None when not reached in the range,
    the lower bound when already reached there."""
    if result.status == ABOVE_STUDIED_RANGE:
        return None
    if result.status == BELOW_STUDIED_RANGE:
        return float(lower_bound)
    return result.speed_kmh


def _sort_key(value: float | None) -> float:
    return math.inf if value is None else value
