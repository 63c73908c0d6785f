"""What an adaptive threshold design gives (:mod:`study.design.adaptive`): points, models, thresholds.

:class:`AdaptiveResult`: every evaluated point in the order chosen, its value and batch, the history
of the fits and the final models; it answers the threshold, its band and limiting response at any
value of the other variables (:class:`Threshold`), and the curve of a two-variable design.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from study.design.adaptive_candidates import FIXED_POINTS_1D
from study.design.adaptive_model import Point, ResponseModel, to_unit
from study.design.points import round_value
from study.surrogates.thresholds import ABOVE_STUDIED_RANGE, BELOW_STUDIED_RANGE, threshold_speed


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
            return to_unit(self.variables, X)

        def envelope(model: ResponseModel, sign: float):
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
