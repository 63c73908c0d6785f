"""Accuracy matrix of the three surrogates over benchmark functions, the paper's road design.

Design: 40 Latin-hypercube training points and 15 uniform random test points over speed 10-60 km/h
x roughness Gd(n0) 64e-6..4096e-6 m^3 (ISO 8608 classes B..E); the two inputs differ by seven
orders of magnitude, so these tests also check that every model scales its inputs. All seeds are
fixed, so every number below is reproducible; the tolerances leave a margin under the measured
values (quoted in each comment) and say why that margin is expected.
"""
import numpy as np
import pytest
from scipy.stats import qmc

from study.surrogates.data import DuplicatePointsWarning
from study.surrogates.kriging import Kriging
from study.surrogates.prsm import ResponseSurface
from study.surrogates.rbfnn import RBFNetwork
from study.surrogates.selection import default_estimators, fit_all
from study.surrogates.validation import r2

LOWER = np.array([10.0, 64e-6])
UPPER = np.array([60.0, 4096e-6])
KRIGING_RESTARTS = 2  # modest for speed; 10 in production


def unit(X):
    return (X - LOWER) / (UPPER - LOWER)


def quadratic(X):
    a, b = unit(X).T
    return 0.2 + 0.8 * a + 0.5 * b + 0.3 * a**2 + 0.4 * a * b - 0.2 * b**2


def smooth_mix(X):
    """exp x sin plus a cos of the product: smooth, but no polynomial."""
    a, b = unit(X).T
    return 0.3 + np.exp(0.8 * a) * np.sin(2.5 * b + 0.5) + 0.4 * np.cos(3.0 * a * b)


def branin(X):
    """The Branin function mapped onto the unit square: a valley and a cosine ripple."""
    a, b = unit(X).T
    x1, x2 = 15.0 * a - 5.0, 15.0 * b
    return ((x2 - 5.1 / (4 * np.pi**2) * x1**2 + 5 / np.pi * x1 - 6) ** 2
            + 10 * (1 - 1 / (8 * np.pi)) * np.cos(x1) + 10)


@pytest.fixture(scope="module")
def design():
    X_train = qmc.scale(qmc.LatinHypercube(d=2, seed=1).random(40), LOWER, UPPER)
    X_test = qmc.scale(np.random.default_rng(2).random((15, 2)), LOWER, UPPER)
    return X_train, X_test


MODELS = {
    "prsm": lambda: ResponseSurface(),
    "kriging": lambda: Kriging(n_restarts_optimizer=KRIGING_RESTARTS),
    "rbfnn": lambda: RBFNetwork(),
}

# Lowest acceptable test R^2 per (model, function), with the measured value in the comment.
ACCURACY_MATRIX = {
    # The quadratic is in every model's span or close to it.
    ("prsm", "quadratic"): 0.999,     # measured 1.0 (exact up to rounding): the model is the truth
    ("kriging", "quadratic"): 0.999,  # measured 1.0: a quadratic is very smooth for a squared-exponential GP
    ("rbfnn", "quadratic"): 0.999,    # measured 0.99994: Gaussians reproduce a gentle bowl closely
    # Smooth non-polynomial: a quadratic sees only the trend; interpolators capture it.
    ("prsm", "smooth_mix"): 0.85,     # measured 0.929: the cubic and higher terms are the residual
    ("kriging", "smooth_mix"): 0.99,  # measured 0.99999
    ("rbfnn", "smooth_mix"): 0.99,    # measured 0.99997
    # Branin: a cosine ripple over a curved valley; 40 points resolve it, a quadratic cannot.
    ("prsm", "branin"): 0.3,          # measured 0.497: only the large-scale bowl is captured
    ("kriging", "branin"): 0.99,      # measured 0.99993
    ("rbfnn", "branin"): 0.9,         # measured 0.965: one width for the whole square smooths the ripple
}
FUNCTIONS = {"quadratic": quadratic, "smooth_mix": smooth_mix, "branin": branin}


@pytest.mark.parametrize("model_name, function_name", sorted(ACCURACY_MATRIX))
def test_accuracy_matrix(design, model_name, function_name):
    X_train, X_test = design
    f = FUNCTIONS[function_name]
    model = MODELS[model_name]().fit(X_train, f(X_train))
    assert r2(f(X_test), model.predict(X_test)) > ACCURACY_MATRIX[(model_name, function_name)]


def test_response_surface_reaches_r2_above_0999_on_a_quadratic(design):
    X_train, X_test = design
    model = ResponseSurface().fit(X_train, quadratic(X_train))
    assert r2(quadratic(X_test), model.predict(X_test)) > 0.999
    # exact data: the residual std is rounding noise relative to y ~ 1
    assert model.residual_std_ < 1e-12


@pytest.fixture(scope="module")
def branin_selection(design):
    X_train, X_test = design
    return fit_all(X_train, branin(X_train), X_test, branin(X_test), seed=0,
                   estimators=default_estimators(seed=0, kriging_restarts=KRIGING_RESTARTS))


def test_selected_model_reaches_r2_above_095_on_a_non_polynomial(branin_selection):
    # LOO Q^2 measured: prsm 0.771, kriging 1.000, rbfnn 0.939 -> kriging (test R^2 0.99994)
    best = branin_selection["best"]
    assert best == "kriging"
    assert branin_selection[best]["r2"] > 0.95
    assert branin_selection["best_by_test"] == "kriging"


def test_fit_all_reports_every_model_and_its_fitted_estimator(branin_selection):
    for name in ("prsm", "kriging", "rbfnn"):
        metrics = branin_selection[name]
        assert set(metrics) >= {"r2", "rel_rmse", "rmse", "q2_loo", "q2_kfold", "diagnostics"}
        assert metrics["n_train"] == 40 and metrics["n_test"] == 15
        assert hasattr(branin_selection["models"][name], "n_features_in_")
    assert branin_selection["criterion"] == "q2_loo"
    assert np.isfinite(branin_selection["kriging"]["diagnostics"]["condition_number"])


def test_fit_all_without_test_points_has_no_test_metrics(design):
    X_train, _ = design
    result = fit_all(X_train, quadratic(X_train), estimators={"prsm": ResponseSurface(), "rbfnn": RBFNetwork()})
    assert result["best_by_test"] is None
    assert result["prsm"]["r2"] is None and result["prsm"]["rel_rmse"] is None
    # exact quadratic: leave-one-out predictions are exact too
    assert result["best"] == "prsm" and result["prsm"]["q2_loo"] == pytest.approx(1.0, abs=1e-12)


@pytest.mark.parametrize("model_name", sorted(MODELS))
def test_same_seed_gives_bitwise_identical_predictions(design, model_name):
    X_train, X_test = design
    first = MODELS[model_name]().fit(X_train, branin(X_train)).predict(X_test)
    second = MODELS[model_name]().fit(X_train, branin(X_train)).predict(X_test)
    assert np.array_equal(first, second)


def test_fit_all_checks_its_data_once(design):
    X_train, _ = design
    y = quadratic(X_train)
    X_nan = X_train.copy()
    X_nan[7, 0] = np.nan
    with pytest.raises(ValueError, match="row 7, column 0"):
        fit_all(X_nan, y, estimators={"prsm": ResponseSurface()})
    with pytest.warns(DuplicatePointsWarning) as caught:
        result = fit_all(np.vstack([X_train, X_train[:2]]), np.concatenate([y, y[:2]]),
                         estimators={"prsm": ResponseSurface()})
    assert len(caught) == 1 and result["prsm"]["n_train"] == 40  # one warning, not one per CV fold
