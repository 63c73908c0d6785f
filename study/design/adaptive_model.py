"""The response model of the adaptive threshold design (:mod:`study.design.adaptive`, step 2).

:class:`ResponseModel`: a Gaussian process of one response on unit-cube inputs, of ``ln y`` when
every finite value and the limit are positive, ``along`` on a log scale when its range is positive,
with a fitted noise variance; :meth:`ResponseModel.believing` conditions it on its own mean (the
Kriging believer of a batch). Also what every part of the design shares: a point (:data:`Point`),
the value of a point beyond the limit (:data:`BEYOND_LIMIT`), one response's value of an evaluation
(:func:`response_value`) and the unit cube of the variables (:func:`to_unit`, :func:`from_unit`).
"""
from __future__ import annotations

import copy
import math
import warnings
from typing import Mapping, Sequence

import numpy as np
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

from study.design.points import round_value
from study.surrogates.data import single_threaded_blas
from study.surrogates.kriging import AMPLITUDE_BOUNDS, JITTER, LENGTH_SCALE_BOUNDS

#: The value ``evaluate`` returns for a point known to lie beyond the limit without a response value.
BEYOND_LIMIT = math.inf
#: Censored "beyond the limit" values enter the model this fraction of the response spread beyond the limit.
IMPUTE_MARGIN = 0.25
#: Bounds of the fitted noise variance, relative to the variance of the values the model is fitted
#: on: from a noise-free simulation (1e-8, the floor of study.surrogates.kriging's nugget) to noise as
#: large as the whole spread; and where the first optimiser start puts it (an sd a tenth of theirs).
NOISE_BOUNDS = (1e-8, 1.0)
NOISE_START = 1e-2
#: Random restarts of the likelihood optimiser beyond the first, per fit.
RESTARTS = 4

Point = dict[str, float]


class ResponseModel:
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

    def believing(self, X_new: np.ndarray) -> "ResponseModel":
        """The same model conditioned on its own mean at ``X_new`` (hyperparameters fixed)."""
        margin, _ = self.margin(X_new)
        believer = copy.copy(self)
        believer.X, believer.t = np.vstack([self.X, X_new]), np.concatenate([self.t, margin + self.limit_t])
        believer.gp = GaussianProcessRegressor(kernel=self.gp.kernel_, alpha=JITTER, normalize_y=False, optimizer=None)
        with single_threaded_blas():
            believer.gp.fit(self._inputs(believer.X), (believer.t - self.offset) / self.scale)
        return believer


def response_value(value, response: str) -> float | None:
    """One response's value of an evaluation result: a float, BEYOND_LIMIT, or None (failed)."""
    if isinstance(value, Mapping):
        value = value.get(response)
    if value is None:
        return None
    v = float(value)
    if math.isnan(v):
        return None
    return BEYOND_LIMIT if v == math.inf else v


def to_unit(bounds: dict[str, tuple[float, float]], X: np.ndarray) -> np.ndarray:
    """Points ``(n, d)`` in the variables' units -> the unit cube."""
    lo = np.array([b[0] for b in bounds.values()])
    hi = np.array([b[1] for b in bounds.values()])
    return (np.asarray(X, dtype=float).reshape(-1, len(bounds)) - lo) / (hi - lo)


def from_unit(bounds: dict[str, tuple[float, float]], unit_row: np.ndarray) -> Point:
    return {name: round_value(lo + u * (hi - lo)) for (name, (lo, hi)), u in zip(bounds.items(), unit_row)}
