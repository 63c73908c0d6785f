"""Threshold speeds: root finding, range cases, bands, ride-limited and obstacle-rated speeds."""
import json
import math

import numpy as np
import pytest

from study.surrogates.prsm import ResponseSurface
from study.surrogates.rbfnn import RBFNetwork
from study.surrogates.validation import fold_models
from study.surrogates.thresholds import (ABOVE_STUDIED_RANGE, BELOW_STUDIED_RANGE, RIDE_THRESHOLDS, WITHIN_RANGE,
                              companion_speeds, obstacle_document, obstacle_rated_speeds, ride_document, ride_limited_speeds,
                              speeds_by_model, threshold_speed)

SPEEDS = (10.0, 60.0)


def test_known_crossing_is_found_to_better_than_1e6_relative():
    # exp(v / 30) - 1 = 2  <=>  v = 30 ln 3 = 32.958..., not on any grid point
    result = threshold_speed(lambda v: np.exp(v / 30.0) - 1.0, SPEEDS, limit=2.0)
    assert result.status == WITHIN_RANGE
    assert abs(result.speed_kmh - 30.0 * math.log(3.0)) / (30.0 * math.log(3.0)) < 1e-6
    assert result.limit == 2.0 and result.speed_low_kmh is None and result.speed_high_kmh is None


def test_limit_never_reached_is_above_the_range_and_reports_its_top():
    result = threshold_speed(lambda v: v / 100.0, SPEEDS, limit=1.0)  # at most 0.6
    assert result.status == ABOVE_STUDIED_RANGE and result.speed_kmh == 60.0


def test_limit_exceeded_at_the_lowest_speed_is_below_the_range():
    result = threshold_speed(lambda v: v / 5.0, SPEEDS, limit=1.0)  # already 2 at 10 km/h
    assert result.status == BELOW_STUDIED_RANGE and result.speed_kmh is None


def test_the_first_of_two_crossings_is_reported():
    # a hump peaking at 35 km/h: crosses 1.0 upward at 25 and downward at 45
    hump = lambda v: 2.0 - ((v - 35.0) / 10.0) ** 2  # noqa: E731
    assert threshold_speed(hump, SPEEDS, limit=1.0).speed_kmh == pytest.approx(25.0, rel=1e-9)


def test_a_crossing_exactly_on_a_grid_point():
    result = threshold_speed(lambda v: v, (0.0, 10.0), limit=5.0, n_grid=11)
    assert result.speed_kmh == 5.0 and result.status == WITHIN_RANGE


def test_std_band_is_the_crossing_of_the_envelopes():
    # v / 10 +- 2 * 0.1 reaches 3 at 28 and 32 km/h
    result = threshold_speed(lambda v: v / 10.0, SPEEDS, 3.0, std_fn=lambda v: np.full_like(v, 0.1), k_sigma=2.0)
    assert result.speed_kmh == pytest.approx(30.0, rel=1e-12)
    assert result.speed_low_kmh == pytest.approx(28.0, rel=1e-12)
    assert result.speed_high_kmh == pytest.approx(32.0, rel=1e-12)


def test_band_is_clipped_to_the_studied_range():
    # the lower envelope never reaches the limit: the band's top is the range's top
    result = threshold_speed(lambda v: v / 10.0, SPEEDS, 5.5, std_fn=lambda v: np.full_like(v, 0.5), k_sigma=2.0)
    assert result.speed_low_kmh == pytest.approx(45.0) and result.speed_high_kmh == 60.0


def test_ensemble_band_is_the_range_of_member_speeds():
    members = [lambda v, c=c: v / 10.0 + c for c in (-0.1, 0.0, 0.1)]
    result = threshold_speed(lambda v: v / 10.0, SPEEDS, 3.0, ensemble_fns=members)
    assert result.speed_low_kmh == pytest.approx(29.0) and result.speed_high_kmh == pytest.approx(31.0)


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="increasing"):
        threshold_speed(lambda v: v, (60.0, 10.0), 1.0)
    with pytest.raises(ValueError, match="NaN"):
        threshold_speed(lambda v: np.where(v > 30, np.nan, v), SPEEDS, 100.0)
    with pytest.raises(ValueError, match="not both"):
        threshold_speed(lambda v: v, SPEEDS, 1.0, std_fn=lambda v: v, ensemble_fns=[lambda v: v])


class LinearRide:
    """A stand-in model: response = gain * speed * roughness / 1e-3, reading its columns by name."""

    def __init__(self, gain, input_names):
        self.gain, self.speed_col = gain, list(input_names).index("speed_kmh")

    def predict(self, X, return_std=False):
        X = np.asarray(X)
        mean = self.gain * X[:, self.speed_col] * X[:, 1 - self.speed_col] / 1e-3
        return (mean, np.full(len(X), 0.01)) if return_std else mean


GAINS = {"y1_driver_av_mps2": 0.02, "y2_driver_awz_mps2": 0.02, "y3_travel_rms_m": 0.001, "y4_gunner_av_mps2": 0.01}


@pytest.mark.parametrize("input_names", [("speed_kmh", "gd_n0_m3"), ("gd_n0_m3", "speed_kmh")])
def test_ride_limited_speed_is_the_lowest_index_and_names_it(input_names):
    models = {name: LinearRide(g, input_names) for name, g in GAINS.items()}
    rows = ride_limited_speeds(models, [1e-3, 0.5e-3, 1e-5, 1e-1], SPEEDS, input_names=input_names)
    # roughness 1e-3: speeds y1 50, y2 34.5, y3 120 (above), y4 75 (above) -> y2 at 34.5 km/h
    first = rows[0]
    assert first.roughness == 1e-3 and first.limiting_index == "y2_driver_awz_mps2"
    assert first.speed_kmh == pytest.approx(0.69 / 0.02, rel=1e-9) and first.status == WITHIN_RANGE
    assert first.by_index["y3_travel_rms_m"].status == ABOVE_STUDIED_RANGE
    assert set(first.by_index) == set(RIDE_THRESHOLDS)
    # half the roughness doubles every speed: y2 at 69 km/h is above the range too
    assert rows[1].status == ABOVE_STUDIED_RANGE and rows[1].speed_kmh == 60.0 and rows[1].limiting_index is None
    assert rows[2].status == ABOVE_STUDIED_RANGE
    # very rough: every index exceeded at 10 km/h; the first in threshold order is named
    assert rows[3].status == BELOW_STUDIED_RANGE and rows[3].speed_kmh is None
    assert rows[3].limiting_index == "y1_driver_av_mps2"


def test_speeds_by_model_gives_every_surrogate_its_own_rows():
    names = ("speed_kmh", "gd_n0_m3")
    fits = {r: {"models": {"slow": LinearRide(2 * g, names), "fast": LinearRide(g, names)}} for r, g in GAINS.items()}
    fits["y1_driver_av_mps2"]["models"]["only_y1"] = LinearRide(1.0, names)

    def document(models):
        return ride_document(ride_limited_speeds(models, [1e-3], SPEEDS, input_names=names))

    by_model = speeds_by_model(fits, document)
    assert list(by_model) == ["slow", "fast"]  # a model fitted for one response only is left out
    # doubled gains halve the speeds: y2 at 0.69 / 0.04 and 0.69 / 0.02 km/h
    assert by_model["slow"][0]["ride_limited_speed_kmh"] == pytest.approx(0.69 / 0.04, rel=1e-9)
    assert by_model["fast"][0]["ride_limited_speed_kmh"] == pytest.approx(0.69 / 0.02, rel=1e-9)


def test_a_companion_gets_its_own_speed_beside_the_ride_limited_one():
    """The 6 W absorbed power: the same machinery (range status, band) per roughness, written under
    ``companions`` of each row, never taking part in the ride-limited speed, even where it is lower."""
    names = ("speed_kmh", "gd_n0_m3")
    models = {name: LinearRide(g, names) for name, g in GAINS.items()}
    power = {"driver_absorbed_power_w": LinearRide(0.5, names)}  # 0.5 v gd / 1e-3 W: 6 W at 12 km/h at 1e-3
    rough = [1e-3, 0.5e-3, 1e-1]
    rows = ride_limited_speeds(models, rough, SPEEDS, input_names=names)
    extra = companion_speeds(power, rough, SPEEDS, {"driver_absorbed_power_w": 6.0}, input_names=names, k_sigma=1.0)
    document = ride_document(rows, companions=extra)
    entries = [row["companions"]["driver_absorbed_power_w"] for row in document["rows"]]
    assert entries[0]["status"] == WITHIN_RANGE and entries[0]["speed_kmh"] == pytest.approx(12.0, rel=1e-9)
    assert entries[0]["limit"] == 6.0
    # 0.5 v +- 0.01 reaches 6 W between 11.98 and 12.02 km/h
    assert (entries[0]["speed_low_kmh"], entries[0]["speed_high_kmh"]) == (pytest.approx(11.98), pytest.approx(12.02))
    assert entries[1]["speed_kmh"] == pytest.approx(24.0, rel=1e-9) and entries[2]["status"] == BELOW_STUDIED_RANGE
    # the ride-limited speed stays the ride indices' (y2 at 34.5 km/h; none reached at 0.5e-3)
    assert document["rows"][0]["limiting_index"] == "y2_driver_awz_mps2"
    assert document["rows"][0]["ride_limited_speed_kmh"] == pytest.approx(34.5, rel=1e-9)
    assert document["rows"][1]["status"] == ABOVE_STUDIED_RANGE
    assert "driver_absorbed_power_w" not in document["rows"][0]["limits"]
    assert "companions" not in ride_document(rows)["rows"][0]
    with pytest.raises(ValueError, match="2 companion entries for 3 rows"):
        ride_document(rows, companions=extra[:2])


def test_ride_limited_band_and_missing_models():
    names = ("speed_kmh", "gd_n0_m3")
    models = {name: LinearRide(0.02, names) for name in RIDE_THRESHOLDS}
    row = ride_limited_speeds(models, [1e-3], SPEEDS, {"y2_driver_awz_mps2": 0.69}, input_names=names, k_sigma=1.0)[0]
    # 0.02 v +- 0.01 reaches 0.69 at 34 and 35 km/h
    assert row.speed_low_kmh == pytest.approx(34.0) and row.speed_high_kmh == pytest.approx(35.0)
    with pytest.raises(ValueError, match="no model for threshold response"):
        ride_limited_speeds({"y1_driver_av_mps2": models["y1_driver_av_mps2"]}, [1e-3], SPEEDS, input_names=names)
    with pytest.raises(ValueError, match="input_names must be two names including 'speed_kmh'"):
        ride_limited_speeds(models, [1e-3], SPEEDS, input_names=("v", "gd_n0_m3"))


def obstacle_design():
    """A wall design (height m x speed km/h, 6 x 8 grid) with y5 = 5 + 0.5 v + 10 h (m/s^2)."""
    h, v = np.meshgrid(np.linspace(0.4, 0.9, 6), np.linspace(3.6, 28.8, 8))
    X = np.column_stack([h.ravel(), v.ravel()])
    return X, 5.0 + 0.5 * X[:, 1] + 10.0 * X[:, 0]


def test_obstacle_rated_speeds_from_a_fitted_surface():
    X, y5 = obstacle_design()
    model = ResponseSurface().fit(X, y5)
    rows = obstacle_rated_speeds(model, [0.4, 0.6, 0.9], (3.6, 28.8), input_names=("height_m", "speed_kmh"))
    # 5 + 0.5 v + 10 h = 25  <=>  v = 40 - 20 h: 32 (above 28.8), 28, 22 km/h
    assert rows[0].result.status == ABOVE_STUDIED_RANGE and rows[0].result.speed_kmh == 28.8
    assert rows[1].size == 0.6 and rows[1].result.speed_kmh == pytest.approx(28.0, rel=1e-9)
    assert rows[2].result.speed_kmh == pytest.approx(22.0, rel=1e-9)
    assert rows[2].result.limit == 25.0


def test_obstacle_bands_from_std_or_from_a_cv_ensemble():
    X, y5 = obstacle_design()
    y5 = y5 + np.random.default_rng(0).normal(0.0, 0.3, len(y5))
    names = ("height_m", "speed_kmh")
    surface = ResponseSurface().fit(X, y5)
    band = obstacle_rated_speeds(surface, [0.8], (3.6, 28.8), input_names=names, k_sigma=2.0)[0].result
    assert band.speed_low_kmh < band.speed_kmh < band.speed_high_kmh
    network = RBFNetwork().fit(X, y5)
    # the network has no predictive std: no band rather than a made-up one
    no_band = obstacle_rated_speeds(network, [0.8], (3.6, 28.8), input_names=names, k_sigma=2.0)[0].result
    assert no_band.speed_low_kmh is None and no_band.speed_high_kmh is None
    members = fold_models(RBFNetwork(), X, y5, kfold=5, seed=0)
    spread = obstacle_rated_speeds(network, [0.8], (3.6, 28.8), input_names=names, ensemble=members)[0].result
    assert spread.speed_low_kmh <= spread.speed_high_kmh
    # noise of 0.3 m/s^2 on a slope of 0.5 m/s^2 per km/h is 0.6 km/h per point, averaged over the
    # ~38 points each member sees; measured spread 1.0 km/h
    assert spread.speed_high_kmh - spread.speed_low_kmh < 3.0


def test_threshold_documents_are_plain_json():
    names = ("speed_kmh", "gd_n0_m3")
    models = {name: LinearRide(g, names) for name, g in GAINS.items()}
    ride = ride_document(ride_limited_speeds(models, [1e-3, 1e-1], SPEEDS, input_names=names))
    assert json.loads(json.dumps(ride, allow_nan=False)) == ride
    first = ride["rows"][0]
    assert ride["kind"] == "ride" and first["gd_n0_m3"] == 1e-3 and first["limiting_index"] == "y2_driver_awz_mps2"
    assert first["limits"]["y3_travel_rms_m"]["status"] == ABOVE_STUDIED_RANGE
    assert ride["rows"][1]["ride_limited_speed_kmh"] is None and ride["rows"][1]["status"] == BELOW_STUDIED_RANGE
    X, y5 = obstacle_design()
    surface = ResponseSurface().fit(X, y5)
    rows = obstacle_rated_speeds(surface, [0.6], (3.6, 28.8), input_names=("height_m", "speed_kmh"))
    obstacle = obstacle_document(rows, "height_m")
    assert obstacle["kind"] == "obstacle" and obstacle["limit_mps2"] == 25.0
    assert obstacle["rows"][0]["height_m"] == 0.6 and obstacle["rows"][0]["speed_kmh"] == pytest.approx(28.0)
