"""The report's figures as inline SVG: response surfaces (the paper's Figures 24-28), y5 against
speed per obstacle size, threshold speeds, and PSDs of the verification records.

Matplotlib is imported inside the functions and used through :class:`matplotlib.figure.Figure`
(no pyplot, no global state, no GUI backend). The SVG is reproducible: ``svg.hashsalt`` is the
figure's id, text stays text (``svg.fonttype: none``) and the date is left out of the metadata.
Every id inside a figure's SVG is prefixed with the figure's id, so that inline SVGs never clash.
"""
from __future__ import annotations

import io
import re
from dataclasses import dataclass

import numpy as np

from study.report.annex_tables import CHANNEL_LABELS
from study.report.inputs import StudyData, surfaces_of
from study.report.study_tables import SHOCK, SPEED, ride_limits
from study.report.tables import MODEL_LABELS, label_of, short_of, unit_of

#: Paper figure number of each response surface: road by surrogate (24-26), trench 27, wall 28.
ROAD_FIGURES = {"prsm": "24", "kriging": "25", "rbfnn": "26"}
OBSTACLE_FIGURES = {"trench": "27", "wall": "28"}
#: The three surrogates of one obstacle figure are its panels a, b, c.
PANEL_LETTERS = {"prsm": "a", "kriging": "b", "rbfnn": "c"}
FIGSIZE_IN = (6.4, 4.2)
#: An id, or a reference to one, inside matplotlib's SVG: ``id="x"``, ``url(#x)``, ``href="#x"``.
SVG_REFERENCE = re.compile(r'(\bid="|url\(#|href="#)([^")]+)')
MARGINS = {"left": 0.13, "right": 0.98, "bottom": 0.12, "top": 0.92, "hspace": 0.25}
RC = {"svg.fonttype": "none", "font.size": 9, "axes.grid": True, "grid.alpha": 0.3,
      "axes.formatter.limits": (-3, 4)}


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
    """One contour plot per response and surrogate surface in fit.json, the study's points on it."""
    if not data.fit:
        return []
    inputs = list(data.fit.get("inputs") or data.variables[:2])
    figures = []
    for resp, entry in data.fit.get("responses", {}).items():
        for surface in surfaces_of(entry):
            model = str(surface.get("model") or entry.get("best") or "surrogate")
            number = (ROAD_FIGURES.get(model) if data.study_type == "road"
                      else OBSTACLE_FIGURES.get(data.study_type))
            key = f"figure-{number or 'surface'}-{resp}-{slug(model)}"
            if number and data.study_type != "road":
                number += PANEL_LETTERS.get(model, "")
            figures.append(_surface_figure(data, key, number, resp, model, inputs, surface))
    return figures


def _surface_figure(data: StudyData, key: str, number: str | None, resp: str, model: str,
                    inputs: list[str], surface: dict) -> Figure:
    from matplotlib.lines import Line2D

    x1, x2 = np.asarray(surface["x1"], float), np.asarray(surface["x2"], float)
    z = np.asarray(surface["z"], float)
    limit = (data.meta.get("thresholds") or {}).get(resp)
    with _rc(key):
        fig, ax = _new_figure(right=0.95, bottom=0.21)
        filled = ax.contourf(x1, x2, z, levels=14, cmap="viridis")
        fig.colorbar(filled, ax=ax, label=_axis_label(resp, short=True))
        handles = []
        drawn = limit is not None and bool(np.nanmin(z) < limit < np.nanmax(z))
        if drawn:
            ax.contour(x1, x2, z, levels=[limit], colors="red", linestyles="--", linewidths=1.5)
            handles.append(Line2D([], [], color="red", ls="--", label=f"limit {limit:g} {unit_of(resp)}"))
        handles += _scatter_points(ax, data, inputs)
        ax.set_xlabel(_axis_label(inputs[0]))
        ax.set_ylabel(_axis_label(inputs[1]))
        ax.set_title(f"{MODEL_LABELS.get(model, model)}: {short_of(resp)}")
        if handles:
            fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=7, frameon=False)
        svg = _svg(fig, key, f"response surface of {short_of(resp)}, {model}")
    title = (f"{'Figure ' + number + '. ' if number else ''}Response surface of {label_of(resp)} "
             f"by {MODEL_LABELS.get(model, model)}, {data.name}")
    caption = ("Contours of the surrogate's prediction over the design space; dots: training points "
               "(red crosses: runs that did not complete), white triangles: test points"
               + (f"; dashed red: the limit {limit:g} {unit_of(resp)}" if drawn else
                  f"; the limit {limit:g} {unit_of(resp)} lies outside the plotted range" if limit is not None
                  else "") + ".")
    return Figure(key, title, caption, svg, data.name)


def _scatter_points(ax, data: StudyData, inputs: list[str]) -> list:
    """Plot training (completed / not) and test points; return their legend handles."""
    def xy(runs):
        pts = [(r.values.get(inputs[0]), r.values.get(inputs[1])) for r in runs]
        return np.array([p for p in pts if None not in p], float).reshape(-1, 2)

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
    """y5 against speed, one line per trench width or wall height (the data of Table 9 or 10)."""
    sizes = [v for v in data.variables if v != SPEED]
    if data.study_type not in OBSTACLE_FIGURES or len(sizes) != 1 or SHOCK not in data.columns:
        return None
    size = sizes[0]
    by_size: dict[float, list] = {}
    for run in data.train:
        if run.values.get(size) is not None and run.values.get(SPEED) is not None:
            by_size.setdefault(run.values[size], []).append(run)
    key = f"figure-y5-speed-{slug(data.name)}"
    limit = (data.meta.get("thresholds") or {}).get(SHOCK)
    with _rc(key):
        fig, ax = _new_figure()
        colours = _colours(len(by_size))
        for colour, (s, runs) in zip(colours, sorted(by_size.items())):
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
        ax.set_xlabel(_axis_label(SPEED))
        ax.set_ylabel(_axis_label(SHOCK, short=True))
        ax.set_title(f"y5 vs speed per {label_of(size).lower()}")
        ax.legend(fontsize=7, ncol=2)
        svg = _svg(fig, key, "y5 against speed")
    return Figure(key, f"Shock peak y5 against speed per {label_of(size).lower()}, {data.name}",
                  "The training points of the grid table as curves; red crosses: runs that did not complete "
                  "(plotted where a value was recorded); dashed: the limit.", svg, data.name)


def threshold_figure(data: StudyData) -> Figure | None:
    """Threshold speed against roughness per ride index with the ride-limited speed, or rated speed
    against obstacle size; None without thresholds.json."""
    t = data.thresholds
    if not t:
        return None
    key = f"figure-threshold-{slug(data.name)}"
    rows = [r for r in t.get("rows", []) if isinstance(r, dict)]
    limits = ride_limits(data)
    with _rc(key):
        fig, ax = _new_figure()
        if t.get("kind") == "ride":
            xname = t.get("roughness_name") or "gd_n0_m3"
            indices = list(dict.fromkeys(k for r in rows for k in (r.get("limits") or {})))
            for colour, name in zip(_colours(len(indices)), indices):
                limit = limits.get(name)
                label = f"{short_of(name)}" + (f" (limit {limit:g} {unit_of(name)})" if limit is not None else "")
                _speed_curve(ax, [(r.get(xname), (r.get("limits") or {}).get(name) or {}) for r in rows],
                             dict(color=colour, lw=1.2), label)
            ride = [(r.get(xname), {"speed_kmh": r.get("ride_limited_speed_kmh"),
                                    "status": "within_range" if r.get("limiting_index") else "above_studied_range",
                                    "speed_low_kmh": r.get("speed_low_kmh"), "speed_high_kmh": r.get("speed_high_kmh")})
                    for r in rows if r.get("ride_limited_speed_kmh") is not None]
            _speed_curve(ax, ride, dict(color="black", lw=2.6), "ride-limited speed")
            if all(isinstance(r.get(xname), (int, float)) and r[xname] > 0 for r in rows):
                ax.set_xscale("log")
            title, what = "Threshold speeds vs road roughness", "Threshold speed of each ride index"
        else:
            xname = t.get("size_name") or "size_m"
            _speed_curve(ax, [(r.get(xname), r) for r in rows], dict(color="tab:blue", lw=1.8),
                         f"rated speed (y5 limit {t.get('limit_mps2', limits.get('y5_shock_peak_mps2', '?'))} m/s²)")
            title, what = f"Rated speed vs {label_of(xname).lower()}", "Obstacle-crossing rated speed"
        ax.set_xlabel(_axis_label(xname))
        ax.set_ylabel("Speed [km/h]")
        ax.set_title(title)
        ax.legend(fontsize=7)
        svg = _svg(fig, key, title)
    return Figure(key, f"{title}, {data.name}",
                  f"{what} from the fitted surrogates; open triangles up: limit not reached up to the top of the "
                  "studied speed range (plotted at that speed); vertical bars: the uncertainty band where computed (an "
                  "ensemble band need not hold the estimate).",
                  svg, data.name)


def _speed_curve(ax, points: list[tuple], style: dict, label: str) -> None:
    """Plot within-range speeds as a line, above-range ones as open triangles at the range top."""
    within = [(x, e["speed_kmh"], e.get("speed_low_kmh"), e.get("speed_high_kmh")) for x, e in points
              if x is not None and e.get("status", "within_range") == "within_range" and e.get("speed_kmh") is not None]
    above = [(x, e["speed_kmh"]) for x, e in points
             if x is not None and e.get("status") == "above_studied_range" and e.get("speed_kmh") is not None]
    if within:
        xs, ys, lo, hi = zip(*sorted(within))
        ax.plot(xs, ys, "-o", ms=3, label=label, **style)
        # the band as drawn bars from its low to its high end: an ensemble's band need not hold the
        # estimate itself (fold models fitted on fewer points may all cross elsewhere)
        band = [(x, l, h) for x, l, h in zip(xs, lo, hi) if l is not None and h is not None]
        if band:
            bx, bl, bh = zip(*band)
            ax.vlines(bx, bl, bh, color=style["color"], lw=0.8)
            ax.plot(bx + bx, bl + bh, "_", ms=5, color=style["color"])
    if above:
        xs, ys = zip(*sorted(above))
        ax.plot(xs, ys, "^", mfc="none", ms=7, color=style["color"], label=None if within else label)


def psd_figures(data: StudyData) -> list[Figure]:
    """Per verification case with PSD data: simulated and measured PSD per channel (log scale)."""
    figures = []
    for case in data.verification or []:
        psd = case.get("psd") if isinstance(case, dict) else None
        if not isinstance(psd, dict) or not psd:
            continue
        key = f"figure-psd-{slug(data.name)}-{slug(case.get('case', 'case'))}"
        with _rc(key):
            height = 1.9 * len(psd) + 0.7
            fig, _ = _new_figure((FIGSIZE_IN[0], height), rows=len(psd), left=0.16,
                                 bottom=0.45 / height, top=1 - 0.35 / height)
            axes = fig.axes
            for ax, (channel, d) in zip(axes, psd.items()):
                f = np.asarray(d.get("f_hz") or [], float)
                for series, colour, label in (("sim", "tab:blue", "simulated"), ("meas", "tab:orange", "measured")):
                    if d.get(series) is not None and len(d[series]) == len(f):
                        ax.semilogy(f, np.maximum(np.asarray(d[series], float), 1e-12), color=colour, lw=1, label=label)
                ax.set_ylabel(f"{CHANNEL_LABELS.get(channel, channel).split(' ')[0]} [(m/s²)²/Hz]")
                ax.legend(fontsize=7)
            axes[-1].set_xlabel("Frequency [Hz]")
            axes[0].set_title(f"PSD, {case.get('case', '')}")
            svg = _svg(fig, key, f"PSD of {case.get('case', '')}")
        measured = any(d.get("meas") is not None for d in psd.values())
        figures.append(Figure(key, f"Power spectral density of the driver-seat acceleration, {case.get('case', '')}",
                              "Simulated" + (" and measured" if measured else " only (no measurement was supplied)")
                              + " acceleration PSD per axis (the paper's Figures 20, 21 and 23).", svg, data.name))
    return figures


def _axis_label(name: str, short: bool = False) -> str:
    unit = unit_of(name)
    text = short_of(name) if short else label_of(name)
    return f"{text} [{unit}]" if unit else text


def _colours(n: int) -> list:
    from matplotlib import colormaps

    cmap = colormaps["tab10" if n <= 10 else "viridis"]
    return [cmap(i if n <= 10 else i / max(n - 1, 1)) for i in range(n)]


def _new_figure(size: tuple[float, float] = FIGSIZE_IN, rows: int = 1, **margins):
    """A figure with fixed margins (a layout engine would cost more than the drawing) and its
    axes: one, or ``rows`` stacked sharing x."""
    from matplotlib.figure import Figure as MplFigure

    fig = MplFigure(figsize=size)
    fig.subplots_adjust(**{**MARGINS, **margins})
    axes = fig.subplots(rows, 1, sharex=True) if rows > 1 else fig.add_subplot()
    return fig, axes


def _rc(salt: str):
    import matplotlib

    return matplotlib.rc_context({**RC, "svg.hashsalt": salt})


def _svg(fig, key: str, label: str) -> str:
    """The figure as SVG markup for inlining: no XML prolog, an id and an accessible name, and
    every id inside (and every reference to one) prefixed with ``key``, since matplotlib numbers
    its groups the same way in every figure (``figure_1``, ``axes_1``) and one HTML page may hold
    only one element of each id."""
    buf = io.StringIO()
    fig.savefig(buf, format="svg", metadata={"Date": None})
    text = buf.getvalue()
    text = SVG_REFERENCE.sub(lambda m: f"{m.group(1)}{key}-{m.group(2)}", text[text.index("<svg"):])
    label = label.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;")
    return text.replace("<svg ", f'<svg id="{key}-svg" role="img" aria-label="{label}" ', 1)
