"""Accuracy measures: R^2, RMSE, the named relative-RMSE formulas, Q^2, evaluate(), surface_grid()."""
import math

import numpy as np
import pytest
from scipy.stats import qmc

from study.surrogates.prsm import ResponseSurface
from study.surrogates.rbfnn import RBFNetwork
from study.surrogates.selection import min_training_points
from study.surrogates.surface import surface_grid
from study.surrogates.validation import (REL_RMSE_FORMULAS, evaluate, fold_models, q2_kfold, q2_loo, r2,
                                         rel_rmse, rmse)

Y = np.array([1.0, 2.0, 4.0])
YHAT = np.array([1.1, 1.8, 4.2])


def test_r2_by_hand():
    # SS_res = 0.01 + 0.04 + 0.04 = 0.09; mean 7/3, SS_tot = 14/3
    assert r2(Y, YHAT) == pytest.approx(1.0 - 0.09 / (14.0 / 3.0), rel=1e-14)
    assert r2(Y, Y) == 1.0


def test_rmse_and_both_relative_formulas_by_hand():
    assert rmse(Y, YHAT) == pytest.approx(math.sqrt(0.03), rel=1e-14)
    assert rel_rmse(Y, YHAT, "rmse_over_mean") == pytest.approx(math.sqrt(0.03) / (7.0 / 3.0), rel=1e-14)
    expected = math.sqrt((0.1**2 + 0.1**2 + 0.05**2) / 3.0)  # relative errors 0.1, 0.1, 0.05
    assert rel_rmse(Y, YHAT, "mean_relative") == pytest.approx(expected, rel=1e-12)
    assert rel_rmse(Y, YHAT) == rel_rmse(Y, YHAT, "rmse_over_mean")  # the default


def test_formula_texts_are_named_and_unknown_names_refused():
    assert set(REL_RMSE_FORMULAS) == {"rmse_over_mean", "mean_relative"}
    assert all(isinstance(text, str) and "yhat" in text for text in REL_RMSE_FORMULAS.values())
    with pytest.raises(ValueError, match="unknown relative-RMSE formula"):
        rel_rmse(Y, YHAT, "paper")


def test_undefined_measures_are_nan():
    assert math.isnan(r2([2.0, 2.0], [2.0, 2.1]))  # constant observations
    assert math.isnan(rel_rmse([1.0, -1.0], [1.0, -0.9], "rmse_over_mean"))  # mean zero
    assert math.isnan(rel_rmse([0.0, 1.0], [0.1, 1.0], "mean_relative"))  # a zero observation


def test_mismatched_lengths_are_refused():
    with pytest.raises(ValueError, match="3 values but yhat has 2"):
        r2(Y, YHAT[:2])


@pytest.fixture(scope="module")
def quadratic_design():
    X = qmc.LatinHypercube(d=2, seed=0).random(20) * [50.0, 4e-3] + [10.0, 64e-6]
    a, b = (X[:, 0] - 10.0) / 50.0, X[:, 1] / 4e-3
    return X, 0.3 + a + 0.5 * b + 0.2 * a * b


def test_q2_of_an_exact_model_is_one(quadratic_design):
    X, y = quadratic_design
    assert q2_loo(ResponseSurface(), X, y) == pytest.approx(1.0, abs=1e-12)
    assert q2_kfold(ResponseSurface(), X, y, kfold=4) == pytest.approx(1.0, abs=1e-12)


def test_evaluate_with_and_without_test_points(quadratic_design):
    X, y = quadratic_design
    model = ResponseSurface()
    without = evaluate(model, X, y)
    assert without["r2"] is None and without["rmse"] is None and without["rel_rmse"] is None
    assert without["n_train"] == 20 and without["n_test"] == 0
    assert hasattr(model, "coef_")  # fitted in place
    noisy = y + np.random.default_rng(0).normal(0.0, 0.01, len(y))
    result = evaluate(RBFNetwork(), X, noisy, X[:5], y[:5], rel_rmse_formula="mean_relative")
    assert result["rel_rmse_formula"] == "mean_relative" and result["n_test"] == 5
    assert result["rmse"] >= 0 and result["q2_loo"] <= 1.0 and result["rmse_loo"] > 0
    with pytest.raises(ValueError, match="unknown relative-RMSE formula"):
        evaluate(model, X, y, rel_rmse_formula="nope")
    with pytest.raises(ValueError, match="y_test has a non-finite value .* at row 1"):
        evaluate(model, X, y, X[:3], [1.0, np.nan, 2.0])
    with pytest.raises(ValueError, match="row 0, column 1"):
        evaluate(model, X, y, [[20.0, np.nan]], [1.0])


def test_fold_models_are_fitted_on_each_split(quadratic_design):
    X, y = quadratic_design
    members = fold_models(ResponseSurface(), X, y, kfold=4, seed=0)
    assert len(members) == 4
    # each fold still holds 15 points of an exact quadratic, so each member is exact
    for member in members:
        np.testing.assert_allclose(member.predict(X), y, atol=1e-12)


def test_min_training_points_keeps_every_fold_able_to_fit_a_quadratic():
    assert min_training_points(2, kfold=5) == 8  # 8 - ceil(8/5) = 6 terms
    assert min_training_points(1, kfold=5) == 4  # 3 terms


def test_surface_grid_shapes_and_orientation(quadratic_design):
    X, y = quadratic_design
    model = ResponseSurface().fit(X, y)
    G1, G2, Z = surface_grid(model, ((10.0, 60.0), (64e-6, 4096e-6)), n=11)
    assert G1.shape == G2.shape == Z.shape == (11, 11)
    assert G1[0, 0] == 10.0 and G1[0, -1] == 60.0 and G2[-1, 0] == 4096e-6  # G1 along axis 1
    np.testing.assert_allclose(Z[-1, -1], model.predict([[60.0, 4096e-6]])[0], rtol=1e-14)
    with pytest.raises(ValueError, match="exactly 2 inputs"):
        surface_grid(model, ((0.0, 1.0),))
