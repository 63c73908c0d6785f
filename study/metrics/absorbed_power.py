"""Vertical absorbed power (US Army TACOM, Pradko and Lee), in W.

The analog filter (standards.md section 2) takes the vertical seat acceleration in ft/s^2::

    H_AP(s) = 14.5 s (s + 44) / ((s + 63) (s^2 + 24 s + 750))

and its output squared, time-averaged, is the absorbed power in W. Here inputs are in m/s^2 and
the conversion factor :data:`FT_PER_M` is part of the filter gain, so one m/s^2 RMS sine at 5 Hz
gives ``|H_AP(j 2 pi 5)|^2 * 3.2808^2 = 0.1959 * 10.764 = 2.11 W``.

- time domain, :func:`absorbed_power_time`: bilinear transform of H_AP (no pre-warping: its
  poles and zeros lie below 10 Hz), run at the internal rate of the weighting filters
  (:func:`study.metrics.weighting.filter_oversampled`), so the warping stays below 0.1 % up
  to 80 Hz;
- frequency domain, :func:`absorbed_power_frequency`: ``P = integral K(f) G_a(f) df`` with
  ``K = |H_AP(j 2 pi f)|^2 * FT_PER_M^2`` in W per (m/s^2)^2 and ``G_a`` the one-sided
  periodogram of the acceleration in (m/s^2)^2/Hz, summed over its bins.

Beside them the paper's empirical relation ``P ~ 1.4 a_wz^2`` **[reconstructed]**, which the
paper's "2.07 m/s^2 at 6 W" (= sqrt(6/1.4)) and its y2 threshold 2.07/3 = 0.69 m/s^2 imply. It is
an approximation: for a 5 Hz sine H_AP gives 2.11 W while 1.4 Wk(5 Hz)^2 gives 1.51 W.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import signal

from study.metrics.weighting import filter_oversampled, periodogram_psd

FT_PER_M = 3.280839895
ABSORBED_POWER_LIMIT_W = 6.0
PAPER_POWER_PER_AWZ2 = 1.4
PAPER_AWZ_SAFETY_DIVISOR = 3.0

_ZEROS = np.array([0.0, -44.0])
_POLES = np.array([-63.0, -12.0 + 1j * math.sqrt(606.0), -12.0 - 1j * math.sqrt(606.0)])
_GAIN = 14.5


def absorbed_power_coefficient(f_hz: np.ndarray | float) -> np.ndarray:
    """``K(f) = |H_AP(j 2 pi f)|^2`` in W per (m/s^2)^2 of RMS acceleration, shape of ``f_hz``."""
    s = 2j * math.pi * np.asarray(f_hz, dtype=float)
    response = _GAIN * np.prod(s[..., None] - _ZEROS, axis=-1) / np.prod(s[..., None] - _POLES,
                                                                         axis=-1)
    return np.abs(response) ** 2 * FT_PER_M**2


def absorbed_power_sos(fs_hz: float) -> np.ndarray:
    """Second-order sections, shape (2, 6), of H_AP at ``fs_hz`` for input in m/s^2."""
    z, p, k = signal.bilinear_zpk(_ZEROS, _POLES, _GAIN * FT_PER_M, fs_hz)
    return signal.zpk2sos(z, p, k)


def absorbed_power_time(acc_mps2: np.ndarray, fs_hz: float, window: slice = slice(None)) -> float:
    """Absorbed power in W of the vertical acceleration ``acc_mps2`` (shape (n,), m/s^2).

    The whole record is filtered (causal, from the steady state at the first sample); the
    squared output is averaged over ``window`` (a slice of sample indices).
    """
    output = filter_oversampled(acc_mps2, fs_hz, absorbed_power_sos)
    return float(np.mean(output[window] ** 2))


def absorbed_power_frequency(acc_mps2: np.ndarray, fs_hz: float,
                             window: slice = slice(None)) -> float:
    """Absorbed power in W as ``sum K(f_i) G_a(f_i) df``, G_a the periodogram of
    ``acc_mps2[window]`` (shape (n,), m/s^2)."""
    f, density = periodogram_psd(np.asarray(acc_mps2, dtype=float)[window], fs_hz)
    return float(np.sum(absorbed_power_coefficient(f) * density) * (f[1] - f[0]))


def paper_absorbed_power_w(awz_mps2: float) -> float:
    """The paper's empirical estimate ``P ~ 1.4 a_wz^2`` in W from the Wk-weighted vertical RMS.

    **[reconstructed]** from the paper's 6 W <-> 2.07 m/s^2; an assumption, keep replaceable.
    """
    return PAPER_POWER_PER_AWZ2 * awz_mps2**2


def paper_awz_threshold_mps2(power_limit_w: float = ABSORBED_POWER_LIMIT_W,
                             safety_divisor: float = PAPER_AWZ_SAFETY_DIVISOR) -> float:
    """The paper's y2 threshold: ``sqrt(P_limit / 1.4) / 3`` = 0.690 m/s^2 for 6 W."""
    return math.sqrt(power_limit_w / PAPER_POWER_PER_AWZ2) / safety_divisor
