"""Vertical absorbed power: the 2.11 W check at 5 Hz, both domains, and the paper's relation."""
import math

import numpy as np
import pytest
from scipy import signal

from study.metrics.absorbed_power import (FT_PER_M, absorbed_power_coefficient,
                                          absorbed_power_frequency, absorbed_power_sos,
                                          absorbed_power_time, paper_absorbed_power_w,
                                          paper_awz_threshold_mps2)
from study.metrics.indices import THRESHOLDS


def sine(fs_hz, duration_s, f_hz, rms_mps2=1.0):
    t = np.arange(round(duration_s * fs_hz)) / fs_hz
    return math.sqrt(2) * rms_mps2 * np.sin(2 * math.pi * f_hz * t)


def test_coefficient_at_5_hz_is_2_11_watt_and_the_curve_peaks_near_4_5_hz():
    # |H_AP(j 2 pi 5)|^2 = 0.19593 per (ft/s^2)^2, times 3.2808^2 = 2.1090 W per (m/s^2)^2
    assert absorbed_power_coefficient(5.0) == pytest.approx(2.11, rel=0.02)
    assert absorbed_power_coefficient(5.0) / FT_PER_M**2 == pytest.approx(0.19593, rel=1e-4)
    f = np.linspace(1, 20, 1901)
    k = absorbed_power_coefficient(f)
    assert f[np.argmax(k)] == pytest.approx(4.5, abs=0.1)
    assert k.max() == pytest.approx(2.24, rel=0.01)


@pytest.mark.parametrize("fs_hz", [250.0, 500.0, 1000.0])
def test_one_mps2_rms_sine_at_5_hz_absorbs_2_11_watt_in_both_domains(fs_hz):
    """30 s record, evaluated after 5 s (H_AP's slowest pole, -12 s^-1, has decayed e^-60).
    2 % is the brief's bar; measured within 0.1 % of 2.109 W in both domains."""
    x = sine(fs_hz, 30, 5.0)
    window = slice(round(5 * fs_hz), None)
    assert absorbed_power_time(x, fs_hz, window) == pytest.approx(2.11, rel=0.02)
    assert absorbed_power_frequency(x, fs_hz, window) == pytest.approx(2.11, rel=0.02)


def test_digital_filter_matches_the_analog_coefficient():
    """Bilinear without pre-warping at the 4 kHz internal rate: the warping at 80 Hz is
    (pi 80/4000)^2/3 = 0.13 % in frequency, 0.3 % in K (K falls as f^-2); 0.5 % bound."""
    f = np.array([0.5, 1, 2, 4.5, 5, 10, 20, 40, 80])
    _, response = signal.sosfreqz(absorbed_power_sos(4000.0), worN=f, fs=4000.0)
    assert np.allclose(np.abs(response) ** 2, absorbed_power_coefficient(f), rtol=0.005)


def test_time_and_frequency_domain_agree_on_broadband_noise():
    """Both estimate the same record's power: the periodogram is exact by Parseval, so they
    differ only at the window's ends (the filter remembers the samples before it, the periodogram
    treats the window as periodic): measured 0.1 %; 2 % bound."""
    fs_hz = 500.0
    x = signal.sosfilt(signal.butter(2, [0.5, 40], "bandpass", fs=fs_hz, output="sos"),
                       np.random.default_rng(2).standard_normal(round(120 * fs_hz)))
    window = slice(round(5 * fs_hz), None)
    assert absorbed_power_frequency(x, fs_hz, window) == pytest.approx(
        absorbed_power_time(x, fs_hz, window), rel=0.02)


def test_paper_relation_gives_the_2_07_and_0_69_thresholds():
    assert math.sqrt(6.0 / 1.4) == pytest.approx(2.07, abs=0.005)
    assert paper_absorbed_power_w(math.sqrt(6.0 / 1.4)) == pytest.approx(6.0)
    assert paper_awz_threshold_mps2() == pytest.approx(THRESHOLDS["y2_driver_awz_mps2"], abs=0.005)
