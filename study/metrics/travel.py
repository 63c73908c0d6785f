"""RMS of the suspension dynamic travel (the paper's y3), in m.

The dynamic travel is the travel signal minus its static mean over the evaluation window. Its
RMS two ways, which agree for a stationary signal:

- time domain, :func:`travel_rms_time`: ``sqrt(mean((x - mean x)^2))``;
- frequency domain, :func:`travel_rms_psd`: ``sqrt(integral G(f) df)`` with ``G`` the Welch PSD
  (the paper's formula). Each Welch segment's own mean is removed, so content below
  ``1 / segment_s`` is lost: keep ``segment_s`` long against the slowest motion (default
  :data:`TRAVEL_PSD_SEGMENT_S` = 20 s, 0.05 Hz; hull heave and pitch lie around 1 Hz).
"""
from __future__ import annotations

import numpy as np
from scipy import signal

TRAVEL_PSD_SEGMENT_S = 20.0


def travel_rms_time(travel_m: np.ndarray, window: slice = slice(None)) -> float:
    """RMS in m of ``travel_m[window]`` (shape (n,), m) after removing its mean."""
    x = np.asarray(travel_m, dtype=float)[window]
    return float(np.sqrt(np.mean((x - x.mean()) ** 2)))


def travel_rms_psd(travel_m: np.ndarray, fs_hz: float, window: slice = slice(None),
                   segment_s: float = TRAVEL_PSD_SEGMENT_S) -> float:
    """RMS in m as ``sqrt(sum G(f) df)``, G the Welch PSD (m^2/Hz) of ``travel_m[window]``.

    Hann segments of ``segment_s`` (the whole window when shorter), 50 % overlap, mean removed
    per segment.
    """
    x = np.asarray(travel_m, dtype=float)[window]
    nperseg = min(len(x), round(segment_s * fs_hz))
    f, density = signal.welch(x, fs=fs_hz, window="hann", nperseg=nperseg,
                              noverlap=nperseg // 2, detrend="constant", scaling="density")
    return float(np.sqrt(np.sum(density) * (f[1] - f[0])))
