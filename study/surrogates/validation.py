"""Accuracy of a surrogate: R^2, RMSE and relative RMSE on held-out points, and cross-validated Q^2.

All measures take ``y`` and ``yhat`` of shape ``(n,)`` in the response's unit. Interpolating models
(Kriging, an RBF network with a centre per point) have near-zero training error, so only held-out
(test) or cross-validated (Q^2) numbers compare models fairly.

Undefined measures are NaN, never a number that looks valid: R^2 and Q^2 when the observed values
are constant, ``rmse_over_mean`` when their mean is 0, ``mean_relative`` when any observed value is 0.
"""
from __future__ import annotations

import numpy as np
from sklearn.base import clone
from sklearn.model_selection import KFold, LeaveOneOut, cross_val_predict

from study.surrogates.data import check_training_data

#: The relative-RMSE formulas on offer (the paper's own is lost), name -> formula as printed.
REL_RMSE_FORMULAS = {
    "rmse_over_mean": "sqrt(mean((y - yhat)^2)) / mean(y)",
    "mean_relative": "sqrt(mean(((y - yhat) / y)^2))",
}


def r2(y, yhat) -> float:
    """Coefficient of determination ``1 - sum (y - yhat)^2 / sum (y - mean y)^2``; NaN if y is constant."""
    y, yhat = _pair(y, yhat)
    total = np.sum((y - y.mean()) ** 2)
    if total == 0.0:
        return float("nan")
    return float(1.0 - np.sum((y - yhat) ** 2) / total)


def rmse(y, yhat) -> float:
    """Root mean squared error, in the unit of y."""
    y, yhat = _pair(y, yhat)
    return float(np.sqrt(np.mean((y - yhat) ** 2)))


def rel_rmse(y, yhat, formula: str = "rmse_over_mean") -> float:
    """Relative RMSE (dimensionless) by the named ``formula``, one of :data:`REL_RMSE_FORMULAS`."""
    _require_formula(formula)
    y, yhat = _pair(y, yhat)
    if formula == "rmse_over_mean":
        mean = y.mean()
        return float(rmse(y, yhat) / mean) if mean != 0.0 else float("nan")
    if np.any(y == 0.0):
        return float("nan")
    return float(np.sqrt(np.mean(((y - yhat) / y) ** 2)))


def loo_predict(model, X, y) -> np.ndarray:
    """Leave-one-out predictions ``(n,)``: each from a clone of ``model`` fitted without that point."""
    return cross_val_predict(clone(model), X, y, cv=LeaveOneOut())


def q2_loo(model, X, y) -> float:
    """Leave-one-out Q^2: R^2 of :func:`loo_predict` against ``y``."""
    return r2(y, loo_predict(model, X, y))


def q2_kfold(model, X, y, kfold: int = 5, seed: int = 0) -> float:
    """``kfold``-fold Q^2 with shuffled, seeded folds."""
    return r2(y, cross_val_predict(clone(model), X, y, cv=KFold(kfold, shuffle=True, random_state=seed)))


def fold_models(model, X, y, kfold: int = 5, seed: int = 0) -> list:
    """Clones of ``model`` fitted on each ``kfold`` training split: an ensemble whose spread is an
    uncertainty band for models without a predictive std (e.g. the RBF network)."""
    X = np.asarray(X, dtype=float)
    y = np.asarray(y, dtype=float)
    splits = KFold(kfold, shuffle=True, random_state=seed).split(X)
    return [clone(model).fit(X[train], y[train]) for train, _ in splits]


def evaluate(model, X_train, y_train, X_test=None, y_test=None, kfold: int = 5,
             rel_rmse_formula: str = "rmse_over_mean", seed: int = 0) -> dict:
    """Fit ``model`` in place on the training data and measure it.

    Returns ``r2``, ``rel_rmse``, ``rmse`` on the test points (None without a test set),
    ``q2_loo``, ``q2_kfold`` and ``rmse_loo`` on the training points, ``n_train``, ``n_test`` and
    ``rel_rmse_formula`` (its name). The training data are checked first as every estimator checks
    them (:func:`~study.surrogates.data.check_training_data`), so duplicates are averaged once.
    """
    _require_formula(rel_rmse_formula)
    X_train, y_train = check_training_data(X_train, y_train, min_points=1)
    model.fit(X_train, y_train)
    loo_prediction = loo_predict(model, X_train, y_train)
    result = {
        "r2": None, "rel_rmse": None, "rmse": None,
        "q2_loo": r2(y_train, loo_prediction),
        "q2_kfold": q2_kfold(model, X_train, y_train, kfold=kfold, seed=seed),
        "rmse_loo": rmse(y_train, loo_prediction),
        "n_train": len(y_train), "n_test": 0, "rel_rmse_formula": rel_rmse_formula,
    }
    if X_test is not None and y_test is not None:
        y_test = np.asarray(y_test, dtype=float).reshape(-1)
        bad = np.flatnonzero(~np.isfinite(y_test))
        if bad.size:
            raise ValueError(f"y_test has a non-finite value ({y_test[bad[0]]!r}) at row {int(bad[0])}")
        prediction = model.predict(X_test)
        result.update(r2=r2(y_test, prediction), rmse=rmse(y_test, prediction),
                      rel_rmse=rel_rmse(y_test, prediction, rel_rmse_formula), n_test=len(y_test))
    return result


def _require_formula(name: str) -> None:
    if name not in REL_RMSE_FORMULAS:
        raise ValueError(f"unknown relative-RMSE formula {name!r}; choose one of {sorted(REL_RMSE_FORMULAS)}")


def _pair(y, yhat) -> tuple[np.ndarray, np.ndarray]:
    y = np.asarray(y, dtype=float).reshape(-1)
    yhat = np.asarray(yhat, dtype=float).reshape(-1)
    if y.shape != yhat.shape:
        raise ValueError(f"y has {y.size} values but yhat has {yhat.size}")
    if y.size == 0:
        raise ValueError("no values to compare")
    return y, yhat
