"""30 Hz shock peak against the exact response of the analog 4-pole Butterworth."""
import math

import numpy as np
import pytest
from scipy import signal

from study.metrics.shock import (SHOCK_CUTOFF_HZ, SHOCK_LIMIT_2G_MPS2, SHOCK_LIMIT_MPS2,
                                 shock_filtered, shock_peak)


def half_sine(t_s, start_s, duration_s, amplitude):
    inside = (t_s >= start_s) & (t_s <= start_s + duration_s)
    return np.where(inside, amplitude * np.sin(math.pi * (t_s - start_s) / duration_s), 0.0)


def analog_peak(duration_s, amplitude):
    """Peak of the analog 4-pole Butterworth's response to the half-sine, by lsim at 10 us."""
    butterworth = signal.butter(4, 2 * math.pi * SHOCK_CUTOFF_HZ, analog=True)
    t = np.arange(0, 0.3, 1e-5)
    _, response, _ = signal.lsim(butterworth, half_sine(t, 0.05, duration_s, amplitude), t)
    return response.max()


@pytest.mark.parametrize("fs_hz, tolerance", [(500.0, 0.02), (1000.0, 0.01)])
@pytest.mark.parametrize("duration_s", [0.02, 0.05])
def test_peak_of_a_half_sine_matches_the_analog_filter(fs_hz, tolerance, duration_s):
    """A 20 ms half-sine (the filter's own time scale: its peak is 0.76 of the pulse's) and a
    50 ms one (overshoot to 1.016). The digital peak is read at the samples: of a response
    smooth at 30 Hz that loses at most 1 - cos(pi 30/fs), 1.8 % at 500 Hz and 0.44 % at
    1 kHz, hence the bounds; measured within 0.3 %."""
    t = np.arange(0, 0.3, 1 / fs_hz)
    pulse = half_sine(t, 0.05, duration_s, 30.0)
    assert shock_peak(pulse, fs_hz) == pytest.approx(analog_peak(duration_s, 30.0), rel=tolerance)


def test_long_pulse_peak_equals_its_amplitude():
    """A 0.5 s half-sine is slow against 30 Hz: the filtered peak equals the amplitude within
    the Butterworth's gain below 2 Hz (1 - 1e-5) plus the pulse curvature it smooths (< 0.1 %)."""
    fs_hz = 1000.0
    t = np.arange(0, 1.0, 1 / fs_hz)
    assert shock_peak(half_sine(t, 0.2, 0.5, 20.0), fs_hz) == pytest.approx(20.0, rel=0.001)


def test_zero_phase_variant_lowers_short_pulses_and_removes_the_delay():
    """filtfilt squares the magnitude: a 20 ms pulse loses about 10 % more; its peak sits at the
    pulse's centre; the causal one lags by about the filter's group delay (14 ms at DC; measured
    16 ms)."""
    fs_hz = 1000.0
    t = np.arange(0, 0.3, 1 / fs_hz)
    pulse = half_sine(t, 0.05, 0.02, 30.0)
    causal, zero_phase = shock_filtered(pulse, fs_hz), shock_filtered(pulse, fs_hz, True)
    assert zero_phase.max() < 0.95 * causal.max()
    assert t[np.argmax(zero_phase)] == pytest.approx(0.06, abs=0.002)
    assert t[np.argmax(causal)] > 0.065


def test_largest_positive_peak_inside_the_window():
    fs_hz = 1000.0
    t = np.arange(0, 2.0, 1 / fs_hz)
    signal_mps2 = half_sine(t, 0.2, 0.3, 30.0) + half_sine(t, 1.2, 0.3, 10.0) - half_sine(
        t, 1.6, 0.3, 40.0)
    assert shock_peak(signal_mps2, fs_hz) == pytest.approx(30.0, rel=0.01)
    assert shock_peak(signal_mps2, fs_hz, window=slice(1000, None)) == pytest.approx(10.0, rel=0.01)


def test_limits():
    assert SHOCK_LIMIT_MPS2 == 25.0
    assert SHOCK_LIMIT_2G_MPS2 == pytest.approx(24.52, abs=0.005)
