"""compute_responses on synthetic runs, settings, exceedances and the index formulas."""
import math
import pickle

import numpy as np
import pytest

from study.metrics import (HEALTH_FACTORS, SHOCK_LIMIT_2G_MPS2, THRESHOLDS, ResponseSettings,
                           compute_responses, exceedances)
from study.metrics.absorbed_power import absorbed_power_coefficient
from study.metrics.indices import (comfort_class, crest_factor, evaluation_window,
                                   first_irregular_step, sample_rate_hz, total_value,
                                   vibration_dose_value)
from study.metrics.weighting import BAND_CENTRES_HZ, analog_response

FS_HZ = 1000.0
DURATION_S = 40.0
START_S = 5.0
# sine frequencies at exact band centres, so that the band method's factor is W(f) too
F_X, F_Y, F_Z = BAND_CENTRES_HZ[3], BAND_CENTRES_HZ[6], BAND_CENTRES_HZ[7]  # 2.0, 4.0, 5.0 Hz
F_GUNNER = BAND_CENTRES_HZ[[2, 5, 9]]  # 1.6, 3.2, 8.0 Hz


def w(name, f_hz):
    return float(abs(analog_response(name, f_hz)))


def sine(t, f_hz, rms):
    return math.sqrt(2) * rms * np.sin(2 * math.pi * f_hz * t)


def synthetic_run(with_extras=True):
    """One run: a known sine per channel; a settling transient in the first 2 s of the travel."""
    t = np.arange(round(DURATION_S * FS_HZ)) / FS_HZ
    run = {
        "time_s": t,
        "driver_ax_mps2": sine(t, F_X, 0.3),
        "driver_ay_mps2": sine(t, F_Y, 0.2),
        "driver_az_mps2": sine(t, F_Z, 1.0),
        "gunner_ax_mps2": sine(t, F_GUNNER[0], 0.1),
        "gunner_ay_mps2": sine(t, F_GUNNER[1], 0.2),
        "gunner_az_mps2": sine(t, F_GUNNER[2], 0.4),
        "travel_wheel1_m": 0.2 + 0.05 * np.sin(2 * math.pi * 1.2 * t) + 0.3 * np.exp(-5 * t),
        "speed_mps": np.full_like(t, 10.0),
    }
    if with_extras:
        run["hull_az_mps2"] = 3.0 * np.sin(2 * math.pi * 1.0 * t)
        run["load_wheel1_left_n"] = 5e4 + 1e4 * np.sin(2 * math.pi * 1.0 * t)
        run["load_wheel2_right_n"] = 6e4 + 2e4 * np.sin(2 * math.pi * 1.0 * t)
    return run


def expected_responses():
    awx, awy, awz = 0.3 * w("Wd", F_X), 0.2 * w("Wd", F_Y), 1.0 * w("Wk", F_Z)
    gunner = (0.1 * w("Wd", F_GUNNER[0]), 0.2 * w("Wd", F_GUNNER[1]), 0.4 * w("Wk", F_GUNNER[2]))
    return {
        "y1_driver_av_mps2": math.sqrt(awx**2 + awy**2 + awz**2),
        "y2_driver_awz_mps2": awz,
        "y3_travel_rms_m": 0.05 / math.sqrt(2),
        "y4_gunner_av_mps2": math.sqrt(sum(a**2 for a in gunner)),
        "y5_shock_peak_mps2": math.sqrt(2),  # |H_30Hz(5 Hz)| = 1 - 1e-7
        "driver_absorbed_power_w": float(absorbed_power_coefficient(F_Z)),
        "driver_crest_factor": math.sqrt(2),
        # (integral (sqrt2 awz sin)^4 dt)^(1/4) = (3/2 awz^4 T)^(1/4) over the 35 s window
        "driver_vdv_mps175": (1.5 * awz**4 * (DURATION_S - START_S)) ** 0.25,
        "hull_com_peak_az_mps2": 3.0,
        "wheel_load_peak_n": 8e4,
    }


@pytest.mark.parametrize("method", ["time", "band"])
def test_synthetic_run_gives_the_expected_responses(method):
    """35 s window of steady sines: RMS over part periods errs < 0.1 %, the band method's
    periodogram leaks < 0.4 % (see the weighting tests), the sampled peak of a 5 Hz sine at
    1 kHz is low by 1 - cos(pi 5/1000) = 1e-4. 1 % covers them all (measured within 0.2 %);
    y3 would read 11 % high if the settling transient before 5 s were counted."""
    responses = compute_responses(synthetic_run(), ResponseSettings(start_s=START_S, method=method))
    expected = expected_responses()
    assert set(responses) == set(expected)
    for key, value in expected.items():
        assert responses[key] == pytest.approx(value, rel=0.01), key


def test_optional_channels_are_optional():
    responses = compute_responses(synthetic_run(with_extras=False), ResponseSettings(start_s=5))
    assert "hull_com_peak_az_mps2" not in responses and "wheel_load_peak_n" not in responses
    assert set(THRESHOLDS) <= set(responses)


def test_window_start_drops_the_settling_phase():
    everything = compute_responses(synthetic_run())["y3_travel_rms_m"]
    settings = ResponseSettings(start_s=START_S)
    settled = compute_responses(synthetic_run(), settings)["y3_travel_rms_m"]
    assert settled == pytest.approx(0.05 / math.sqrt(2), rel=0.01)
    assert everything > 1.1 * settled


def test_window_end_and_health_factors():
    run = synthetic_run()
    run["driver_az_mps2"] = np.where(run["time_s"] < 20.0, run["driver_az_mps2"], 0.0)
    settings = ResponseSettings(start_s=START_S, end_s=19.0, factors=HEALTH_FACTORS)
    responses = compute_responses(run, settings)
    awx, awy, awz = 0.3 * w("Wd", F_X), 0.2 * w("Wd", F_Y), w("Wk", F_Z)
    assert responses["y2_driver_awz_mps2"] == pytest.approx(awz, rel=0.01)
    assert responses["y1_driver_av_mps2"] == pytest.approx(
        math.sqrt((1.4 * awx) ** 2 + (1.4 * awy) ** 2 + awz**2), rel=0.01)


def test_missing_channel_non_finite_sample_and_bad_time_base_are_refused():
    run = synthetic_run()
    del run["gunner_ay_mps2"]
    with pytest.raises(ValueError, match="gunner_ay_mps2"):
        compute_responses(run)
    run = synthetic_run()
    run["driver_az_mps2"][1234] = np.nan
    with pytest.raises(ValueError, match="driver_az_mps2.*1234"):
        compute_responses(run)
    run = synthetic_run()
    run["time_s"] = run["time_s"] * 5  # 200 Hz
    with pytest.raises(ValueError, match="200 Hz"):
        compute_responses(run)
    run = synthetic_run()
    dropped = np.delete(run["time_s"], 100)  # one sample lost at t = 0.1 s
    run["time_s"] = np.append(dropped, dropped[-1] + 1e-3)
    with pytest.raises(ValueError, match="not uniformly sampled.*sample 100"):
        compute_responses(run)
    run["time_s"] = dropped
    with pytest.raises(ValueError, match="shape"):
        compute_responses(run)


def test_settings_validation_and_shock_limit():
    assert ResponseSettings().thresholds == dict(THRESHOLDS)
    two_g = ResponseSettings(shock_limit_mps2=SHOCK_LIMIT_2G_MPS2)
    assert two_g.thresholds["y5_shock_peak_mps2"] == pytest.approx(24.52, abs=0.005)
    assert pickle.loads(pickle.dumps(two_g)) == two_g
    with pytest.raises(ValueError, match="method"):
        ResponseSettings(method="fft")
    with pytest.raises(ValueError, match="contradicts"):
        ResponseSettings(shock_limit_mps2=24.0, thresholds={"y5_shock_peak_mps2": 25.0})
    with pytest.raises(ValueError, match="end_s"):
        ResponseSettings(start_s=5, end_s=5)


def test_exceedances_are_strict_and_follow_the_thresholds():
    responses = {"y1_driver_av_mps2": 1.0, "y2_driver_awz_mps2": 0.7, "y5_shock_peak_mps2": 24.8,
                 "driver_crest_factor": 12.0}
    assert exceedances(responses) == {"y1_driver_av_mps2": False, "y2_driver_awz_mps2": True,
                                      "y5_shock_peak_mps2": False}
    two_g = ResponseSettings(shock_limit_mps2=SHOCK_LIMIT_2G_MPS2).thresholds
    assert exceedances(responses, two_g)["y5_shock_peak_mps2"] is True


def test_index_formulas():
    assert total_value(3.0, 4.0, 12.0) == pytest.approx(13.0)
    assert total_value(1.0, 1.0, 1.0, HEALTH_FACTORS) == pytest.approx(math.sqrt(4.92))
    t = np.arange(10000) / 1000.0
    x = 2.0 * np.sin(2 * math.pi * 5 * t)  # 50 whole periods
    assert crest_factor(x) == pytest.approx(math.sqrt(2), rel=1e-4)
    assert math.isnan(crest_factor(np.zeros(10)))
    assert vibration_dose_value(x, 1000.0) == pytest.approx((3 / 8 * 16 * 10) ** 0.25, rel=1e-6)


@pytest.mark.parametrize("value, label", [
    (0.1, "not uncomfortable"), (0.315, "a little uncomfortable"), (0.6, "a little uncomfortable"),
    (0.7, "fairly uncomfortable"), (1.0, "uncomfortable"), (1.59, "uncomfortable"),
    (2.0, "very uncomfortable"), (2.5, "extremely uncomfortable"), (7.0, "extremely uncomfortable"),
])
def test_comfort_class_upper_bound_rule(value, label):
    assert comfort_class(value) == label


def test_time_base_helpers():
    t = np.arange(0, 10, 0.002)
    assert sample_rate_hz(t) == pytest.approx(500.0)
    assert first_irregular_step(t) is None
    assert first_irregular_step(np.delete(t, 300)) == 300
    assert evaluation_window(t, 1.0, 2.0) == slice(500, 1001)
    with pytest.raises(ValueError, match="fewer than two"):
        evaluation_window(t, 20.0)
