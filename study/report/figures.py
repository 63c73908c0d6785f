"""The report's figures as inline SVG: response surfaces (the paper's Figures 24-28, one figure per
response with the three surrogates on one colour scale), predicted against simulated at the test
points, y5 against speed per obstacle size, threshold speeds (selected and per surrogate), and PSDs
of the verification records. Roughness is plotted in 1e-4 m³ with the ISO 8608 classes marked,
y3 in mm. Figure titles carry no number: the report numbers them in reading order.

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
from study.report.study_tables import SPEED
from study.report.threshold_tables import limit_text, ride_entry, ride_limits, speed_range
from study.report.roughness import AXIS_FACTOR, AXIS_UNIT, ROUGHNESS_NAMES, mark_classes
from study.report.tables import display_unit, label_of, short_of, unit_of, variable_label
from study.shared.responses import SHOCK
from study.surrogates.registry import BY_NAME as SURROGATES, SURROGATE_NAMES, label as model_label

#: Marker and colour of a surrogate that study.surrogates.registry does not know.
UNKNOWN_MODEL_STYLE = dict(marker="x", color="0.3")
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
    from matplotlib.colors import Normalize
    from matplotlib.lines import Line2D

    key = f"figure-surfaces-{slug(data.name)}-{slug(resp)}"
    factor, unit = display_unit(resp)
    grids = {m: (np.asarray(s["x1"], float), np.asarray(s["x2"], float), np.asarray(s["z"], float) * factor)
             for m, s in surfaces.items()}
    low = min(float(np.nanmin(z)) for _, _, z in grids.values())
    high = max(float(np.nanmax(z)) for _, _, z in grids.values())
    levels = np.linspace(low, high, 15) if high > low else np.linspace(low - 1e-9, low + 1e-9, 3)
    norm = Normalize(levels[0], levels[-1])
    limit = (data.meta.get("thresholds") or {}).get(resp)
    shown_limit = limit * factor if limit is not None else None
    drawn = shown_limit is not None and low < shown_limit < high
    n = len(grids)
    with _rc(key):
        width = 3.3 * n + 1.1
        fig, axes = _new_figure((width, 3.6), cols=n, left=0.75 / width, right=1 - 1.05 / width, bottom=0.25,
                                top=0.86, wspace=0.08)
        axes = np.atleast_1d(axes)
        filled = None
        for ax, (model, (x1, x2, z)) in zip(axes, grids.items()):
            a1, a2 = _axis_values(inputs[0], x1), _axis_values(inputs[1], x2)
            filled = ax.contourf(a1, a2, z, levels=levels, cmap="viridis", norm=norm)
            if drawn:
                ax.contour(a1, a2, z, levels=[shown_limit], colors="red", linestyles="--", linewidths=1.5)
            handles = _scatter_points(ax, data, inputs)
            ax.set_title(model_label(model) + (" (selected)" if model == best else ""), fontsize=8)
            ax.set_xlabel(_axis_label(inputs[0], data=data))
            _mark_roughness(ax, inputs, x1, x2)
        axes[0].set_ylabel(_axis_label(inputs[1], data=data))
        for ax in axes[1:]:
            ax.tick_params(labelleft=False)
        cax = fig.add_axes((1 - 0.95 / width, 0.25, 0.12 / width * 1.5, 0.61))
        fig.colorbar(filled, cax=cax, label=f"{short_of(resp)} [{unit}]" if unit else short_of(resp))
        if drawn:
            handles.append(Line2D([], [], color="red", ls="--", label=f"limit {shown_limit:g} {unit}"))
        if handles:
            fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=7, frameon=False)
        svg = _svg(fig, key, f"response surfaces of {short_of(resp)}")
    figures = data.kind.paper.surface_figures if data.kind.paper else ""
    paper = f"the paper's {figures.format(response=short_of(resp))}" if figures else ""
    caption = (f"Prediction of each surrogate over the design space, one colour scale for all "
               f"({low:.3g}-{high:.3g} {unit}); dots: training points (red crosses: runs that did not complete), "
               "white triangles: test points"
               + (f"; dashed red: the limit {shown_limit:g} {unit}" if drawn else
                  f"; the limit {shown_limit:g} {unit} lies outside the plotted range" if shown_limit is not None else "")
               + (f". As {paper}." if paper else "."))
    names = ", ".join(model_label(m) for m in grids)
    return Figure(key, f"Response surfaces of {label_of(resp)} by {names}, {data.name}", caption, svg, data.name)


def _axis_values(name: str, values: np.ndarray) -> np.ndarray:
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
    with _rc(key):
        width = 2.6 * len(panels) + 0.6
        fig, axes = _new_figure((width, 3.2), cols=len(panels), share_y=False, left=0.55 / width, right=1 - 0.15 / width,
                                bottom=0.27, top=0.88, wspace=0.35)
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
                style = _model_style(model)
                handles[model] = ax.scatter(simulated, predicted, s=22, label=model_label(model),
                                            zorder=3, **style)
            low, high = float(np.min(np.concatenate(values))), float(np.max(np.concatenate(values)))
            pad = 0.05 * (high - low or abs(high) or 1.0)
            ax.plot([low - pad, high + pad], [low - pad, high + pad], color="0.4", lw=0.8, ls="--")
            ax.set_xlim(low - pad, high + pad)
            ax.set_ylim(low - pad, high + pad)
            ax.set_title(short_of(resp), fontsize=8)
            ax.set_xlabel(f"simulated [{unit}]")
        axes[0].set_ylabel("predicted")
        fig.legend(handles=list(handles.values()), loc="lower center", ncol=len(handles), fontsize=7, frameon=False)
        svg = _svg(fig, key, "predicted against simulated at the test points")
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
        return np.column_stack([_axis_values(inputs[0], pts[:, 0]), _axis_values(inputs[1], pts[:, 1])])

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
        ax.set_title(f"y5 vs speed per {variable_label(data, size).lower()}")
        ax.legend(fontsize=7, ncol=2)
        svg = _svg(fig, key, "y5 against speed")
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
    with _rc(key):
        fig, ax = _new_figure(right=0.72)
        for outcome, style in OUTCOME_STYLES.items():
            pts = [(r.values[SPEED], r.values[size]) for r in data.train if r.outcome == outcome
                   and r.values.get(SPEED) is not None and r.values.get(size) is not None]
            if pts:
                ax.scatter(*zip(*pts), s=30, zorder=3, marker=style["marker"], color=style["color"], label=style["label"])
        for (label, value), colour in zip(limits, _colours(len(limits) + 3)[3:]):
            ax.axhline(value, color=colour, ls="--", lw=1.1, label=f"{label}: {value:.3f} m")
        ax.set_xlabel(_axis_label(SPEED))
        ax.set_ylabel(_axis_label(size, data=data))
        ax.set_title(f"Pass/fail map of the {data.kind.obstacle} runs")
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
        svg = _svg(fig, key, "pass/fail map")
    drawn = ("dashed: the geometric limits of passability.json (Table 8 and the passability results)" if limits else
             "no geometric limits drawn: this study folder has no passability.json")
    return Figure(key, f"Pass/fail map of the {data.kind.obstacle} grid with the geometric limits, {data.name}",
                  f"Every training run at its speed and {variable_label(data, size).lower()}, marked by its outcome; "
                  f"{drawn}.",
                  svg, data.name)


def threshold_figure(data: StudyData) -> Figure | None:
    """Threshold speed against roughness per ride index with the ride-limited speed, or rated speed
    against obstacle size; None without thresholds.json.

    No line hides another: the ride-limited speed is a wide pale band under the indices' lines,
    each index has its own marker, and limits not reached in the studied range are drawn as open
    triangles in a strip above the range top, one row per index."""
    t = data.thresholds
    if not t:
        return None
    key = f"figure-threshold-{slug(data.name)}"
    rows = [r for r in t.get("rows", []) if isinstance(r, dict)]
    limits = ride_limits(data)
    smin, smax = speed_range(data)
    with _rc(key):
        fig, ax = _new_figure(top=0.86)
        if t.get("kind") == "ride":
            xname = t.get("roughness_name") or "gd_n0_m3"
            indices = list(dict.fromkeys(k for r in rows for k in (r.get("limits") or {})))
            ride = [(r.get(xname), ride_entry(r)) for r in rows]
            _speed_curve(ax, xname, ride, dict(color="0.55", lw=7, alpha=0.35, marker=None, zorder=1),
                         "ride-limited speed", smin, smax, row=None)
            for k, (colour, name) in enumerate(zip(_colours(len(indices)), indices)):
                limit = limits.get(name)
                label = short_of(name) + (f" (limit {limit_text(name, limit).split(' ', 1)[1]})" if limit is not None else "")
                _speed_curve(ax, xname, [(r.get(xname), (r.get("limits") or {}).get(name) or {}) for r in rows],
                             dict(color=colour, lw=1.3, marker=MARKERS[k % len(MARKERS)], zorder=3), label,
                             smin, smax, row=k)
            xs = [r.get(xname) for r in rows if isinstance(r.get(xname), (int, float))]
            if xs and all(x > 0 for x in xs):
                ax.set_xscale("log")
                if xname in ROUGHNESS_NAMES:
                    mark_classes(ax, min(xs), max(xs))
            title, what = "Threshold speeds vs road roughness", "Threshold speed of each ride index"
        else:
            xname = t.get("size_name") or "size_m"
            _speed_curve(ax, xname, [(r.get(xname), r) for r in rows], dict(color="tab:blue", lw=1.8, marker="o"),
                         f"rated speed (y5 limit {t.get('limit_mps2', limits.get(SHOCK, '?'))} m/s²)", smin, smax, row=0)
            title, what = f"Rated speed vs {variable_label(data, xname).lower()}", "Obstacle-crossing rated speed"
        if smax is not None:
            ax.axhline(smax, color="0.3", lw=0.8, ls="--", zorder=2)
            ax.text(0.99, smax, "top of the studied speeds ", transform=ax.get_yaxis_transform(), fontsize=6.5,
                    va="top", ha="right", color="0.3")
        ax.set_xlabel(_axis_label(xname, data=data))
        ax.set_ylabel("Speed [km/h]")
        ax.set_title(title, pad=14 if t.get("kind") == "ride" else 6)
        ax.legend(fontsize=7, loc="best")
        svg = _svg(fig, key, title)
    return Figure(key, f"{title}, {data.name}",
                  f"{what} from the selected surrogates; wide grey band: the ride-limited speed (the lowest). Open "
                  "triangles above the dashed line: that index's limit is not reached up to the top of the studied "
                  "speeds (one row per index, so none hides another). Vertical bars: the uncertainty band where "
                  "computed (an ensemble band need not hold the estimate)."
                  + (" Dotted verticals: ISO 8608 class boundaries; class means on the top axis." if t.get("kind") == "ride"
                     else ""), svg, data.name)


def threshold_models_figure(data: StudyData) -> Figure | None:
    """The ride-limited (road) or rated (obstacle) speed from each surrogate alone beside the selected
    speeds: how much the answer depends on the model. None without thresholds.json ``by_model``."""
    t = data.thresholds or {}
    by_model = {m: v for m, v in (t.get("by_model") or {}).items() if isinstance(v, list)}
    if not by_model:
        return None
    key = f"figure-threshold-models-{slug(data.name)}"
    ride = t.get("kind") == "ride"
    xname = (t.get("roughness_name") or "gd_n0_m3") if ride else (t.get("size_name") or "size_m")
    smin, smax = speed_range(data)

    def entries(rows):
        return [(r.get(xname), ride_entry(r) if ride else r) for r in rows if isinstance(r, dict)]

    with _rc(key):
        fig, ax = _new_figure(top=0.86)
        _speed_curve(ax, xname, entries(t.get("rows", [])), dict(color="0.55", lw=7, alpha=0.35, marker=None, zorder=1),
                     "selected surrogates", smin, smax, row=None)
        for k, (model, rows) in enumerate(by_model.items()):
            style = _model_style(model)
            _speed_curve(ax, xname, entries(rows), dict(color=style["color"], marker=style["marker"], lw=1.2, zorder=3),
                         f"{model_label(model)} alone", smin, smax, row=k)
        xs = [r.get(xname) for r in t.get("rows", []) if isinstance(r, dict) and isinstance(r.get(xname), (int, float))]
        if ride and xs and all(x > 0 for x in xs):
            ax.set_xscale("log")
            if xname in ROUGHNESS_NAMES:
                mark_classes(ax, min(xs), max(xs))
        if smax is not None:
            ax.axhline(smax, color="0.3", lw=0.8, ls="--", zorder=2)
        what = "Ride-limited speed" if ride else "Rated speed"
        ax.set_xlabel(_axis_label(xname, data=data))
        ax.set_ylabel(f"{what} [km/h]")
        ax.set_title(f"{what} by surrogate", pad=14 if ride else 6)
        ax.legend(fontsize=7, loc="best")
        svg = _svg(fig, key, f"{what} by surrogate")
    return Figure(key, f"{what} from each surrogate alone, {data.name}",
                  f"The {what.lower()} if every index used the same surrogate (thresholds.json by_model) beside the "
                  "selected combination (wide grey band); open triangles above the dashed line: not reached up to "
                  "the top of the studied speeds.", svg, data.name)


MARKERS = ("o", "s", "D", "v", "P", "X")


def _speed_curve(ax, xname: str, points: list[tuple], style: dict, label: str, smin, smax, row: int | None) -> None:
    """Within-range speeds as a line (with band bars), above-range ones as open triangles in the strip
    above ``smax`` (row ``row``; None: not drawn), below-range ones as open triangles at ``smin``."""
    style = dict(style)
    marker = style.pop("marker", "o")
    status = [(x, e.get("status") or ("within_range" if e.get("speed_kmh") is not None else ""), e) for x, e in points
              if isinstance(x, (int, float))]
    within = [(_axis_values(xname, np.array([x]))[0], e["speed_kmh"], e.get("speed_low_kmh"), e.get("speed_high_kmh"))
              for x, st, e in status if st == "within_range" and e.get("speed_kmh") is not None]
    above = [_axis_values(xname, np.array([x]))[0] for x, st, e in status if st == "above_studied_range"]
    below = [_axis_values(xname, np.array([x]))[0] for x, st, e in status if st == "below_studied_range"]
    if row is None and smax is not None:  # an underlay: continuous, at the range top where not reached
        within += [(x, smax, None, None) for x in above]
        above = []
    drawn_label = label
    if within:
        xs, ys, lo, hi = zip(*sorted(within))
        # a gap where a point between two within-range ones is not: the line must not bridge it
        gaps = sorted(above + below) if row is not None else []
        line_x, line_y = [], []
        for x, y in zip(xs, ys):
            if line_x and any(line_x[-1] < g < x for g in gaps):
                line_x.append(np.nan)
                line_y.append(np.nan)
            line_x.append(x)
            line_y.append(y)
        ax.plot(line_x, line_y, "-", marker=marker, ms=4 if marker else 0, label=drawn_label, **style)
        drawn_label = None
        # the band as drawn bars from its low to its high end: an ensemble's band need not hold the
        # estimate itself (fold models fitted on fewer points may all cross elsewhere)
        band = [(x, low, high) for x, low, high in zip(xs, lo, hi) if low is not None and high is not None]
        if band and style.get("alpha") is None:
            bx, bl, bh = zip(*band)
            ax.vlines(bx, bl, bh, color=style["color"], lw=0.8, zorder=style.get("zorder", 2))
            ax.plot(bx + bx, bl + bh, "_", ms=5, color=style["color"])
    if above and row is not None and smax is not None and smin is not None:
        y = smax + (row + 1) * 0.035 * (smax - smin)
        ax.plot(sorted(above), [y] * len(above), "^", mfc="none", ms=6, color=style["color"], label=drawn_label,
                zorder=4)
        drawn_label = None
    if below and smin is not None:
        ax.plot(sorted(below), [smin] * len(below), "v", mfc="none", ms=6, color=style["color"], label=drawn_label,
                zorder=4)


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


def _model_style(name: str) -> dict:
    """Marker and colour of a surrogate's points (study.surrogates.registry)."""
    known = SURROGATES.get(name)
    return dict(marker=known.marker, color=known.colour) if known else UNKNOWN_MODEL_STYLE


def _axis_label(name: str, short: bool = False, data: StudyData | None = None) -> str:
    """An axis label with its unit; of a quantity of ``data``, as :func:`variable_label` names it."""
    text = short_of(name) if short else variable_label(data, name) if data is not None else label_of(name)
    if name in ROUGHNESS_NAMES:
        return f"{text} [{AXIS_UNIT}]"
    unit = display_unit(name)[1]
    return f"{text} [{unit}]" if unit else text


def _colours(n: int) -> list:
    from matplotlib import colormaps

    cmap = colormaps["tab10" if n <= 10 else "viridis"]
    return [cmap(i if n <= 10 else i / max(n - 1, 1)) for i in range(n)]


def _new_figure(size: tuple[float, float] = FIGSIZE_IN, rows: int = 1, cols: int = 1, share_y: bool = True,
                **margins):
    """A figure with fixed margins (a layout engine would cost more than the drawing) and its
    axes: one, ``rows`` stacked sharing x, or ``cols`` side by side sharing y."""
    from matplotlib.figure import Figure as MplFigure

    fig = MplFigure(figsize=size)
    fig.subplots_adjust(**{**MARGINS, **margins})
    if rows > 1:
        axes = fig.subplots(rows, 1, sharex=True)
    elif cols > 1:
        axes = fig.subplots(1, cols, sharey=share_y)
    else:
        axes = fig.add_subplot()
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
