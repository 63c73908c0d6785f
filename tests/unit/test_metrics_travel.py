"""Suspension dynamic travel RMS, time domain and Welch PSD."""
import math

import numpy as np
import pytest
from scipy import signal

from study.metrics.travel import travel_rms_psd, travel_rms_time


def test_sine_of_amplitude_a_on_a_static_offset_gives_a_over_root_two():
    """40 s of a sine, amplitude 0.05 m, on a 0.2 m static deflection. At 1.3 Hz (52 whole
    periods) both are exact to rounding; at 1.37 Hz (54.8 periods) the time-domain RMS errs by
    the part period (measured 0.04 %) and the Welch PSD spreads the line over the Hann main
    lobe but keeps its power (measured 0.006 %). 1 % bound."""
    fs_hz, amplitude = 500.0, 0.05
    t = np.arange(round(40 * fs_hz)) / fs_hz
    for f_hz in (1.3, 1.37):
        travel = 0.2 + amplitude * np.sin(2 * math.pi * f_hz * t)
        assert travel_rms_time(travel) == pytest.approx(amplitude / math.sqrt(2), rel=0.01)
        assert travel_rms_psd(travel, fs_hz) == pytest.approx(amplitude / math.sqrt(2), rel=0.01)


def test_window_selects_the_samples():
    travel = np.concatenate([np.full(100, 5.0), np.tile([0.1, -0.1], 200)])
    assert travel_rms_time(travel, slice(100, None)) == pytest.approx(0.1)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_time_and_psd_rms_agree_on_a_random_signal(seed):
    """Band-limited noise 0.5-5 Hz (the hull's heave and pitch band), 300 s at 500 Hz. Both
    estimate the same record's variance; the Welch estimate weights samples by the overlapped
    Hann windows, so the two differ by a random amount (measured within 0.45 % over six seeds).
    2 % is the brief's bar."""
    fs_hz = 500.0
    noise = np.random.default_rng(seed).standard_normal(round(300 * fs_hz))
    travel = 0.3 + 0.05 * signal.sosfilt(signal.butter(2, [0.5, 5], "bandpass", fs=fs_hz,
                                                       output="sos"), noise)
    assert travel_rms_psd(travel, fs_hz) == pytest.approx(travel_rms_time(travel), rel=0.02)
