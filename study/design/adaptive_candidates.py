"""Where the adaptive threshold design looks next (:mod:`study.design.adaptive`, step 3).

:class:`CandidateGrid`: lines of candidates along ``along`` at fixed values of the other variables;
:meth:`CandidateGrid.assess` gives on it the expected feasibility (EFF) of the governing response,
the threshold band and the admissible region (:class:`GridState`); :func:`admissible_indices` leaves
out the candidates beyond the first sure exceedance and those near evaluated or failed points;
:func:`choose` picks a batch on Kriging-believer posteriors.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy.stats import norm

from study.design.adaptive_model import Point, from_unit, response_value, to_unit

if TYPE_CHECKING:
    from study.design.adaptive_result import AdaptiveResult

#: Least unit-cube distance between a proposed point and any evaluated point [-].
MIN_DISTANCE = 0.02
#: Least unit-cube distance between a proposed point and a failed one: a failure (a solver that
#: diverged) tends to repeat nearby, so the design looks elsewhere rather than failing again [-].
FAILED_DISTANCE = 0.1
#: Grid of the other variables: points of a 1-D grid, or of a scrambled Sobol set in 2 and more dimensions.
FIXED_POINTS_1D = 41
FIXED_POINTS_ND = 256
#: Values of ``along`` per candidate line (equally spaced, ends included).
ALONG_POINTS = 101


class CandidateGrid:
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

    def assess(self, models: dict, k_sigma: float) -> "GridState":
        """Expected feasibility of the governing response, threshold band and admissible region on the grid."""
        shape = (self.n_fixed, ALONG_POINTS)
        if not models:
            return GridState(np.zeros(shape), np.zeros(self.n_fixed, dtype=int) + ALONG_POINTS - 1, 1.0,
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
        return GridState(eff, last, float(np.max(widths)), widths)


@dataclass
class GridState:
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


def admissible_indices(grid: CandidateGrid, state: GridState, result: AdaptiveResult) -> np.ndarray:
    """Flat indices of the candidates that may be proposed: up to each line's first sure
    exceedance, not within MIN_DISTANCE of an evaluated point nor within FAILED_DISTANCE of a
    failed one."""
    index = np.arange(ALONG_POINTS)
    in_region = (index[None, :] <= state.last[:, None]).reshape(-1)
    taken = to_unit(result.variables, np.array([[p[n] for n in result.variables] for p in result.points]))
    failed = np.array([all(response_value(v, r) is None for r in result.limits) for v in result.values], dtype=bool)
    far = _far_from(grid.unit, taken) & _far_from(grid.unit, taken[failed], FAILED_DISTANCE)
    return np.flatnonzero(in_region & far)


def _far_from(candidates: np.ndarray, taken: np.ndarray, distance: float = MIN_DISTANCE) -> np.ndarray:
    """Which ``candidates (n, d)`` lie at least ``distance`` from every row of ``taken (m, d)`` (unit cube)."""
    if len(taken) == 0:
        return np.ones(len(candidates), dtype=bool)
    d2 = ((candidates[:, None, :] - taken[None, :, :]) ** 2).sum(axis=2)
    return d2.min(axis=1) >= distance ** 2


def choose(grid: CandidateGrid, state: GridState, models: dict, result: AdaptiveResult,
            count: int, k_sigma: float) -> list[Point]:
    """``count`` points of highest expected feasibility, one by one on Kriging-believer posteriors; space-filling
    (farthest from every evaluated point) while no response model can be fitted."""
    chosen_unit: list[np.ndarray] = []
    for _ in range(count):
        admissible = admissible_indices(grid, state, result)
        if chosen_unit:
            admissible = admissible[_far_from(grid.unit[admissible], np.array(chosen_unit))]
        if admissible.size == 0:
            break
        if models:
            best = admissible[int(np.argmax(state.eff.reshape(-1)[admissible]))]
        else:
            taken = to_unit(result.variables, np.array([[p[n] for n in result.variables] for p in result.points]))
            taken = np.vstack([taken, *chosen_unit]) if chosen_unit else taken
            d2 = ((grid.unit[admissible][:, None, :] - taken[None, :, :]) ** 2).sum(axis=2).min(axis=1)
            best = admissible[int(np.argmax(d2))]
        chosen_unit.append(grid.unit[best])
        if models and len(chosen_unit) < count:
            models = {r: m.believing(grid.unit[best][None, :]) for r, m in models.items()}
            state = grid.assess(models, k_sigma)
    return [from_unit(result.variables, u) for u in chosen_unit]
