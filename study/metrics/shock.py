"""Obstacle shock peak (AMM-75 / NRMM; the paper's y5), in m/s^2.

The driver-seat vertical acceleration (gravity excluded) passes a 4-pole Butterworth low pass at
30 Hz; the index is its largest positive value.

Default: the causal filter (``sosfilt``), because the 4-pole Butterworth is specified as a
filter, i.e. causal, and this is what the analog reference response (and Chrono's filter)
computes. The zero-phase variant (``sosfiltfilt``, ``zero_phase=True``) runs the filter forward
and backward: no delay, so peaks line up with the event in plots, but its magnitude is
``|H|^2`` (8 poles, -6 dB at 30 Hz), which lowers the peak of short pulses (about 10 % for a
20 ms half-sine).

Both run at the internal rate of the weighting filters
(:func:`study.metrics.weighting.filter_oversampled`); the Butterworth is designed by
``scipy.signal.butter`` (bilinear transform pre-warped at 30 Hz) at that rate.
"""
from __future__ import annotations

import numpy as np
from scipy import signal

from study.metrics.weighting import filter_oversampled
from study.shared.responses import PAPER_THRESHOLDS, SHOCK

SHOCK_CUTOFF_HZ = 30.0
SHOCK_FILTER_ORDER = 4
#: The paper's y5 limit [m/s^2] (study.shared.responses).
SHOCK_LIMIT_MPS2 = PAPER_THRESHOLDS[SHOCK]
SHOCK_LIMIT_2G_MPS2 = 2.5 * 9.80665


def shock_filter_sos(fs_hz: float) -> np.ndarray:
    """Second-order sections, shape (2, 6), of the 4-pole 30 Hz Butterworth low pass at fs_hz."""
    return signal.butter(SHOCK_FILTER_ORDER, SHOCK_CUTOFF_HZ, btype="lowpass", fs=fs_hz,
                         output="sos")


def shock_filtered(acc_mps2: np.ndarray, fs_hz: float, zero_phase: bool = False) -> np.ndarray:
    """The 30 Hz low-passed acceleration, shape (n,) like ``acc_mps2``, m/s^2.

    Causal from the steady state at the first sample, or zero-phase when ``zero_phase``.
    """
    return filter_oversampled(acc_mps2, fs_hz, shock_filter_sos, zero_phase=zero_phase)


def shock_peak(acc_mps2: np.ndarray, fs_hz: float, window: slice = slice(None),
               zero_phase: bool = False) -> float:
    """Largest value in m/s^2 of the filtered whole record within ``window`` (sample slice).

    The largest positive peak; negative only if the filtered signal never rises above zero.
    """
    return float(np.max(shock_filtered(acc_mps2, fs_hz, zero_phase)[window]))
