"""Threshold speeds from fitted surrogates: ride-limited speeds on roads, rated speeds over obstacles.

A threshold speed is the lowest speed in the studied range at which a response first reaches its
limit: a grid scan over the range finds the first grid cell where it does, ``scipy.optimize.brentq``
refines the crossing inside that cell. Surrogates are never extrapolated: a limit not reached in
the range is reported as ``"above_studied_range"`` with the range's top speed (a lower bound on the
true threshold), a limit already exceeded at the lowest speed as ``"below_studied_range"`` with no
speed (no studied speed is admissible). A crossing that goes up and back down within one grid cell
(``(max - min) / (n_grid - 1)`` wide) is not seen.

Speeds are in km/h. Models are fitted estimators with ``predict(X)`` (and, for a std band,
``predict(X, return_std=True)``) whose input columns are named by ``input_names``, e.g.
``("speed_kmh", "gd_n0_m3")``: the column order is always given, never assumed.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Callable, Sequence

import numpy as np
from scipy.optimize import brentq

from study.metrics.shock import SHOCK_LIMIT_MPS2
from study.shared.responses import RIDE_THRESHOLDS

WITHIN_RANGE = "within_range"
ABOVE_STUDIED_RANGE = "above_studied_range"
BELOW_STUDIED_RANGE = "below_studied_range"

SpeedFunction = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class ThresholdResult:
    """Where a response reaches ``limit`` along speed.

    ``speed_kmh``: the crossing (within_range), the range's top speed (above_studied_range) or None
    (below_studied_range). ``speed_low_kmh``/``speed_high_kmh``: an uncertainty band, the crossings
    of the upper and lower envelope clipped to the studied range; None when no band was asked for
    or the model has no predictive std.
    """

    speed_kmh: float | None
    status: str
    limit: float
    speed_low_kmh: float | None = None
    speed_high_kmh: float | None = None


@dataclass(frozen=True)
class RideLimitRow:
    """Threshold speeds of each ride index on one road, and the ride-limited speed (the lowest).

    ``limiting_index`` names the response that sets it (None when no index reaches its limit in the
    studied range). ``speed_kmh``/``status`` follow :class:`ThresholdResult`; the band is the
    lowest of the indices' bands.
    """

    roughness: float
    by_index: dict[str, ThresholdResult]
    speed_kmh: float | None
    status: str
    limiting_index: str | None
    speed_low_kmh: float | None = None
    speed_high_kmh: float | None = None


@dataclass(frozen=True)
class ObstacleRow:
    """The speed at which the shock response reaches its limit for one obstacle size (trench width, wall or
    obstacle height)."""

    size: float
    result: ThresholdResult


def threshold_speed(predict_fn: SpeedFunction, speed_range_kmh: tuple[float, float], limit: float,
                    n_grid: int = 400, *, std_fn: SpeedFunction | None = None, k_sigma: float = 2.0,
                    ensemble_fns: Sequence[SpeedFunction] = ()) -> ThresholdResult:
    """The lowest speed in ``speed_range_kmh = (min, max)`` where ``predict_fn`` reaches ``limit``.

    ``predict_fn`` maps speeds ``(n,)`` in km/h to responses ``(n,)``. An optional band comes from
    either ``std_fn`` (same signature, a predictive std: envelopes ``predict +- k_sigma * std``) or
    ``ensemble_fns`` (e.g. cross-validation fold models: the range of their threshold speeds).
    The crossing is refined to brentq's default tolerance (about 1e-12 km/h).
    """
    if std_fn is not None and ensemble_fns:
        raise ValueError("give either std_fn or ensemble_fns for the band, not both")
    speed_min, speed_max = (float(v) for v in speed_range_kmh)
    if not speed_min < speed_max:
        raise ValueError(f"speed range must be increasing, got {speed_range_kmh}")
    if n_grid < 2:
        raise ValueError(f"n_grid must be at least 2, not {n_grid}")
    speeds = np.linspace(speed_min, speed_max, n_grid)
    speed, status = _first_crossing(predict_fn, speeds, limit)
    low = high = None
    if std_fn is not None:
        std = np.asarray(std_fn(speeds), dtype=float)
        if np.all(np.isfinite(std)):
            low = _clipped_crossing(lambda v: predict_fn(v) + k_sigma * std_fn(v), speeds, limit)
            high = _clipped_crossing(lambda v: predict_fn(v) - k_sigma * std_fn(v), speeds, limit)
    elif ensemble_fns:
        member_speeds = [_clipped_crossing(fn, speeds, limit) for fn in ensemble_fns]
        low, high = min(member_speeds), max(member_speeds)
    return ThresholdResult(speed, status, float(limit), low, high)


def ride_limited_speeds(models: dict, roughness_values: Sequence[float], speed_range: tuple[float, float],
                        thresholds: dict[str, float] | None = None, *, input_names: Sequence[str],
                        speed_input: str = "speed_kmh", n_grid: int = 400, k_sigma: float | None = None,
                        ensembles: dict[str, Sequence] | None = None) -> list[RideLimitRow]:
    """Per road roughness, each index's threshold speed and the ride-limited speed (the lowest).

    ``models``: response name -> fitted model of ``(speed, roughness)`` in the column order
    ``input_names`` (two names, one of them ``speed_input``). ``thresholds``: response -> limit
    (default :data:`RIDE_THRESHOLDS`); every one needs a model. Bands: ``k_sigma`` uses the models'
    predictive std, ``ensembles`` (response -> fitted fold models) the spread of an ensemble.
    Several indices below the studied range: the first in ``thresholds`` order is named limiting.
    """
    thresholds = dict(RIDE_THRESHOLDS if thresholds is None else thresholds)
    missing = [name for name in thresholds if name not in models]
    if missing:
        raise ValueError(f"no model for threshold response(s) {missing}; models are {sorted(models)}")
    return [_ride_limit(float(roughness), by_index, float(speed_range[1]))
            for roughness, by_index in zip(roughness_values, companion_speeds(
                models, roughness_values, speed_range, thresholds, input_names=input_names, speed_input=speed_input,
                n_grid=n_grid, k_sigma=k_sigma, ensembles=ensembles))]


def companion_speeds(models: dict, roughness_values: Sequence[float], speed_range: tuple[float, float],
                     thresholds: dict[str, float], *, input_names: Sequence[str], speed_input: str = "speed_kmh",
                     n_grid: int = 400, k_sigma: float | None = None,
                     ensembles: dict[str, Sequence] | None = None) -> list[dict[str, ThresholdResult]]:
    """Per road roughness, the threshold speed of each response in ``thresholds`` (response -> limit,
    each with a model in ``models``) on its own: what :func:`ride_limited_speeds` takes the lowest
    of, and the speeds shown beside it without entering it (a companion such as the driver's 6 W
    absorbed power). Same inputs and bands as :func:`ride_limited_speeds`."""
    return [{name: _model_threshold(models[name], float(roughness), speed_range, limit, input_names, speed_input,
                                    n_grid, k_sigma, (ensembles or {}).get(name, ()))
             for name, limit in thresholds.items()} for roughness in roughness_values]


def obstacle_rated_speeds(model, sizes: Sequence[float], speed_range: tuple[float, float],
                          limit: float = SHOCK_LIMIT_MPS2, *, input_names: Sequence[str],
                          speed_input: str = "speed_kmh", n_grid: int = 400, k_sigma: float | None = None,
                          ensemble: Sequence = ()) -> list[ObstacleRow]:
    """Per obstacle size (m: trench width, wall or obstacle height), the speed at which the shock response
    reaches ``limit``.

    ``model`` is a fitted y5 model of ``(speed, size)`` in the column order ``input_names``.
    """
    return [ObstacleRow(float(size), _model_threshold(model, float(size), speed_range, limit, input_names,
                                                      speed_input, n_grid, k_sigma, ensemble))
            for size in sizes]


def ride_document(rows: Sequence[RideLimitRow], roughness_name: str = "gd_n0_m3",
                  companions: Sequence[dict[str, ThresholdResult]] | None = None) -> dict:
    """``thresholds.json`` of a road study, in the shape the report reads: ``kind``,
    ``roughness_name`` and per row the roughness, ``limits`` (index -> threshold result),
    ``ride_limited_speed_kmh``, ``status``, ``limiting_index`` and the band; with ``companions``
    (one :func:`companion_speeds` entry per row) also ``companions`` (response -> threshold result,
    speeds beside the ride-limited one, not part of it)."""
    document = {"kind": "ride", "roughness_name": roughness_name, "rows": [
        {roughness_name: row.roughness, "limits": {name: asdict(r) for name, r in row.by_index.items()},
         "ride_limited_speed_kmh": row.speed_kmh, "status": row.status, "limiting_index": row.limiting_index,
         "speed_low_kmh": row.speed_low_kmh, "speed_high_kmh": row.speed_high_kmh}
        for row in rows]}
    if companions is not None:
        if len(companions) != len(rows):
            raise ValueError(f"{len(companions)} companion entries for {len(rows)} rows")
        for row, entry in zip(document["rows"], companions):
            row["companions"] = {name: asdict(r) for name, r in entry.items()}
    return document


def obstacle_document(rows: Sequence[ObstacleRow], size_name: str, limit_mps2: float = SHOCK_LIMIT_MPS2) -> dict:
    """``thresholds.json`` of an obstacle study: ``kind``, ``size_name``, ``limit_mps2`` and per
    row the size with its threshold result."""
    return {"kind": "obstacle", "size_name": size_name, "limit_mps2": limit_mps2,
            "rows": [{size_name: row.size, **asdict(row.result)} for row in rows]}


def speeds_by_model(fits: dict, document_fn: Callable[[dict], dict]) -> dict[str, list[dict]]:
    """The threshold rows of every surrogate, not only the selected one: per model name (in the
    order of the first response's ``models``), ``document_fn({response: that model})["rows"]``.

    ``fits``: response -> :func:`~study.surrogates.selection.fit_all` result (``models``: name ->
    fitted model). ``document_fn`` builds a thresholds document from one model per response (e.g.
    :func:`ride_document` of :func:`ride_limited_speeds`, without a band). A model name missing for
    one of the responses is left out.
    """
    names = list(next(iter(fits.values()))["models"]) if fits else []
    return {name: document_fn({r: fit["models"][name] for r, fit in fits.items()})["rows"]
            for name in names if all(name in fit["models"] for fit in fits.values())}


def _model_threshold(model, other_value: float, speed_range, limit: float, input_names, speed_input: str,
                     n_grid: int, k_sigma: float | None, ensemble: Sequence) -> ThresholdResult:
    """Threshold speed of a two-input model with its non-speed input held at ``other_value``."""
    names = list(input_names)
    if len(names) != 2 or speed_input not in names:
        raise ValueError(f"input_names must be two names including {speed_input!r}, got {names}")
    speed_column = names.index(speed_input)

    def points(speeds: np.ndarray) -> np.ndarray:
        X = np.full((len(speeds), 2), other_value)
        X[:, speed_column] = speeds
        return X

    def along(fitted) -> SpeedFunction:
        return lambda speeds: np.asarray(fitted.predict(points(np.atleast_1d(speeds))))

    def std_along(speeds):
        return np.asarray(model.predict(points(np.atleast_1d(speeds)), return_std=True)[1])

    # an ensemble, when given, is the band; otherwise the model's own predictive std
    band = {"ensemble_fns": [along(member) for member in ensemble]}
    if k_sigma is not None and not ensemble:
        band = {"std_fn": std_along, "k_sigma": k_sigma}
    return threshold_speed(along(model), speed_range, limit, n_grid, **band)


def _ride_limit(roughness: float, by_index: dict[str, ThresholdResult], speed_max: float) -> RideLimitRow:
    below = [name for name, r in by_index.items() if r.status == BELOW_STUDIED_RANGE]
    within = [name for name, r in by_index.items() if r.status == WITHIN_RANGE]
    if below:
        limiting, speed, status = below[0], None, BELOW_STUDIED_RANGE
    elif within:
        limiting = min(within, key=lambda name: by_index[name].speed_kmh)
        speed, status = by_index[limiting].speed_kmh, WITHIN_RANGE
    else:
        limiting, speed, status = None, speed_max, ABOVE_STUDIED_RANGE
    return RideLimitRow(roughness, by_index, speed, status, limiting,
                        _lowest([r.speed_low_kmh for r in by_index.values()]),
                        _lowest([r.speed_high_kmh for r in by_index.values()]))


def _lowest(values: list[float | None]) -> float | None:
    return None if any(v is None for v in values) else min(values)


def _first_crossing(fn: SpeedFunction, speeds: np.ndarray, limit: float) -> tuple[float | None, str]:
    """(speed, status) of the first grid cell where ``fn`` reaches ``limit``, refined by brentq."""
    excess = np.asarray(fn(speeds), dtype=float) - limit
    if excess.shape != speeds.shape:
        raise ValueError(f"the speed function returned shape {excess.shape} for {speeds.shape} speeds")
    if not np.all(np.isfinite(excess)):
        raise ValueError("the speed function returned NaN or infinity inside the speed range")
    reached = np.flatnonzero(excess >= 0.0)
    if reached.size == 0:
        return float(speeds[-1]), ABOVE_STUDIED_RANGE
    i = int(reached[0])
    if i == 0:
        return None, BELOW_STUDIED_RANGE
    if excess[i] == 0.0:
        return float(speeds[i]), WITHIN_RANGE
    root = brentq(lambda v: float(np.asarray(fn(np.array([v])))[0]) - limit, speeds[i - 1], speeds[i])
    return float(root), WITHIN_RANGE


def _clipped_crossing(fn: SpeedFunction, speeds: np.ndarray, limit: float) -> float:
    """The crossing speed of ``fn``, or the range end it lies beyond."""
    speed, status = _first_crossing(fn, speeds, limit)
    return float(speeds[0]) if status == BELOW_STUDIED_RANGE else speed
