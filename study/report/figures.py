"""The report's figures as inline SVG: response surfaces (the paper's Figures 24-28, one figure per
response with the three surrogates on one colour scale), predicted against simulated at the test
points, y5 against speed per obstacle size, the pass/fail map, and PSDs of the verification records
(threshold speeds: :mod:`study.report.threshold_figures`; one run's: :mod:`study.report.run_figures`).
Roughness is plotted in 1e-4 m³ with the ISO 8608 classes marked, y3 in mm. Figure titles carry no
number: the report numbers them in reading order. Size, fonts, legends and the SVG:
:mod:`study.report.plotting`.

A surrogate's prediction below :data:`study.shared.responses.PHYSICAL_MINIMUM` (every response is a
magnitude) is outside physics: a response surface hatches where it is, its panel says how low it
goes, and the shared colour scale starts at the physical minimum, not at the unphysical value.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from study.report.annex_tables import CHANNEL_LABELS
from study.report.inputs import StudyData, surfaces_of
from study.report.plotting import (LEGEND_WIDTH_IN, PAGE_WIDTH_IN, clip_levels, colours, frequency_axis, legend_beside,
                                   new_figure, rc, svg_markup)
from study.report.study_tables import SPEED
from study.report.roughness import AXIS_FACTOR, AXIS_UNIT, ROUGHNESS_NAMES, mark_classes
from study.report.tables import display_unit, label_of, short_of, unit_of, variable_label
from study.shared.responses import PHYSICAL_MINIMUM, SHOCK
from study.surrogates.registry import BY_NAME as SURROGATES, SURROGATE_NAMES, label as model_label

#: Marker and colour of a surrogate that study.surrogates.registry does not know.
UNKNOWN_MODEL_STYLE = dict(marker="x", color="0.3")
#: Colour levels of a response surface: about this many, at round steps.
SURFACE_LEVELS = 12
#: Size [in] of a response-surface figure: its height, and the widest a panel gets (one surrogate).
SURFACE_HEIGHT_IN = 4.2
SURFACE_PANEL_IN = 3.4


@dataclass
class Figure:
    """One figure: ``key`` is its HTML id, ``svg`` the inline SVG markup."""

    key: str
    title: str
    caption: str
    svg: str
    study: str = ""

    kind = "figure"


def slug(text: str) -> str:
    """``text`` reduced to the characters of an HTML id."""
    return re.sub(r"[^A-Za-z0-9_-]+", "-", str(text)).strip("-") or "x"


def surface_figures(data: StudyData) -> list[Figure]:
    """One figure per response: a row of contour plots, one per surrogate surface in fit.json, on
    one shared colour scale, the study's points on each."""
    if not data.fit:
        return []
    inputs = list(data.fit.get("inputs") or data.variables[:2])
    figures = []
    for resp, entry in data.fit.get("responses", {}).items():
        surfaces = {}
        for surface in surfaces_of(entry):
            surfaces.setdefault(str(surface.get("model") or entry.get("best") or "surrogate"), surface)
        if surfaces:
            order = [m for m in SURROGATE_NAMES if m in surfaces] + [m for m in surfaces if m not in SURROGATE_NAMES]
            figures.append(_surface_figure(data, resp, {m: surfaces[m] for m in order}, inputs,
                                           entry.get("best") if isinstance(entry, dict) else None))
    return figures


def _surface_figure(data: StudyData, resp: str, surfaces: dict[str, dict], inputs: list[str],
                    best: str | None) -> Figure:
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    key = f"figure-surfaces-{slug(data.name)}-{slug(resp)}"
    factor, unit = display_unit(resp)
    grids = {m: (np.asarray(s["x1"], float), np.asarray(s["x2"], float), np.asarray(s["z"], float) * factor)
             for m, s in surfaces.items()}
    lowest = {m: float(np.nanmin(z)) for m, (_, _, z) in grids.items()}
    unphysical = {m: v for m, v in lowest.items() if v < PHYSICAL_MINIMUM}
    low = max(min(lowest.values()), PHYSICAL_MINIMUM * factor)
    high = max(float(np.nanmax(z)) for _, _, z in grids.values())
    levels = surface_levels(low, high)
    limit = (data.meta.get("thresholds") or {}).get(resp)
    shown_limit = limit * factor if limit is not None else None
    drawn = shown_limit is not None and low < shown_limit < high
    n = len(grids)
    with rc(key):
        width = min(PAGE_WIDTH_IN, 2.2 + SURFACE_PANEL_IN * n)
        fig, axes = new_figure(SURFACE_HEIGHT_IN, cols=n, left_in=0.85, right_in=1.35, top_in=0.7, bottom_in=0.65,
                               wspace=0.14, width_in=width)
        axes = np.atleast_1d(axes)
        filled = None
        for ax, (model, (x1, x2, z)) in zip(axes, grids.items()):
            a1, a2 = axis_values(inputs[0], x1), axis_values(inputs[1], x2)
            filled = ax.contourf(a1, a2, np.maximum(z, levels[0]), levels=levels, cmap="viridis")
            if model in unphysical:
                ax.contourf(a1, a2, z, levels=[unphysical[model] - 1.0, PHYSICAL_MINIMUM], colors="white",
                            hatches=["////"], zorder=2)
                ax.contour(a1, a2, z, levels=[PHYSICAL_MINIMUM], colors="black", linewidths=0.8, zorder=2)
            if drawn:
                ax.contour(a1, a2, z, levels=[shown_limit], colors="red", linestyles="--", linewidths=1.5)
            handles = _scatter_points(ax, data, inputs)
            ax.set_title(model_label(model) + (" (selected)" if model == best else "")
                         + (f"\npredicts down to {unphysical[model]:.3g} {unit}: below zero" if model in unphysical else ""),
                         fontsize=10, color="#b3261e" if model in unphysical else "black")
            ax.set_xlabel(axis_label(inputs[0], data=data))
            _mark_roughness(ax, inputs, x1, x2)
        axes[0].set_ylabel(axis_label(inputs[1], data=data))
        for ax in axes[1:]:
            ax.tick_params(labelleft=False)
        box = axes[-1].get_position()
        cax = fig.add_axes((box.x1 + 0.2 / width, box.y0, 0.15 / width, box.height))
        bar = fig.colorbar(filled, cax=cax, ticks=levels, label=f"{short_of(resp)} [{unit}]" if unit else short_of(resp))
        bar.ax.tick_params(labelsize=9)
        if drawn:
            handles.append(Line2D([], [], color="red", ls="--", label=f"limit {shown_limit:g} {unit}"))
        if unphysical:
            handles.append(Patch(facecolor="white", edgecolor="black", hatch="////", label="below zero: outside physics"))
        if handles:
            fig.legend(handles=handles, loc="upper left", bbox_to_anchor=(0.85 / width, 1 - 0.06 / SURFACE_HEIGHT_IN),
                       ncol=len(handles), borderaxespad=0.0)
        svg = svg_markup(fig, key, f"response surfaces of {short_of(resp)}")
    figures = data.kind.paper.surface_figures if data.kind.paper and resp in data.responses else ""
    paper = f"the paper's {figures.format(response=short_of(resp))}" if figures else ""  # the paper has no P surface
    step = levels[1] - levels[0]
    flagged = "; ".join(f"{model_label(m)} predicts down to {v:.3g} {unit}" for m, v in unphysical.items())
    caption = (f"Prediction of each surrogate over the design space on one colour scale: levels every {step:g} {unit} "
               f"from {levels[0]:g} to {levels[-1]:g} {unit} (the colour bar's ticks), the predictions spanning "
               f"{min(lowest.values()):.3g}-{high:.3g} {unit}; dots: training points (red crosses: runs that did not "
               "complete), white triangles: test points"
               + (f"; dashed red: the limit {shown_limit:g} {unit}" if drawn else
                  f"; the limit {shown_limit:g} {unit} lies outside the plotted range" if shown_limit is not None else "")
               + (f". Hatched, outlined in black: a prediction below zero, which an RMS, a peak or a power cannot be "
                  f"({flagged}); the colour scale starts at zero, so that it is not stretched by them"
                  if unphysical else "")
               + (f". As {paper}." if paper else "."))
    names = ", ".join(model_label(m) for m in grids)
    return Figure(key, f"Response surfaces of {label_of(resp)} by {names}, {data.name}", caption, svg, data.name)


def surface_levels(low: float, high: float, n: int = SURFACE_LEVELS) -> np.ndarray:
    """Colour levels at a round step from at or below ``low`` to at or above ``high`` (about ``n`` of
    them): the colour bar's ticks."""
    from matplotlib.ticker import MaxNLocator

    if not high > low:
        return np.linspace(low - 1e-9, low + 1e-9, 3)
    return MaxNLocator(nbins=n, steps=[1, 2, 2.5, 5, 10]).tick_values(low, high)


def axis_values(name: str, values: np.ndarray) -> np.ndarray:
    """Values of a design variable as plotted (Gd(n0) in 1e-4 m³)."""
    return values * AXIS_FACTOR if name in ROUGHNESS_NAMES else values


def _mark_roughness(ax, inputs: list[str], x1: np.ndarray, x2: np.ndarray) -> None:
    for axis, name, values in (("x", inputs[0], x1), ("y", inputs[1], x2)):
        if name in ROUGHNESS_NAMES and len(values):
            mark_classes(ax, float(np.min(values)), float(np.max(values)), axis, inside=True)


def prediction_figure(data: StudyData) -> Figure | None:
    """Predicted against simulated at the test points, one panel per response, every surrogate.

    The prediction is the surrogate's surface in fit.json interpolated bilinearly at the test point
    (the report refits nothing); on the 41 x 41 grids the pipeline writes, that is within the
    surface's own curvature over 1/40 of the range."""
    from matplotlib.ticker import MaxNLocator
    from scipy.interpolate import RegularGridInterpolator

    if not data.fit or not data.test:
        return None
    inputs = list(data.fit.get("inputs") or data.variables[:2])
    panels = []
    for resp, entry in data.fit.get("responses", {}).items():
        tests = [r for r in data.test if r.completed and r.values.get(resp) is not None
                 and all(r.values.get(i) is not None for i in inputs)]
        surfaces = {}
        for surface in surfaces_of(entry):
            surfaces.setdefault(str(surface.get("model") or "surrogate"), surface)
        if tests and surfaces:
            panels.append((resp, tests, surfaces))
    if not panels:
        return None
    key = f"figure-predicted-{slug(data.name)}"
    with rc(key):
        fig, axes = new_figure(3.6, cols=len(panels), share_y=False, left_in=0.8, right_in=LEGEND_WIDTH_IN,
                               top_in=0.4, wspace=0.5)
        axes = np.atleast_1d(axes)
        handles = {}
        for ax, (resp, tests, surfaces) in zip(axes, panels):
            factor, unit = display_unit(resp)
            simulated = np.array([r.values[resp] for r in tests]) * factor
            points = np.array([[r.values[inputs[1]], r.values[inputs[0]]] for r in tests], float)
            values = [simulated]
            for model, surface in surfaces.items():
                grid = RegularGridInterpolator((np.asarray(surface["x2"], float), np.asarray(surface["x1"], float)),
                                               np.asarray(surface["z"], float), bounds_error=False, fill_value=None)
                predicted = grid(points) * factor
                values.append(predicted)
                style = model_style(model)
                handles[model] = ax.scatter(simulated, predicted, s=22, label=model_label(model),
                                            zorder=3, **style)
            low, high = float(np.min(np.concatenate(values))), float(np.max(np.concatenate(values)))
            pad = 0.05 * (high - low or abs(high) or 1.0)
            ax.plot([low - pad, high + pad], [low - pad, high + pad], color="0.4", lw=0.8, ls="--")
            ax.set_xlim(low - pad, high + pad)
            ax.set_ylim(low - pad, high + pad)
            ax.set_title(short_of(resp))
            ax.set_xlabel(f"simulated [{unit}]")
            ax.xaxis.set_major_locator(MaxNLocator(4))
            ax.yaxis.set_major_locator(MaxNLocator(5))
        axes[0].set_ylabel("predicted")
        legend_beside(axes[-1], handles=list(handles.values()))
        svg = svg_markup(fig, key, "predicted against simulated at the test points")
    n = len(panels[0][1])
    return Figure(key, f"Predicted against simulated responses at the {n} test points, {data.name}",
                  "Each surrogate's prediction (its fit.json surface interpolated bilinearly at the test point) "
                  "against the simulated value; dashed: equality. "
                  + ("With fewer than 10 test points the picture, like R², rests on very few points." if n < 10 else ""),
                  svg, data.name)


def _scatter_points(ax, data: StudyData, inputs: list[str]) -> list:
    """Plot training (completed / not) and test points; return their legend handles."""
    def xy(runs):
        pts = [(r.values.get(inputs[0]), r.values.get(inputs[1])) for r in runs]
        pts = np.array([p for p in pts if None not in p], float).reshape(-1, 2)
        return np.column_stack([axis_values(inputs[0], pts[:, 0]), axis_values(inputs[1], pts[:, 1])])

    handles = []
    for runs, style, label in (
            ([r for r in data.train if r.completed], dict(c="black", s=12, marker="o"), "training"),
            ([r for r in data.train if not r.completed], dict(c="red", s=40, marker="x"), "not completed"),
            (data.test, dict(c="white", s=28, marker="^", edgecolors="black", linewidths=0.7), "test")):
        pts = xy(runs)
        if len(pts):
            handles.append(ax.scatter(pts[:, 0], pts[:, 1], label=label, zorder=3, clip_on=False, **style))
    return handles


def grid_figure(data: StudyData) -> Figure | None:
    """y5 against speed, one line per obstacle size (the data of the y5 grid, Table 9 or 10)."""
    sizes = [v for v in data.variables if v != SPEED]
    if not data.kind.crossing or len(sizes) != 1 or SHOCK not in data.columns:
        return None
    size = sizes[0]
    by_size: dict[float, list] = {}
    for run in data.train:
        if run.values.get(size) is not None and run.values.get(SPEED) is not None:
            by_size.setdefault(run.values[size], []).append(run)
    key = f"figure-y5-speed-{slug(data.name)}"
    limit = (data.meta.get("thresholds") or {}).get(SHOCK)
    with rc(key):
        fig, ax = new_figure(4.2, right_in=LEGEND_WIDTH_IN, top_in=0.4)
        for colour, (s, runs) in zip(colours(len(by_size)), sorted(by_size.items())):
            runs = sorted(runs, key=lambda r: r.values[SPEED])
            ok = [(r.values[SPEED], r.values.get(SHOCK)) for r in runs if r.values.get(SHOCK) is not None]
            if ok:
                ax.plot(*zip(*ok), "-o", ms=3, color=colour, label=f"{s:g} {unit_of(size)}")
            bad = [(r.values[SPEED], r.values.get(SHOCK)) for r in runs
                   if not r.completed and r.values.get(SHOCK) is not None]
            if bad:
                ax.plot(*zip(*bad), "x", ms=8, color="red")
        if limit is not None:
            ax.axhline(limit, color="red", ls="--", lw=1.2, label=f"limit {limit:g} m/s²")
        ax.set_xlabel(axis_label(SPEED))
        ax.set_ylabel(axis_label(SHOCK, short=True))
        ax.set_title(f"y5 vs speed per {variable_label(data, size).lower()}", loc="left")
        legend_beside(ax, ncol=2 if len(by_size) > 8 else 1)
        svg = svg_markup(fig, key, "y5 against speed")
    return Figure(key, f"Shock peak y5 against speed per {variable_label(data, size).lower()}, {data.name}",
                  "The training points of the grid table as curves; red crosses: runs that did not complete "
                  "(plotted where a value was recorded); dashed: the limit.", svg, data.name)


#: Outcome markers of the pass/fail map.
OUTCOME_STYLES = {"completed": dict(marker="o", color="tab:green", label="passed (completed)"),
                  "not_passed": dict(marker="X", color="tab:orange", label="did not pass"),
                  "failed": dict(marker="s", color="tab:red", label="failed (no result)")}


def pass_fail_figure(data: StudyData) -> Figure | None:
    """The obstacle grid as a map: every training run at its speed and size, marked by outcome, with
    the geometric limits of passability.json drawn across (the kind's ``passability_limits``,
    study.shared.study_kinds). None for a study whose kind has no geometric limits."""
    sizes = [v for v in data.variables if v != SPEED]
    if not data.kind.passability_limits or len(sizes) != 1 or SPEED not in data.variables:
        return None
    size = sizes[0]
    key = f"figure-pass-fail-{slug(data.name)}"
    limits = [(label, (data.passability or {}).get(data.study_type, {}).get(k))
              for k, label in data.kind.passability_limits]
    limits = [(label, v) for label, v in limits if isinstance(v, (int, float))]
    with rc(key):
        fig, ax = new_figure(4.2, right_in=LEGEND_WIDTH_IN, top_in=0.4)
        for outcome, style in OUTCOME_STYLES.items():
            pts = [(r.values[SPEED], r.values[size]) for r in data.train if r.outcome == outcome
                   and r.values.get(SPEED) is not None and r.values.get(size) is not None]
            if pts:
                ax.scatter(*zip(*pts), s=30, zorder=3, marker=style["marker"], color=style["color"], label=style["label"])
        for (label, value), colour in zip(limits, colours(len(limits) + 3)[3:]):
            ax.axhline(value, color=colour, ls="--", lw=1.1, label=f"{label}: {value:.3f} m")
        ax.set_xlabel(axis_label(SPEED))
        ax.set_ylabel(axis_label(size, data=data))
        ax.set_title(f"Pass/fail map of the {data.kind.obstacle} runs", loc="left")
        legend_beside(ax)
        svg = svg_markup(fig, key, "pass/fail map")
    drawn = ("dashed: the geometric limits of passability.json (Table 8 and the passability results)" if limits else
             "no geometric limits drawn: this study folder has no passability.json")
    return Figure(key, f"Pass/fail map of the {data.kind.obstacle} grid with the geometric limits, {data.name}",
                  f"Every training run at its speed and {variable_label(data, size).lower()}, marked by its outcome; "
                  f"{drawn}.",
                  svg, data.name)


def psd_figures(data: StudyData) -> list[Figure]:
    """Per verification case with PSD data: simulated and measured PSD per channel, log axes over the
    band ISO 2631-1 weights."""
    figures = []
    for case in data.verification or []:
        psd = case.get("psd") if isinstance(case, dict) else None
        if not isinstance(psd, dict) or not psd:
            continue
        key = f"figure-psd-{slug(data.name)}-{slug(case.get('case', 'case'))}"
        steps = set()
        with rc(key):
            fig, axes = new_figure(2.2 * len(psd) + 1.4, rows=len(psd), right_in=LEGEND_WIDTH_IN, top_in=0.95)
            axes = np.atleast_1d(axes)
            for ax, (channel, d) in zip(axes, psd.items()):
                f = np.asarray(d.get("f_hz") or [], float)
                steps |= {round(float(v), 6) for v in np.diff(f)}
                shown = []
                for series, colour, label in (("sim", "tab:blue", "simulated"), ("meas", "tab:orange", "measured")):
                    if d.get(series) is not None and len(d[series]) == len(f):
                        shown.append(np.asarray(d[series], float))
                        ax.plot(f[f > 0], shown[-1][f > 0], color=colour, lw=1.2, label=label, zorder=3)
                ax.set_yscale("log")
                clip_levels(ax, np.concatenate(shown) if shown else [])
                ax.set_ylabel(f"{CHANNEL_LABELS.get(channel, channel).split(' ')[0]} [(m/s²)²/Hz]")
                legend_beside(ax)
            top_hz = max((float(np.max(d.get("f_hz"))) for d in psd.values() if d.get("f_hz")), default=80.0)
            for i, ax in enumerate(axes):
                frequency_axis(ax, top_hz, centres=i == 0)
            axes[-1].set_xlabel("Frequency [Hz] (log scale)")
            axes[0].set_title(f"PSD, {case.get('case', '')}", loc="left", pad=22)
            svg = svg_markup(fig, key, f"PSD of {case.get('case', '')}")
        measured = any(d.get("meas") is not None for d in psd.values())
        resolution = (f"resolution {next(iter(steps)):g} Hz" if len(steps) == 1 else
                      f"bins {min(steps):g}-{max(steps):g} Hz apart" if steps else "resolution not recorded")
        figures.append(Figure(key, f"Power spectral density of the driver-seat acceleration, {case.get('case', '')}",
                              "Simulated" + (" and measured" if measured else " only (no measurement was supplied)")
                              + f" acceleration PSD per axis as verification.json holds it ({resolution}), on log axes "
                              f"from 0.5 Hz; shaded: every other one-third-octave band of ISO 2631-1 (the paper's "
                              "Figures 20, 21 and 23).", svg, data.name))
    return figures


def model_style(name: str) -> dict:
    """Marker and colour of a surrogate's points (study.surrogates.registry)."""
    known = SURROGATES.get(name)
    return dict(marker=known.marker, color=known.colour) if known else UNKNOWN_MODEL_STYLE


def axis_label(name: str, short: bool = False, data: StudyData | None = None) -> str:
    """An axis label with its unit; of a quantity of ``data``, as :func:`variable_label` names it."""
    text = short_of(name) if short else variable_label(data, name) if data is not None else label_of(name)
    if name in ROUGHNESS_NAMES:
        return f"{text} [{AXIS_UNIT}]"
    unit = display_unit(name)[1]
    return f"{text} [{unit}]" if unit else text
