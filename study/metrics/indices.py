"""The paper's responses y1..y5 and companions from one simulation's timeseries.

Entry point: :func:`compute_responses`. Around it the index formulas it shares with the
``metrics`` command: total value, crest factor, VDV, comfort class, and the time-base checks.

Filter transients: every time-domain filter runs over the whole record, starting from the
steady state for a signal that stood at its first sample forever (``sosfilt_zi`` times the
first sample, so an offset causes no step), and the statistics are taken only inside the
evaluation window ``[start_s, end_s]``. The samples before ``start_s`` thus warm the filters up;
set ``start_s`` past the settling phase of the simulation and at least 3 s after the record's
start (the 0.4 Hz band limit of the ISO weightings decays with a 0.56 s time constant, 5 time
constants leave < 1 %). The band method and the frequency-domain absorbed power and travel use
the window's samples only.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from study.metrics.absorbed_power import absorbed_power_frequency, absorbed_power_time
from study.metrics.shock import SHOCK_LIMIT_MPS2, shock_peak
from study.metrics.travel import travel_rms_psd, travel_rms_time
from study.metrics.weighting import band_weighted_rms, weight_signal
from study.shared.responses import PAPER_THRESHOLDS, SHOCK

COMFORT_FACTORS = (1.0, 1.0, 1.0)
HEALTH_FACTORS = (1.4, 1.4, 1.0)
METHODS = ("time", "band")
TIME_STEP_REL_TOL = 0.01

#: The paper's limit of each response (study.shared.responses).
THRESHOLDS = PAPER_THRESHOLDS

#: ISO 2631-1 Annex C comfort reactions with non-overlapping classes: each class ends at the
#: upper bound of its range in the standard ("upper-bound rule"; 0.315, 0.63, 1.0, 1.6, 2.5 m/s^2).
COMFORT_CLASSES = (
    (0.315, "not uncomfortable"),
    (0.63, "a little uncomfortable"),
    (1.0, "fairly uncomfortable"),
    (1.6, "uncomfortable"),
    (2.5, "very uncomfortable"),
    (math.inf, "extremely uncomfortable"),
)

REQUIRED_CHANNELS = (
    "time_s", "driver_ax_mps2", "driver_ay_mps2", "driver_az_mps2",
    "gunner_ax_mps2", "gunner_ay_mps2", "gunner_az_mps2", "travel_wheel1_m",
)
LOAD_CHANNEL = re.compile(r"load_wheel\d+_(left|right)_n")


def rms(x: np.ndarray) -> float:
    """Root mean square of ``x`` (shape (n,)), unit of ``x``."""
    return float(np.sqrt(np.mean(np.square(x))))


def total_value(awx: float, awy: float, awz: float,
                factors: tuple[float, float, float] = COMFORT_FACTORS) -> float:
    """``a_v = sqrt((kx awx)^2 + (ky awy)^2 + (kz awz)^2)`` in m/s^2, comfort factors by default."""
    kx, ky, kz = factors
    return math.sqrt((kx * awx) ** 2 + (ky * awy) ** 2 + (kz * awz) ** 2)


def crest_factor(weighted: np.ndarray) -> float:
    """Peak over RMS of a frequency-weighted signal (shape (n,)), dimensionless; NaN when the
    signal is zero throughout."""
    level = rms(weighted)
    return float(np.max(np.abs(weighted)) / level) if level > 0 else math.nan


def vibration_dose_value(weighted_mps2: np.ndarray, fs_hz: float) -> float:
    """VDV ``(integral a_w^4 dt)^(1/4)`` in m/s^1.75 of a weighted signal (shape (n,), m/s^2)."""
    return float((np.sum(np.asarray(weighted_mps2, dtype=float) ** 4) / fs_hz) ** 0.25)


def comfort_class(av_mps2: float) -> str:
    """ISO 2631-1 Annex C reaction to the total value, by the upper-bound rule of COMFORT_CLASSES.

    A value on a bound belongs to the higher class (0.315 m/s^2 is "a little uncomfortable").
    """
    return next(label for upper, label in COMFORT_CLASSES if av_mps2 < upper)


def first_irregular_step(time_s: np.ndarray, rel_tol: float = TIME_STEP_REL_TOL) -> int | None:
    """Index of the first sample whose step from its predecessor differs from the mean step
    by more than ``rel_tol`` of it (or that does not advance), None when uniform.

    The 1 % default accepts times printed with a few digits and catches dropped, repeated or
    reordered samples and changes of rate.
    """
    t = np.asarray(time_s, dtype=float)
    nominal = (t[-1] - t[0]) / (len(t) - 1)
    steps = np.diff(t)
    bad = np.flatnonzero(~(np.abs(steps - nominal) <= rel_tol * abs(nominal)) | (steps <= 0))
    return int(bad[0]) + 1 if len(bad) else None


def sample_rate_hz(time_s: np.ndarray) -> float:
    """Sample rate in Hz of a uniformly sampled time base (shape (n,), s, n >= 2).

    Raises ValueError when there are fewer than two samples or the steps are not uniform.
    """
    t = np.asarray(time_s, dtype=float)
    if t.ndim != 1 or len(t) < 2:
        raise ValueError("time_s needs at least two samples")
    irregular = first_irregular_step(t)
    if irregular is not None:
        step = t[irregular] - t[irregular - 1]
        raise ValueError(f"time_s is not uniformly sampled: step {step:g} s at sample "
                         f"{irregular} (t = {t[irregular]:g} s), mean step "
                         f"{(t[-1] - t[0]) / (len(t) - 1):g} s")
    return (len(t) - 1) / (t[-1] - t[0])


def evaluation_window(time_s: np.ndarray, start_s: float = 0.0,
                      end_s: float | None = None) -> slice:
    """Slice of the samples with ``start_s <= t <= end_s`` (``end_s`` None: to the end).

    Times within a thousandth of a step count as on the bound. Raises ValueError when the window
    holds fewer than two samples.
    """
    t = np.asarray(time_s, dtype=float)
    tol = 1e-3 * (t[-1] - t[0]) / (len(t) - 1)
    first = int(np.searchsorted(t, start_s - tol, side="left"))
    stop = len(t) if end_s is None else int(np.searchsorted(t, end_s + tol, side="right"))
    if stop - first < 2:
        end = "end" if end_s is None else f"{end_s:g}"
        raise ValueError(f"evaluation window [{start_s:g}, {end}] s holds fewer than two "
                         f"samples of the record {t[0]:g}..{t[-1]:g} s")
    return slice(first, stop)


def axis_weighted_rms(acc_mps2: np.ndarray, fs_hz: float, weighting: str,
                      window: slice = slice(None), method: str = "time") -> float:
    """Weighted RMS in m/s^2 of one axis (shape (n,), m/s^2) inside ``window``.

    ``method`` "time": filter the whole record, RMS over the window; "band": band method on
    the window's samples.
    """
    if method == "time":
        return rms(weight_signal(acc_mps2, fs_hz, weighting)[window])
    return band_weighted_rms(np.asarray(acc_mps2, dtype=float)[window], fs_hz, weighting)


@dataclass(frozen=True)
class SeatIndices:
    """All indices of one seat: Wd on x and y, Wk on z; crest factor and VDV of the z axis."""

    awx_mps2: float
    awy_mps2: float
    awz_mps2: float
    av_mps2: float
    absorbed_power_w: float
    crest_factor: float
    vdv_mps175: float
    shock_peak_mps2: float


def seat_indices(ax_mps2: np.ndarray, ay_mps2: np.ndarray, az_mps2: np.ndarray, fs_hz: float,
                 window: slice = slice(None), method: str = "time",
                 factors: tuple[float, float, float] = COMFORT_FACTORS,
                 shock_zero_phase: bool = False) -> SeatIndices:
    """Indices of one seat's accelerations (each shape (n,), m/s^2, gravity excluded).

    ``method`` chooses time-domain filters or the band method for the weighted RMS and the
    time- or frequency-domain absorbed power; crest factor, VDV and the shock peak always come
    from the time-domain filters.
    """
    awx = axis_weighted_rms(ax_mps2, fs_hz, "Wd", window, method)
    awy = axis_weighted_rms(ay_mps2, fs_hz, "Wd", window, method)
    weighted_z = weight_signal(az_mps2, fs_hz, "Wk")[window]
    if method == "time":
        awz = rms(weighted_z)
        power = absorbed_power_time(az_mps2, fs_hz, window)
    else:
        awz = axis_weighted_rms(az_mps2, fs_hz, "Wk", window, "band")
        power = absorbed_power_frequency(az_mps2, fs_hz, window)
    return SeatIndices(
        awx_mps2=awx, awy_mps2=awy, awz_mps2=awz, av_mps2=total_value(awx, awy, awz, factors),
        absorbed_power_w=power, crest_factor=crest_factor(weighted_z),
        vdv_mps175=vibration_dose_value(weighted_z, fs_hz),
        shock_peak_mps2=shock_peak(az_mps2, fs_hz, window, shock_zero_phase),
    )


@dataclass(frozen=True)
class ResponseSettings:
    """How :func:`compute_responses` evaluates a run.

    - ``start_s``, ``end_s``: evaluation window in the record's time (s); ``end_s`` None = end;
    - ``method``: "time" (weighting filters, time-domain absorbed power and travel RMS) or
      "band" (band method, frequency-domain absorbed power, Welch-PSD travel RMS);
    - ``factors``: multiplying factors (kx, ky, kz) of the total value, COMFORT_FACTORS or
      HEALTH_FACTORS;
    - ``shock_limit_mps2``: the y5 limit (25 as in the paper; SHOCK_LIMIT_2G_MPS2 = 2.5 g);
    - ``shock_zero_phase``: zero-phase instead of causal 30 Hz low pass;
    - ``thresholds``: limits per response key (a dict), THRESHOLDS by default; its y5 entry is
      always ``shock_limit_mps2`` (an explicit y5 entry that differs is an error). The dict
      makes instances unhashable; they pickle.
    """

    start_s: float = 0.0
    end_s: float | None = None
    method: str = "time"
    factors: tuple[float, float, float] = COMFORT_FACTORS
    shock_limit_mps2: float = SHOCK_LIMIT_MPS2
    shock_zero_phase: bool = False
    thresholds: Mapping[str, float] = field(default_factory=lambda: _ride_thresholds(THRESHOLDS))

    def __post_init__(self):
        if self.method not in METHODS:
            raise ValueError(f"method must be one of {METHODS}, not {self.method!r}")
        if len(self.factors) != 3:
            raise ValueError(f"factors must be (kx, ky, kz), not {self.factors!r}")
        if self.end_s is not None and not self.end_s > self.start_s:
            raise ValueError(f"end_s {self.end_s:g} must be after start_s {self.start_s:g}")
        if self.thresholds.get(SHOCK, self.shock_limit_mps2) != self.shock_limit_mps2:
            raise ValueError(f"thresholds[{SHOCK!r}] = {self.thresholds[SHOCK]:g} contradicts "
                             f"shock_limit_mps2 = {self.shock_limit_mps2:g}")
        object.__setattr__(self, "thresholds", {**self.thresholds, SHOCK: self.shock_limit_mps2})


def _ride_thresholds(thresholds: Mapping[str, float]) -> dict[str, float]:
    return {key: limit for key, limit in thresholds.items() if key != SHOCK}


def _checked_channels(timeseries: Mapping[str, np.ndarray],
                      names: list[str]) -> dict[str, np.ndarray]:
    missing = [n for n in REQUIRED_CHANNELS if n not in timeseries]
    if missing:
        raise ValueError(f"timeseries lacks channel(s) {', '.join(missing)}")
    channels = {n: np.asarray(timeseries[n], dtype=float) for n in names}
    length = len(channels["time_s"])
    for name, values in channels.items():
        if values.shape != (length,):
            raise ValueError(f"channel {name} has shape {values.shape}, time_s has ({length},)")
        if not np.all(np.isfinite(values)):
            raise ValueError(f"channel {name} has a non-finite sample at index "
                             f"{int(np.flatnonzero(~np.isfinite(values))[0])}")
    return channels


def compute_responses(timeseries: Mapping[str, np.ndarray],
                      settings: ResponseSettings | None = None) -> dict[str, float]:
    """The paper's responses of one run, each in the unit its key names.

    ``timeseries``: channel name -> array of shape (n,), ``time_s`` uniformly sampled (>= 250 Hz);
    REQUIRED_CHANNELS must be present, ``hull_az_mps2`` and ``load_wheel{i}_{left|right}_n`` are
    used when present. Returns ``y1_driver_av_mps2``, ``y2_driver_awz_mps2``,
    ``y3_travel_rms_m``, ``y4_gunner_av_mps2``, ``y5_shock_peak_mps2``,
    ``driver_absorbed_power_w``, ``driver_crest_factor``, ``driver_vdv_mps175`` (crest factor
    and VDV of the Wk-weighted vertical), and when their channels exist
    ``hull_com_peak_az_mps2`` (largest value of the 30 Hz low-passed hull vertical acceleration,
    processed like y5) and ``wheel_load_peak_n`` (largest raw load over all load channels).
    Everything is evaluated inside the settings' window. Raises ValueError on missing,
    misshapen or non-finite channels, a non-uniform or too slow time base, or an empty window.
    """
    settings = settings or ResponseSettings()
    loads = sorted(n for n in timeseries if LOAD_CHANNEL.fullmatch(n))
    has_hull = "hull_az_mps2" in timeseries
    ch = _checked_channels(timeseries, [*REQUIRED_CHANNELS, *(["hull_az_mps2"] if has_hull else []),
                                        *loads])
    fs = sample_rate_hz(ch["time_s"])
    window = evaluation_window(ch["time_s"], settings.start_s, settings.end_s)
    method, factors = settings.method, settings.factors

    driver = seat_indices(ch["driver_ax_mps2"], ch["driver_ay_mps2"], ch["driver_az_mps2"], fs,
                          window, method, factors, settings.shock_zero_phase)
    gunner_aw = (axis_weighted_rms(ch[f"gunner_a{axis}_mps2"], fs, weighting, window, method)
                 for axis, weighting in (("x", "Wd"), ("y", "Wd"), ("z", "Wk")))
    gunner_av = total_value(*gunner_aw, factors)
    travel = (travel_rms_time(ch["travel_wheel1_m"], window) if method == "time"
              else travel_rms_psd(ch["travel_wheel1_m"], fs, window))
    responses = {
        "y1_driver_av_mps2": driver.av_mps2,
        "y2_driver_awz_mps2": driver.awz_mps2,
        "y3_travel_rms_m": travel,
        "y4_gunner_av_mps2": gunner_av,
        "y5_shock_peak_mps2": driver.shock_peak_mps2,
        "driver_absorbed_power_w": driver.absorbed_power_w,
        "driver_crest_factor": driver.crest_factor,
        "driver_vdv_mps175": driver.vdv_mps175,
    }
    if has_hull:
        responses["hull_com_peak_az_mps2"] = shock_peak(ch["hull_az_mps2"], fs, window,
                                                        settings.shock_zero_phase)
    if loads:
        responses["wheel_load_peak_n"] = float(max(np.max(ch[n][window]) for n in loads))
    return responses


def exceedances(responses: Mapping[str, float],
                thresholds: Mapping[str, float] = THRESHOLDS) -> dict[str, bool]:
    """For each response that has a threshold: True when it exceeds it (strictly greater)."""
    return {key: bool(responses[key] > limit)
            for key, limit in thresholds.items() if key in responses}
