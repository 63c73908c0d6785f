"""Checks shared by the surrogate estimators: training and prediction inputs, duplicates, scaling.

Shapes: ``X`` is ``(n_points, n_inputs)``, ``y`` is ``(n_points,)``. Units are those of the study
table's columns (e.g. km/h, m^3, m); the estimators scale inputs to [0, 1] internally, so units
only matter to the caller.

Documented behaviour for degenerate training data (every estimator, through
:func:`check_training_data`):

- NaN or infinity in ``X`` or ``y``: ``ValueError`` naming the row and column (0-based).
- fewer distinct points than the model needs: ``ValueError`` stating both numbers.
- a constant response: ``ValueError("constant response ...")`` -- R^2 and Q^2 would be 0/0 and any
  model choice meaningless, so no model is returned at all.
- a constant input column: ``ValueError`` -- the design does not span that variable.
- duplicate input points: averaged into one point (their responses' mean) with a
  :class:`DuplicatePointsWarning`. A deterministic simulation repeated at the same inputs carries
  no new information, and duplicates would make leave-one-out scores optimistic and interpolating
  models singular.
"""
from __future__ import annotations

import warnings

import numpy as np
from sklearn.preprocessing import MinMaxScaler
from threadpoolctl import threadpool_limits


class DuplicatePointsWarning(UserWarning):
    """Duplicate input points were found and averaged."""


def check_training_data(X, y, min_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Validate training data; return float arrays ``X (n, d)`` and ``y (n,)`` without duplicates.

    ``min_points`` is the least number of distinct points the calling model needs. Raises
    ``ValueError`` as documented in the module docstring.
    """
    X = np.asarray(X, dtype=float)
    y = np.asarray(y, dtype=float)
    if X.ndim == 1:
        X = X.reshape(-1, 1)
    if X.ndim != 2:
        raise ValueError(f"X must be 2-D (n_points, n_inputs), got shape {X.shape}")
    if y.ndim == 2 and y.shape[1] == 1:
        y = y[:, 0]
    if y.ndim != 1:
        raise ValueError(f"y must be 1-D (one response per model), got shape {y.shape}")
    if len(X) != len(y):
        raise ValueError(f"X has {len(X)} rows but y has {len(y)}")
    _reject_non_finite(X, "X")
    _reject_non_finite(y.reshape(-1, 1), "y")
    X, y = average_duplicates(X, y)
    if len(X) < min_points:
        raise ValueError(f"too few points: {len(X)} distinct points, this model needs at least {min_points}")
    if np.ptp(y) == 0.0:
        raise ValueError(f"constant response: every y equals {y[0]!r}; there is nothing to fit")
    flat = np.flatnonzero(np.ptp(X, axis=0) == 0.0)
    if flat.size:
        raise ValueError(f"input column {int(flat[0])} is constant ({X[0, flat[0]]!r}); the design does not span it")
    return X, y


def check_prediction_input(X, n_inputs: int) -> np.ndarray:
    """Validate points to predict at; return a float array ``(n, n_inputs)``."""
    X = np.asarray(X, dtype=float)
    if X.ndim == 1:
        X = X.reshape(-1, n_inputs) if n_inputs > 1 else X.reshape(-1, 1)
    if X.ndim != 2 or X.shape[1] != n_inputs:
        raise ValueError(f"X must have shape (n_points, {n_inputs}), got {X.shape}")
    _reject_non_finite(X, "X")
    return X


def average_duplicates(X: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Merge rows of ``X`` that are exactly equal, averaging their ``y``; warn when any were found.

    Row order of the first occurrences is kept, so results do not depend on sorting.
    """
    unique, first, inverse = np.unique(X, axis=0, return_index=True, return_inverse=True)
    if len(unique) == len(X):
        return X, y
    inverse = inverse.reshape(-1)
    sums = np.bincount(inverse, weights=y, minlength=len(unique))
    counts = np.bincount(inverse, minlength=len(unique))
    order = np.argsort(first)
    warnings.warn(f"{len(X) - len(unique)} duplicate input point(s) averaged into their first occurrence",
                  DuplicatePointsWarning, stacklevel=2)
    return unique[order], (sums / counts)[order]


def unit_scaler(X: np.ndarray) -> MinMaxScaler:
    """A scaler mapping the training points' min..max of each input to 0..1."""
    return MinMaxScaler().fit(X)


def single_threaded_blas():
    """Context limiting BLAS to one thread: surrogate matrices are tens of rows, where thread
    start-up costs more than it gains (a 40 x 40 ``eigh`` or GP fit runs about 5x faster)."""
    return threadpool_limits(limits=1, user_api="blas")


def _reject_non_finite(A: np.ndarray, name: str) -> None:
    bad = np.argwhere(~np.isfinite(A))
    if bad.size:
        row, col = (int(v) for v in bad[0])
        where = f"row {row}, column {col}" if name == "X" else f"row {row}"
        raise ValueError(f"{name} has a non-finite value ({A[row, col]!r}) at {where} "
                         f"({len(bad)} non-finite value(s) in all)")
