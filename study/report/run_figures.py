"""What an engineer looks at in one run, from its ``timeseries.csv`` (channels of study.run.simulate):
seat and hull vertical acceleration against time, the ISO 2631-1 weighted PSD of the driver's seat,
the road-wheel loads and the driver's absorbed power.

Used for one representative run per study in the report (the completed training run with the
median first response) and, on demand, for any run folder (``run-study report --run DIR``).
"""
from __future__ import annotations


import numpy as np

from study.report.figures import Figure, _colours, _new_figure, _rc, _svg, slug
from study.report.inputs import Run, StudyData

#: Welch segment of the PSD [s] (shorter records use their whole length): 0.5 Hz resolution.
PSD_SEGMENT_S = 2.0
#: Moving-average window of the instantaneous absorbed power [s].
POWER_WINDOW_S = 0.5
SEAT_AXES = (("driver_az_mps2", "driver seat, vertical", "tab:blue"),
             ("gunner_az_mps2", "gunner seat, vertical", "tab:green"),
             ("hull_az_mps2", "hull centre of mass, vertical", "0.35"))


def representative_run(data: StudyData) -> Run | None:
    """The completed training run with a timeseries.csv whose first response is the median one."""
    resp = data.responses[0] if data.responses else None
    runs = [r for r in data.train if r.completed and (data.run_dir(r) / "timeseries.csv").is_file()
            and (resp is None or r.values.get(resp) is not None)]
    if not runs:
        return None
    runs.sort(key=lambda r: r.values.get(resp) or 0.0)
    return runs[(len(runs) - 1) // 2]


def run_figures(ts: dict[str, np.ndarray], name: str, power_limit_w: float | None = 6.0) -> list[Figure]:
    """The four figures of one run's time series; ``name`` goes into titles and ids."""
    t = np.asarray(ts["time_s"], float)
    fs = (len(t) - 1) / (t[-1] - t[0]) if len(t) > 1 and t[-1] > t[0] else None
    figures = [_seat_figure(ts, t, name)]
    if fs is not None:
        figures.append(_psd_figure(ts, fs, name))
    loads = _loads_figure(ts, t, name)
    figures += [loads] if loads else []
    if fs is not None and "driver_az_mps2" in ts:
        figures.append(_power_figure(ts, t, fs, name, power_limit_w))
    return figures


def _seat_figure(ts, t, name: str) -> Figure:
    key = f"figure-run-seat-{slug(name)}"
    with _rc(key):
        fig, axes = _new_figure((6.4, 4.6), rows=2, bottom=0.1, top=0.93, hspace=0.12)
        for channel, label, colour in SEAT_AXES:
            if channel in ts:
                axes[0].plot(t, ts[channel], lw=0.7 if channel != "hull_az_mps2" else 1.1, color=colour, label=label)
        axes[0].set_ylabel("vertical [m/s²]")
        axes[0].legend(fontsize=7, ncol=3, loc="upper right")
        for channel, label, colour in (("driver_ax_mps2", "driver x", "tab:red"), ("driver_ay_mps2", "driver y", "tab:purple")):
            if channel in ts:
                axes[1].plot(t, ts[channel], lw=0.7, color=colour, label=label)
        axes[1].set_ylabel("horizontal [m/s²]")
        axes[1].set_xlabel("Time from the start of driving [s]")
        axes[1].legend(fontsize=7, ncol=2, loc="upper right")
        axes[0].set_title(f"Seat and hull acceleration, {name}")
        svg = _svg(fig, key, "seat acceleration time history")
    return Figure(key, f"Seat acceleration time history, seat against hull centre of mass, {name}",
                  "Unweighted accelerations as simulated (sampled signals of timeseries.csv): the driver's and gunner's "
                  "seats and the hull's centre of mass (vertical, top), the driver's seat longitudinal and lateral "
                  "(bottom). The seats sit ahead of and above the centre of mass, so hull pitch adds to their "
                  "vertical motion.", svg, name)


def _psd_figure(ts, fs: float, name: str) -> Figure:
    from scipy import signal

    from study.metrics.weighting import weight_signal

    key = f"figure-run-psd-{slug(name)}"
    with _rc(key):
        fig, ax = _new_figure()
        for channel, weighting, label, colour in (("driver_az_mps2", "Wk", "z, Wk-weighted", "tab:blue"),
                                                  ("driver_ax_mps2", "Wd", "x, Wd-weighted", "tab:red"),
                                                  ("driver_ay_mps2", "Wd", "y, Wd-weighted", "tab:purple")):
            if channel not in ts:
                continue
            x = np.asarray(ts[channel], float)
            nperseg = min(len(x), int(PSD_SEGMENT_S * fs))
            f, p = signal.welch(weight_signal(x, fs, weighting), fs, nperseg=nperseg)
            ax.semilogy(f[1:], np.maximum(p[1:], 1e-12), color=colour, lw=1.1, label=label)
            if channel == "driver_az_mps2":
                f, p = signal.welch(x - x.mean(), fs, nperseg=nperseg)
                ax.semilogy(f[1:], np.maximum(p[1:], 1e-12), color=colour, lw=0.6, ls=":", label="z, unweighted")
        ax.set_xlim(0.5, min(80.0, fs / 2))
        ax.set_xlabel("Frequency [Hz]")
        ax.set_ylabel("PSD [(m/s²)²/Hz]")
        ax.set_title(f"Driver seat acceleration PSD (ISO 2631-1 weighted), {name}")
        ax.legend(fontsize=7)
        svg = _svg(fig, key, "weighted PSD of the driver seat")
    return Figure(key, f"ISO 2631-1 weighted PSD of the driver-seat acceleration, {name}",
                  f"Welch PSD ({PSD_SEGMENT_S:g} s segments, or the whole record when shorter) of the driver's seat "
                  "acceleration weighted as for the comfort indices: Wk on z, Wd on x and y; dotted: z unweighted. "
                  "The weighted z spectrum is what y2 integrates.", svg, name)


def _loads_figure(ts, t, name: str) -> Figure | None:
    sides = [(side, [c for c in ts if c.startswith("load_wheel") and c.endswith(f"_{side}_n")]) for side in ("left", "right")]
    sides = [(side, sorted(cs)) for side, cs in sides if cs]
    if not sides:
        return None
    key = f"figure-run-wheel-loads-{slug(name)}"
    with _rc(key):
        fig, axes = _new_figure((6.4, 2.3 * len(sides) + 0.6), rows=len(sides), bottom=0.12, top=0.92, hspace=0.15)
        axes = np.atleast_1d(axes)
        for ax, (side, channels) in zip(axes, sides):
            for colour, channel in zip(_colours(len(channels)), channels):
                wheel = channel.split("_")[1].replace("wheel", "")
                ax.plot(t, np.asarray(ts[channel]) / 1e3, lw=0.8, color=colour, label=f"wheel {wheel}")
            ax.set_ylabel(f"{side} [kN]")
            ax.legend(fontsize=6.5, ncol=6, loc="upper right")
        axes[-1].set_xlabel("Time from the start of driving [s]")
        axes[0].set_title(f"Road-wheel vertical loads, {name}")
        svg = _svg(fig, key, "road-wheel loads")
    peak = max(float(np.max(ts[c])) for _, cs in sides for c in cs)
    return Figure(key, f"Road-wheel vertical loads, {name}",
                  f"Contact load of each road wheel on the track, left and right (wheel 1 at the front); largest "
                  f"{peak / 1e3:.1f} kN. The paper reports wheel-load peaks of 75-150 kN in its wall crossing.", svg, name)


def _power_figure(ts, t, fs: float, name: str, limit_w: float | None) -> Figure:
    from study.metrics.absorbed_power import absorbed_power_sos
    from study.metrics.weighting import filter_oversampled

    key = f"figure-run-absorbed-power-{slug(name)}"
    power = filter_oversampled(np.asarray(ts["driver_az_mps2"], float), fs, absorbed_power_sos) ** 2
    window = max(1, int(POWER_WINDOW_S * fs))
    moving = np.convolve(power, np.ones(window) / window, mode="same")
    running = np.cumsum(power) / np.arange(1, len(power) + 1)
    with _rc(key):
        fig, ax = _new_figure()
        ax.plot(t, moving, lw=0.8, color="tab:orange", label=f"{POWER_WINDOW_S:g} s moving average")
        ax.plot(t, running, lw=1.6, color="tab:blue", label="running mean (the index P at the end)")
        if limit_w is not None:
            ax.axhline(limit_w, color="red", ls="--", lw=1.1, label=f"limit {limit_w:g} W")
        ax.set_xlabel("Time from the start of driving [s]")
        ax.set_ylabel("Absorbed power [W]")
        ax.set_title(f"Driver absorbed power (vertical), {name}")
        ax.legend(fontsize=7)
        svg = _svg(fig, key, "driver absorbed power")
    return Figure(key, f"Driver absorbed power, {name}",
                  "The squared output of the absorbed-power filter (Pradko and Lee; input: the driver's seat vertical "
                  f"acceleration) averaged over {POWER_WINDOW_S:g} s and from the start; the running mean at the end "
                  f"of the record is {running[-1]:.3g} W (evaluated from the start of the record).", svg, name)
