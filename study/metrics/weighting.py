"""ISO 2631-1:1997 Annex A frequency weightings Wk, Wd, Wc, We, as filters and as band factors.

Each weighting is the product of four analog stages (standards.md section 1), with
``w_i = 2*pi*f_i`` in rad/s and ``s`` the Laplace variable:

- band-limiting high pass ``Hh = s^2 / (s^2 + sqrt(2) w1 s + w1^2)``
- band-limiting low pass  ``Hl = w2^2 / (s^2 + sqrt(2) w2 s + w2^2)``
- a-v transition          ``Ht = (w4^2/w3) (s + w3) / (s^2 + (w4/Q4) s + w4^2)``
- upward step             ``Hs = (s^2 + (w5/Q5) s + w5^2) / (s^2 + (w6/Q6) s + w6^2)``
  (``Hs = 1`` where f5 and f6 are infinite)

(each the Annex A form multiplied out), times the gain ``K``.

Two ways to weight a signal:

- time domain, :func:`weight_signal`: every stage becomes one second-order section by the
  bilinear transform, with the stage's corner frequencies pre-warped
  (``w -> 2 fs tan(w / (2 fs))``) so that each stage keeps its corners exactly. The bilinear
  transform still compresses the frequency axis above the corners: at the 80 Hz band it errs
  5.7 % at 500 Hz and 1.4 % at 1000 Hz (pre-warped; 13.6 % and 3.3 % without pre-warping).
  Therefore the filter runs at an internal rate of at least :data:`FILTER_RATE_HZ` (4 kHz:
  0.11 % up to 80 Hz, 0.21 % up to 100 Hz): the signal is interpolated by an integer factor
  (polyphase FIR, ``scipy.signal.resample_poly``), filtered, and every factor-th output
  sample is kept. Keeping every factor-th sample aliases nothing, since the interpolated
  signal has no content above the original Nyquist frequency (bar the interpolator's image
  ripple, about -60 dB) and a linear filter adds none.
- band method, :func:`band_weighted_rms`: RMS in each of the 20 one-third-octave bands 1-80 Hz
  (exact centres ``10^(n/10)``, edges ``10^((n -+ 0.5)/10)``) from the periodogram of the
  record, each times the weighting's magnitude at the band centre, summed in quadrature.
  By definition it sees only 0.89-89 Hz (the outer band edges): for a signal with content
  below 0.89 Hz it reads lower than the time-domain filter, much lower for Wd and We, which
  are near 1 there (white noise 0.5-80 Hz: Wk -0.2 %, Wd about -5 %, We -11 to -13 %).

Sample rates below :data:`MIN_SAMPLE_RATE_HZ` are refused: the 80 Hz band's upper edge (89 Hz)
would come too close to the Nyquist frequency.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType
from typing import Callable

import numpy as np
from scipy import signal

MIN_SAMPLE_RATE_HZ = 250.0
FILTER_RATE_HZ = 4000.0

BAND_NUMBERS = np.arange(20)
BAND_CENTRES_HZ = 10.0 ** (BAND_NUMBERS / 10.0)
BAND_EDGES_HZ = np.column_stack([10.0 ** ((BAND_NUMBERS - 0.5) / 10.0),
                                 10.0 ** ((BAND_NUMBERS + 0.5) / 10.0)])


@dataclass(frozen=True)
class WeightingDefinition:
    """Annex A parameters of one weighting: frequencies in Hz, ``None`` for infinite."""

    f1: float
    f2: float
    f3: float | None
    f4: float
    q4: float
    f5: float | None = None
    q5: float | None = None
    f6: float | None = None
    q6: float | None = None
    gain: float = 1.0


WEIGHTINGS = MappingProxyType({
    "Wk": WeightingDefinition(0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
    "Wd": WeightingDefinition(0.4, 100.0, 2.0, 2.0, 0.63),
    "Wc": WeightingDefinition(0.4, 100.0, 8.0, 8.0, 0.63),
    "We": WeightingDefinition(0.4, 100.0, 1.0, 1.0, 0.63),
})


def check_sample_rate(fs_hz: float) -> None:
    """Raise ValueError when ``fs_hz`` is below :data:`MIN_SAMPLE_RATE_HZ`."""
    if not fs_hz >= MIN_SAMPLE_RATE_HZ:
        raise ValueError(f"sample rate {fs_hz:g} Hz is below the {MIN_SAMPLE_RATE_HZ:g} Hz "
                         "that the ride and shock filters need")


def _definition(name: str) -> WeightingDefinition:
    try:
        return WEIGHTINGS[name]
    except KeyError:
        raise ValueError(f"unknown weighting {name!r}; known: {', '.join(WEIGHTINGS)}") from None


def analog_stages(name: str, omega: Callable[[float], float] | None = None
                  ) -> list[tuple[np.ndarray, np.ndarray]]:
    """The weighting's stages as (numerator, denominator) polynomials in ``s``, highest power first.

    ``omega`` maps a frequency in Hz to the angular frequency used for the corner (rad/s);
    default ``2 pi f``. The gain K is in the first stage's numerator.
    """
    d = _definition(name)
    omega = omega or (lambda f_hz: 2.0 * math.pi * f_hz)
    w1, w2, w4 = omega(d.f1), omega(d.f2), omega(d.f4)
    high_pass = (d.gain * np.array([1.0, 0.0, 0.0]), np.array([1.0, math.sqrt(2.0) * w1, w1**2]))
    low_pass = (np.array([w2**2]), np.array([1.0, math.sqrt(2.0) * w2, w2**2]))
    if d.f3 is None:
        transition_num = np.array([w4**2])
    else:
        w3 = omega(d.f3)
        transition_num = np.array([w4**2 / w3, w4**2])
    stages = [high_pass, low_pass, (transition_num, np.array([1.0, w4 / d.q4, w4**2]))]
    if d.f5 is not None:
        w5, w6 = omega(d.f5), omega(d.f6)
        stages.append((np.array([1.0, w5 / d.q5, w5**2]), np.array([1.0, w6 / d.q6, w6**2])))
    return stages


def analog_response(name: str, f_hz: np.ndarray | float) -> np.ndarray:
    """Complex analog response ``W(j 2 pi f)`` of the weighting at ``f_hz`` (any shape)."""
    s = 2j * math.pi * np.asarray(f_hz, dtype=float)
    response = np.ones_like(s)
    for num, den in analog_stages(name):
        response = response * np.polyval(num, s) / np.polyval(den, s)
    return response


def band_factors(name: str) -> np.ndarray:
    """|W| at the 20 exact band centres 1-80 Hz, shape (20,)."""
    return np.abs(analog_response(name, BAND_CENTRES_HZ))


def weighting_sos(name: str, fs_hz: float) -> np.ndarray:
    """Second-order sections, shape (n_stages, 6), of the weighting at sample rate ``fs_hz``.

    Bilinear transform of each stage with its corner frequencies pre-warped to ``fs_hz``.
    """
    check_sample_rate(fs_hz)

    def prewarped(f_hz: float) -> float:
        return 2.0 * fs_hz * math.tan(math.pi * f_hz / fs_hz)

    sections = []
    for num, den in analog_stages(name, prewarped):
        b, a = signal.bilinear(num, den, fs=fs_hz)
        b = np.concatenate([np.zeros(3 - len(b)), b])
        sections.append(np.concatenate([b, a]) / a[0])
    return np.array(sections)


def sosfilt_steady_start(sos: np.ndarray, x: np.ndarray, initial: float) -> np.ndarray:
    """Causal ``sosfilt`` of ``x`` (shape (n,)) from the steady state for the constant ``initial``.

    With ``initial`` the signal's first value the filter starts as if the signal had stood there
    forever: an offset at the first sample (gravity, a static load) then causes no step transient.
    """
    zi = signal.sosfilt_zi(sos) * initial
    filtered, _ = signal.sosfilt(sos, x, zi=zi)
    return filtered


def filter_oversampled(x: np.ndarray, fs_hz: float, design: Callable[[float], np.ndarray],
                       zero_phase: bool = False) -> np.ndarray:
    """Filter ``x`` (shape (n,), sampled at ``fs_hz``) at an internal rate >= FILTER_RATE_HZ.

    ``design(rate_hz)`` returns the second-order sections for that rate. The signal is
    interpolated by ``factor = ceil(FILTER_RATE_HZ / fs_hz)``, filtered (causal from the steady
    state at ``x[0]``, or zero-phase ``sosfiltfilt``) and every factor-th sample is returned:
    shape (n,), aligned with ``x``. The steady state is taken at ``x[0]`` itself, not at the
    interpolated first sample, which carries the interpolator's 0.07 % image ripple.
    """
    x = np.asarray(x, dtype=float)
    check_sample_rate(fs_hz)
    factor = math.ceil(FILTER_RATE_HZ / fs_hz)
    fine = signal.resample_poly(x, factor, 1, padtype="line") if factor > 1 else x
    sos = design(factor * fs_hz)
    if zero_phase:
        filtered = signal.sosfiltfilt(sos, fine)
    else:
        filtered = sosfilt_steady_start(sos, fine, initial=x[0])
    return filtered[::factor]


def weight_signal(acc: np.ndarray, fs_hz: float, name: str) -> np.ndarray:
    """Frequency-weighted time signal, same shape (n,) and unit as ``acc`` (e.g. m/s^2).

    Causal, at an internal rate >= FILTER_RATE_HZ (:func:`filter_oversampled`), from the steady
    state at the first sample. The transient of the signal's own onset remains: evaluate after
    the settle time (about 3 s for the 0.4 Hz band limit, whose poles decay with a 0.56 s time
    constant).
    """
    return filter_oversampled(acc, fs_hz, lambda rate_hz: weighting_sos(name, rate_hz))


def periodogram_psd(x: np.ndarray, fs_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided periodogram of the whole record ``x`` (shape (n,)): frequencies (Hz) and
    density (unit^2/Hz).

    Rectangular window, mean removed: bins ``1/T`` apart (finest possible resolution, which
    the 0.23 Hz wide 1 Hz band needs) and, by Parseval, ``sum(density) * df`` equals the
    variance of ``x`` exactly.
    """
    return signal.periodogram(np.asarray(x, dtype=float), fs=fs_hz, window="boxcar",
                              detrend="constant", scaling="density")


def band_rms(acc: np.ndarray, fs_hz: float) -> np.ndarray:
    """RMS of ``acc`` (shape (n,)) in each of the 20 bands 1-80 Hz, shape (20,), unit of ``acc``.

    Power of the periodogram bins with ``lower edge <= f < upper edge``.
    """
    check_sample_rate(fs_hz)
    f, density = periodogram_psd(acc, fs_hz)
    inside = (f[None, :] >= BAND_EDGES_HZ[:, :1]) & (f[None, :] < BAND_EDGES_HZ[:, 1:])
    return np.sqrt(inside @ density * (f[1] - f[0]))


def band_weighted_rms(acc: np.ndarray, fs_hz: float, name: str) -> float:
    """Band-method weighted RMS ``sqrt(sum_i (W_i a_i)^2)`` over the 20 bands, unit of ``acc``."""
    return float(np.sqrt(np.sum((band_factors(name) * band_rms(acc, fs_hz)) ** 2)))
