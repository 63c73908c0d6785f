"""ISO 2631-1 weightings against the ISO 8041-1 Annex B factors, as filters and as band factors."""
import csv
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import signal

from study.metrics.weighting import (BAND_CENTRES_HZ, BAND_EDGES_HZ, FILTER_RATE_HZ, WEIGHTINGS,
                                     analog_response, band_factors, band_weighted_rms,
                                     weight_signal, weighting_sos)

ORACLE = Path("/work/shared/reference/iso8041-annexB-factors.csv")
NAMES = list(WEIGHTINGS)


def oracle():
    """Band numbers, centres (Hz) and the factors per weighting from the Annex B table."""
    with ORACLE.open() as f:
        rows = list(csv.DictReader(f))
    bands = np.array([int(r["band_n"]) for r in rows])
    centres = np.array([float(r["centre_hz"]) for r in rows])
    return bands, centres, {name: np.array([float(r[name]) for r in rows]) for name in NAMES}


def white_noise(fs_hz, duration_s, low_hz, high_hz, seed):
    """Unit-RMS noise with a flat spectrum between low_hz and high_hz (brick wall in the FFT)."""
    n = round(duration_s * fs_hz)
    spectrum = np.fft.rfft(np.random.default_rng(seed).standard_normal(n))
    f = np.fft.rfftfreq(n, 1 / fs_hz)
    spectrum[(f < low_hz) | (f > high_hz)] = 0
    x = np.fft.irfft(spectrum, n)
    return x / x.std()


def test_band_centres_are_exact_and_match_the_table():
    bands, centres, _ = oracle()
    assert np.allclose(BAND_CENTRES_HZ, 10 ** (np.arange(20) / 10))
    # the table's centres are printed to 6 significant figures
    assert np.allclose(BAND_CENTRES_HZ, centres[(bands >= 0) & (bands <= 19)], rtol=1e-5)
    assert np.allclose(BAND_EDGES_HZ[:, 0] * BAND_EDGES_HZ[:, 1], BAND_CENTRES_HZ**2)


@pytest.mark.parametrize("name", NAMES)
def test_analog_formula_matches_annex_b_over_the_whole_table(name):
    _, centres, factors = oracle()
    # the table has 4 significant figures: rounding alone is up to 0.05 %; 0.5 % is the brief's bar
    deviation = np.abs(np.abs(analog_response(name, centres)) / factors[name] - 1)
    assert deviation.max() < 0.005


@pytest.mark.parametrize("name", NAMES)
def test_band_factors_match_annex_b_at_the_20_centres(name):
    bands, _, factors = oracle()
    assert np.allclose(band_factors(name), factors[name][(bands >= 0) & (bands <= 19)], rtol=0.005)


def test_band_factors_match_the_iso_2631_table_3_spot_values():
    wk = dict(zip(np.round(BAND_CENTRES_HZ, 1), band_factors("Wk")))
    assert wk[1.0] == pytest.approx(0.4825, rel=5e-4)
    assert wk[6.3] == pytest.approx(1.0544, rel=5e-4)
    assert wk[79.4] == pytest.approx(0.1339, rel=5e-4)


@pytest.mark.parametrize("fs_hz, f_max_hz", [(2000.0, 80.0), (FILTER_RATE_HZ, 100.0)])
@pytest.mark.parametrize("name", NAMES)
def test_digital_filter_response_matches_annex_b(name, fs_hz, f_max_hz):
    """Pre-warped bilinear sections: within 0.5 % up to 80 Hz at 2 kHz (measured 0.37 %) and up
    to 100 Hz at the 4 kHz internal rate (measured 0.21 %). Above, the warping grows as f^2."""
    _, centres, factors = oracle()
    inside = centres <= f_max_hz * 1.001
    _, response = signal.sosfreqz(weighting_sos(name, fs_hz), worN=centres[inside], fs=fs_hz)
    assert np.abs(np.abs(response) / factors[name][inside] - 1).max() < 0.005


def test_bilinear_at_simulation_rates_warps_too_much_near_80_hz():
    """Why the filters run at >= 4 kHz: at 1 kHz the sections alone err > 1 % at 80 Hz."""
    f = BAND_CENTRES_HZ[-1]
    _, response = signal.sosfreqz(weighting_sos("Wk", 1000.0), worN=[f], fs=1000.0)
    assert abs(abs(response[0]) / band_factors("Wk")[-1] - 1) > 0.01


def test_sample_rate_below_250_hz_is_refused_naming_the_rate():
    with pytest.raises(ValueError, match="249 Hz"):
        weighting_sos("Wk", 249.0)
    with pytest.raises(ValueError, match="200 Hz"):
        weight_signal(np.zeros(1000), 200.0, "Wd")


@pytest.mark.parametrize("fs_hz", [250.0, 500.0, 1000.0])
@pytest.mark.parametrize("name", NAMES)
def test_sine_at_each_band_centre_gives_the_band_factor(name, fs_hz):
    """1 m/s^2 RMS sine, 20 s; RMS over the whole periods of the last 15 s (the 0.4 Hz band
    limit's transient decays with 0.56 s: after 5 s it is e^-9). Tolerance 1 % (the brief's);
    measured <= 0.14 % at every rate, 80 Hz included, thanks to the 4 kHz internal rate."""
    for f, factor in zip(BAND_CENTRES_HZ, band_factors(name)):
        t = np.arange(round(20 * fs_hz)) / fs_hz
        weighted = weight_signal(math.sqrt(2) * np.sin(2 * math.pi * f * t), fs_hz, name)
        n = round(math.floor(15 * f) / f * fs_hz)
        rms = np.sqrt(np.mean(weighted[-n:] ** 2))
        assert rms == pytest.approx(factor, rel=0.01), f"{name} at {f:.2f} Hz, fs {fs_hz} Hz"


@pytest.mark.parametrize("name", NAMES)
def test_band_method_of_a_sine_at_each_centre_gives_the_band_factor(name):
    """60.13 s record, deliberately not whole periods: the rectangular window's leakage out of
    the band changes the result by under 0.4 % (measured up to 0.37 %, We at 1 Hz); 1 % is the
    time-domain test's bar."""
    fs_hz = 500.0
    t = np.arange(round(60.13 * fs_hz)) / fs_hz
    for f, factor in zip(BAND_CENTRES_HZ, band_factors(name)):
        x = math.sqrt(2) * np.sin(2 * math.pi * f * t + 0.3)
        assert band_weighted_rms(x, fs_hz, name) == pytest.approx(factor, rel=0.01)


@pytest.mark.parametrize("fs_hz", [500.0, 1000.0])
@pytest.mark.parametrize("name", NAMES)
def test_band_and_time_methods_agree_on_broadband_noise(name, fs_hz):
    """White noise over the bands' full range 0.89-89 Hz, 120 s, RMS after 5 s. The two methods
    differ by the factor's variation inside each band (zero for a 1/f slope, as the centres are
    geometric) and by the noise's random spectrum (about 0.5 % at 120 s); measured <= 0.4 %.
    3 % is the brief's bar."""
    x = white_noise(fs_hz, 120, BAND_EDGES_HZ[0, 0], BAND_EDGES_HZ[-1, 1], seed=11)
    settle = round(5 * fs_hz)
    time_rms = np.sqrt(np.mean(weight_signal(x, fs_hz, name)[settle:] ** 2))
    assert band_weighted_rms(x[settle:], fs_hz, name) == pytest.approx(time_rms, rel=0.03)


def test_band_and_time_methods_agree_for_wk_on_noise_from_half_a_hertz():
    """0.5-80 Hz noise: Wk is small below the first band (0.89 Hz), so the band method misses
    about 0.2 % (measured); Wd and We, near 1 there, read about 5 % and 11-13 % low."""
    fs_hz = 500.0
    x = white_noise(fs_hz, 120, 0.5, 80.0, seed=5)
    settle = round(5 * fs_hz)
    time_rms = np.sqrt(np.mean(weight_signal(x, fs_hz, "Wk")[settle:] ** 2))
    assert band_weighted_rms(x[settle:], fs_hz, "Wk") == pytest.approx(time_rms, rel=0.03)


def test_band_method_ignores_content_below_the_first_band():
    """A 0.6 Hz sine lies below the 0.89 Hz edge: the band method reads (almost) nothing while
    the Wd filter passes it nearly unattenuated (|Wd(0.6 Hz)| = 0.93)."""
    fs_hz = 500.0
    t = np.arange(round(60 * fs_hz)) / fs_hz
    x = math.sqrt(2) * np.sin(2 * math.pi * 0.6 * t)
    assert band_weighted_rms(x, fs_hz, "Wd") < 0.02
    assert np.sqrt(np.mean(weight_signal(x, fs_hz, "Wd")[round(10 * fs_hz):] ** 2)) > 0.9


def test_constant_offset_causes_no_start_transient():
    """Steady-state start: a constant 9.81 m/s^2 is rejected from sample one. What is left
    (measured 5e-6 of the offset) is the interpolator's image ripple (0.07 %, at multiples of
    the original rate) through the weighting; a zero initial state would give a step
    transient of 0.5-0.9 times the offset."""
    for name in NAMES:
        weighted = weight_signal(np.full(5000, 9.81), 500.0, name)
        assert np.abs(weighted).max() < 1e-4 * 9.81
