"""What an engineer looks at in one run, from its ``timeseries.csv`` (channels of study.run.simulate):
seat and hull vertical acceleration against time, the ISO 2631-1 weighted PSD of the driver's seat,
the road-wheel loads and the driver's absorbed power.

Used for one representative run per study in the report (the completed training run with the
median first response) and, on demand, for any run folder (``run-study report --run DIR``).

Every figure is page-wide with its legend beside the data. Many channels are never overlaid: the
seats get a panel each (the hull's centre of mass drawn thin and grey behind them), the twelve
road wheels an envelope per side with the extreme wheel named. A wheel load below zero (the
contact pulling the wheel towards the track, which a real contact cannot) is marked and said in
words. Frequencies are on a log axis over the band ISO 2631-1 weights (0.5-80 Hz) with its
one-third-octave bands shaded, levels clipped to the signal's own range, the resolution stated.
A limit far above the signal is written at the top of the plot, not drawn as a line that would
flatten the signal onto the floor.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from study.report.figures import Figure, slug
from study.report.inputs import Run, StudyData
from study.report.plotting import (ISO_RANGE_HZ, LEGEND_WIDTH_IN, PSD_DECADES, clip_levels, frequency_axis, in_band,
                                   legend_beside, new_figure, rc, svg_markup)

#: Welch segment of the PSD [s] (shorter records use their whole length): 0.5 Hz resolution.
PSD_SEGMENT_S = 2.0
#: Moving-average window of the instantaneous absorbed power [s].
POWER_WINDOW_S = 0.5
#: A limit more than this many times the largest plotted value is written, not drawn.
LIMIT_DRAWN_UP_TO = 1.5
SEATS = (("driver_az_mps2", "driver seat z", "tab:blue"), ("gunner_az_mps2", "gunner seat z", "tab:green"))
HULL = ("hull_az_mps2", "hull CoM z", "0.55")
HORIZONTAL = (("driver_ax_mps2", "driver seat x", "tab:red"), ("driver_ay_mps2", "driver seat y", "tab:purple"))
TIME_LABEL = "Time from the start of driving [s]"


def representative_run(data: StudyData) -> Run | None:
    """The completed training run with a timeseries.csv whose first response is the median one."""
    resp = data.responses[0] if data.responses else None
    runs = [r for r in data.train if r.completed and (data.run_dir(r) / "timeseries.csv").is_file()
            and (resp is None or r.values.get(resp) is not None)]
    if not runs:
        return None
    runs.sort(key=lambda r: r.values.get(resp) or 0.0)
    return runs[(len(runs) - 1) // 2]


def run_figures(ts: dict[str, np.ndarray], name: str, power_limit_w: float | None = 6.0,
                label: str | None = None) -> list[Figure]:
    """The four figures of one run's time series; ``name`` goes into their ids, ``label`` (default
    ``name``) into their titles."""
    t = np.asarray(ts["time_s"], float)
    fs = (len(t) - 1) / (t[-1] - t[0]) if len(t) > 1 and t[-1] > t[0] else None
    named = (name, label or name)
    figures = [_seat_figure(ts, t, named)]
    if fs is not None:
        figures.append(_psd_figure(ts, fs, named))
    loads = _loads_figure(ts, t, named)
    figures += [loads] if loads else []
    if fs is not None and "driver_az_mps2" in ts:
        figures.append(_power_figure(ts, t, fs, named, power_limit_w))
    return figures


def _rms(x) -> float:
    return float(np.sqrt(np.mean(np.square(np.asarray(x, float)))))


def _seat_figure(ts, t, named: tuple[str, str]) -> Figure:
    name, label = named
    key = f"figure-run-seat-{slug(name)}"
    seats = [s for s in SEATS if s[0] in ts]
    horizontal = [h for h in HORIZONTAL if h[0] in ts]
    rows = len(seats) + (1 if horizontal else 0) or 1
    with rc(key):
        fig, axes = new_figure(1.75 * rows + 1.0, rows=rows, right_in=LEGEND_WIDTH_IN, top_in=0.4, hspace=0.12,
                               share_y=False)
        axes = np.atleast_1d(axes)
        for ax, (channel, what, colour) in zip(axes, seats):
            if HULL[0] in ts:
                ax.plot(t, ts[HULL[0]], lw=0.8, color=HULL[2], zorder=2,
                        label=f"{HULL[1]} (RMS {_rms(ts[HULL[0]]):.2f} m/s²)")
            ax.plot(t, ts[channel], lw=0.9, color=colour, zorder=3, label=f"{what} (RMS {_rms(ts[channel]):.2f} m/s²)")
            ax.set_ylabel("[m/s²]")
            legend_beside(ax)
        if horizontal:
            ax = axes[len(seats)]
            for channel, what, colour in horizontal:
                ax.plot(t, ts[channel], lw=0.8, color=colour, label=f"{what} (RMS {_rms(ts[channel]):.2f} m/s²)")
            ax.set_ylabel("[m/s²]")
            legend_beside(ax)
        if len(seats) > 1:  # the seats on one scale, so that their amplitudes compare
            low = min(ax.get_ylim()[0] for ax in axes[:len(seats)])
            high = max(ax.get_ylim()[1] for ax in axes[:len(seats)])
            for ax in axes[:len(seats)]:
                ax.set_ylim(low, high)
        axes[-1].set_xlabel(TIME_LABEL)
        axes[0].set_title(f"Seat and hull acceleration, {label}", loc="left")
        svg = svg_markup(fig, key, "seat acceleration time history")
    return Figure(key, f"Seat acceleration time history, seat against hull centre of mass, {label}",
                  "Unweighted accelerations as simulated (sampled signals of timeseries.csv), their RMS in the legends: "
                  "one panel per seat, vertical (z), with the hull's centre of mass (CoM, grey) behind it, on one "
                  "scale; the driver's seat longitudinal (x) and lateral (y) at the bottom. The seats sit ahead of and above "
                  "the centre of mass, so hull pitch adds to their vertical motion.", svg, name)


def _psd_figure(ts, fs: float, named: tuple[str, str]) -> Figure:
    from scipy import signal

    from study.metrics.weighting import weight_signal

    name, label = named
    key = f"figure-run-psd-{slug(name)}"
    top_hz = min(ISO_RANGE_HZ[1], fs / 2)
    resolution = None
    with rc(key):
        fig, ax = new_figure(4.4, right_in=LEGEND_WIDTH_IN, top_in=0.95)
        shown = []
        for channel, weighting, what, colour in (("driver_az_mps2", "Wk", "z, Wk-weighted", "tab:blue"),
                                                 ("driver_ax_mps2", "Wd", "x, Wd-weighted", "tab:red"),
                                                 ("driver_ay_mps2", "Wd", "y, Wd-weighted", "tab:purple")):
            if channel not in ts:
                continue
            x = np.asarray(ts[channel], float)
            nperseg = min(len(x), int(PSD_SEGMENT_S * fs))
            resolution = fs / nperseg
            f, p = signal.welch(weight_signal(x, fs, weighting), fs, nperseg=nperseg)
            shown.append(in_band(f, p, top_hz))
            ax.plot(*shown[-1], color=colour, lw=1.3, label=what, zorder=3)
            if channel == "driver_az_mps2":
                f, p = signal.welch(x - x.mean(), fs, nperseg=nperseg)
                shown.append(in_band(f, p, top_hz))
                ax.plot(*shown[-1], color=colour, lw=0.8, ls=":", label="z, unweighted", zorder=3)
        ax.set_yscale("log")
        clip_levels(ax, np.concatenate([p for _, p in shown]) if shown else [])
        frequency_axis(ax, top_hz)
        ax.set_xlabel("Frequency [Hz] (log scale; shaded: every other one-third-octave band of ISO 2631-1)")
        ax.set_ylabel("PSD [(m/s²)²/Hz]")
        ax.set_title(f"Driver seat acceleration PSD (ISO 2631-1 weighted), {label}", loc="left", pad=22)
        legend_beside(ax)
        svg = svg_markup(fig, key, "weighted PSD of the driver seat")
    span = f"{ISO_RANGE_HZ[0]:g}-{top_hz:g} Hz" + (f" (the Nyquist frequency of the {fs:g} Hz samples)"
                                                     if top_hz < ISO_RANGE_HZ[1] else "")
    return Figure(key, f"ISO 2631-1 weighted PSD of the driver-seat acceleration, {label}",
                  f"Welch PSD (Hann segments of {PSD_SEGMENT_S:g} s, or the whole record when shorter; frequency "
                  f"resolution {resolution:.2g} Hz) of the driver's seat acceleration weighted as for the comfort "
                  f"indices: Wk on z, Wd on x and y; dotted: z unweighted. Shown over {span} on log axes, levels down "
                  f"to {PSD_DECADES:g} decades below the peak; shaded: every other one-third-octave band 1-80 Hz "
                  "(the paper's 20 bands), centres on the top axis. The weighted z spectrum is what y2 integrates."
                  if resolution is not None else "No acceleration channel of the driver's seat was recorded.",
                  svg, name)


@dataclass(frozen=True)
class WheelLoad:
    """One road wheel's load channel: its side, wheel number (1 at the front), largest and smallest
    value [N] and when [s]."""

    channel: str
    side: str
    wheel: str
    peak_n: float
    peak_s: float
    low_n: float
    low_s: float

    @property
    def name(self) -> str:
        """``wheel 3 right``."""
        return f"wheel {self.wheel} {self.side}"


def wheel_loads(ts: dict[str, np.ndarray]) -> list[WheelLoad]:
    """Every ``load_wheel<i>_<side>_n`` channel of a time series, left then right, by wheel."""
    t = np.asarray(ts["time_s"], float)
    found = []
    for side in ("left", "right"):
        channels = sorted((c for c in ts if c.startswith("load_wheel") and c.endswith(f"_{side}_n")),
                          key=lambda c: int("".join(ch for ch in c.split("_")[1] if ch.isdigit()) or 0))
        for channel in channels:
            x = np.asarray(ts[channel], float)
            hi, lo = int(np.argmax(x)), int(np.argmin(x))
            found.append(WheelLoad(channel, side, channel.split("_")[1].replace("wheel", ""),
                                   float(x[hi]), float(t[hi]), float(x[lo]), float(t[lo])))
    return found


def pulling(loads: list[WheelLoad]) -> list[WheelLoad]:
    """The wheels whose load goes below zero, lowest first."""
    return sorted((w for w in loads if w.low_n < 0.0), key=lambda w: w.low_n)


def _loads_figure(ts, t, named: tuple[str, str]) -> Figure | None:
    loads = wheel_loads(ts)
    sides = [(side, [w for w in loads if w.side == side]) for side in ("left", "right")]
    sides = [(side, wheels) for side, wheels in sides if wheels]
    if not sides:
        return None
    name, label = named
    key = f"figure-run-wheel-loads-{slug(name)}"
    pulled = pulling(loads)
    with rc(key):
        fig, axes = new_figure(2.1 * len(sides) + 1.0, rows=len(sides), right_in=LEGEND_WIDTH_IN, top_in=0.4,
                               hspace=0.12)
        axes = np.atleast_1d(axes)
        for ax, (side, wheels) in zip(axes, sides):
            kn = np.array([np.asarray(ts[w.channel], float) for w in wheels]) / 1e3
            ax.fill_between(t, kn.min(axis=0), kn.max(axis=0), color="tab:blue", alpha=0.3, lw=0, zorder=1,
                            label=f"range of the {len(wheels)} wheels")
            ax.plot(t, kn.mean(axis=0), color="tab:blue", lw=1.0, zorder=2, label="mean of the wheels")
            top = max(wheels, key=lambda w: w.peak_n)
            ax.plot(t, np.asarray(ts[top.channel]) / 1e3, color="tab:red", lw=0.7, zorder=3,
                    label=f"wheel {top.wheel}: peak {top.peak_n / 1e3:.1f} kN at {top.peak_s:.2f} s")
            low = min(wheels, key=lambda w: w.low_n)
            if low.low_n < 0:
                ax.plot(t, np.asarray(ts[low.channel]) / 1e3, color="black", lw=0.7, zorder=3,
                        label=f"wheel {low.wheel}: {low.low_n / 1e3:.1f} kN at {low.low_s:.2f} s (pulls)")
                ax.plot([low.low_s], [low.low_n / 1e3], "v", color="black", ms=7, zorder=4)
                ax.axhspan(min(ax.get_ylim()[0], low.low_n / 1e3 * 1.1), 0.0, color="tab:red", alpha=0.08, lw=0,
                           zorder=0, label="below zero: the contact pulls")
                ax.axhline(0.0, color="tab:red", lw=0.8, zorder=2)
            else:
                ax.plot([], [], " ", label=f"lowest: wheel {low.wheel}, {low.low_n / 1e3:.1f} kN")
            ax.set_ylabel(f"{side} track [kN]")
            legend_beside(ax)
        axes[-1].set_xlabel(TIME_LABEL)
        axes[0].set_title(f"Road-wheel vertical loads, {label}", loc="left")
        svg = svg_markup(fig, key, "road-wheel loads")
    peak = max(loads, key=lambda w: w.peak_n)
    said = (f" {len(pulled)} wheel load{'s go' if len(pulled) > 1 else ' goes'} below zero, the lowest {pulled[0].name} "
            f"at {pulled[0].low_n / 1e3:.1f} kN ({pulled[0].low_s:.2f} s): the contact pulls the wheel towards the "
            "track there, which a real wheel on a track cannot (it would lift off); read those loads, and the "
            "motion they drive, as the contact model's, not the vehicle's." if pulled else
            f" No load goes below zero (lowest {min(loads, key=lambda w: w.low_n).low_n / 1e3:.1f} kN).")
    return Figure(key, f"Road-wheel vertical loads, {label}",
                  f"Contact load of the road wheels on the track, one panel per side (wheel 1 at the front): the range "
                  f"of the {len(loads) // len(sides)} wheels shaded, their mean, and the wheel with the largest load "
                  f"(largest of all: {peak.name}, {peak.peak_n / 1e3:.1f} kN at {peak.peak_s:.2f} s)." + said
                  + " The paper reports wheel-load peaks of 75-150 kN in its wall crossing.", svg, name)


def _power_figure(ts, t, fs: float, named: tuple[str, str], limit_w: float | None) -> Figure:
    from study.metrics.absorbed_power import absorbed_power_sos
    from study.metrics.weighting import filter_oversampled

    name, label = named
    key = f"figure-run-absorbed-power-{slug(name)}"
    power = filter_oversampled(np.asarray(ts["driver_az_mps2"], float), fs, absorbed_power_sos) ** 2
    window = max(1, int(POWER_WINDOW_S * fs))
    moving = np.convolve(power, np.ones(window) / window, mode="same")
    running = np.cumsum(power) / np.arange(1, len(power) + 1)
    highest = float(max(np.max(moving), np.max(running)))
    drawn = limit_w is not None and limit_w <= LIMIT_DRAWN_UP_TO * highest
    with rc(key):
        fig, ax = new_figure(3.6, right_in=LEGEND_WIDTH_IN, top_in=0.4)
        ax.plot(t, moving, lw=0.8, color="tab:orange", label=f"{POWER_WINDOW_S:g} s moving average")
        ax.plot(t, running, lw=1.6, color="tab:blue", label=f"running mean; at the end {running[-1]:.3g} W")
        if drawn:
            ax.axhline(limit_w, color="red", ls="--", lw=1.1, label=f"limit {limit_w:g} W")
            ax.set_ylim(0, max(limit_w, highest) * 1.1)
        else:
            ax.set_ylim(0, highest * 1.15 if highest > 0 else 1.0)
            if limit_w is not None:
                ax.plot([], [], " ", label=f"limit {limit_w:g} W ({limit_w / max(running[-1], 1e-12):.0f} x the "
                                           "index): off scale")
        ax.set_xlabel(TIME_LABEL)
        ax.set_ylabel("Absorbed power [W]")
        ax.set_title(f"Driver absorbed power (vertical), {label}", loc="left")
        legend_beside(ax)
        svg = svg_markup(fig, key, "driver absorbed power")
    limit_text = ("" if limit_w is None else f" The limit {limit_w:g} W is drawn dashed." if drawn else
                  f" The limit {limit_w:g} W is {limit_w / max(running[-1], 1e-12):.0f} times the index and is not "
                  "drawn: the axis fits the signal, so that its course stays readable.")
    return Figure(key, f"Driver absorbed power, {label}",
                  "The squared output of the absorbed-power filter (Pradko and Lee; input: the driver's seat vertical "
                  f"acceleration) averaged over {POWER_WINDOW_S:g} s and from the start; the running mean at the end "
                  f"of the record is {running[-1]:.3g} W (evaluated from the start of the record)." + limit_text,
                  svg, name)
