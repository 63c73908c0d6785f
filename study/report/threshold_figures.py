"""Threshold-speed figures: per road roughness each index's threshold speed with the ride-limited
speed and the 6 W absorbed-power speed beside them, or per obstacle size the rated speed; and the
same speed from each surrogate alone (thresholds.json ``rows`` and ``by_model``).

The speed axis holds speeds only, and only the studied ones: a limit not reached up to the top of
the studied speeds is an open triangle on a marker row of its own above the plot ("not reached up
to 40 km/h"), one row per curve, and one already exceeded at the lowest studied speed a triangle on
a row below it; neither is drawn as if it were a speed. The studied range's ends are dashed lines
labelled on the axis, not in the data. A band (vertical bar) that the range cuts off ends in an
arrowhead at the range end instead of a cap.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from study.report.figures import Figure, axis_label, axis_values, model_style, slug
from study.report.inputs import StudyData
from study.report.plotting import LEGEND_WIDTH_IN, colours, legend_beside, new_figure, rc, svg_markup
from study.report.roughness import ROUGHNESS_NAMES, mark_classes
from study.report.tables import short_of, variable_label
from study.report.threshold_tables import (companion_entries, companions_of, limit_text, ride_entry, ride_limits,
                                           speed_range)
from study.shared.responses import SHOCK
from study.surrogates.registry import short_label as model_short_label

MARKERS = ("o", "s", "D", "v", "P", "X")
WITHIN, ABOVE, BELOW = "within_range", "above_studied_range", "below_studied_range"
#: Height [in] of one marker row above or below the plot, and the gap between them and the plot.
MARKER_ROW_IN = 0.24
MARKER_GAP_IN = 0.12
#: Style of the selected (or ride-limited) speed drawn under the others: a wide pale band.
UNDERLAY = dict(color="0.55", lw=7, alpha=0.35, marker=None, zorder=1)


@dataclass
class Curve:
    """One speed curve: its legend ``label``, its ``short`` name on a marker row, line ``style``,
    and ``points`` (x value, threshold entry) with the entry's ``speed_kmh``, ``status`` and band."""

    label: str
    short: str
    style: dict
    points: list[tuple]

    def where(self, status: str) -> list[float]:
        """The x values whose entry has ``status``."""
        return [x for x, e in self.points if isinstance(x, (int, float)) and _status(e) == status]


def threshold_figure(data: StudyData) -> Figure | None:
    """Threshold speed against roughness per ride index with the ride-limited speed and the
    companions' (6 W absorbed power), or rated speed against obstacle size; None without
    thresholds.json."""
    t = data.thresholds
    if not t:
        return None
    rows = [r for r in t.get("rows", []) if isinstance(r, dict)]
    limits = ride_limits(data)
    ride = t.get("kind") == "ride"
    if ride:
        xname = t.get("roughness_name") or "gd_n0_m3"
        indices = list(dict.fromkeys(k for r in rows for k in (r.get("limits") or {})))
        companions = companions_of(rows)
        curves = [Curve("ride-limited speed (the lowest)", "ride-limited", UNDERLAY,
                        [(r.get(xname), ride_entry(r)) for r in rows])]
        for k, (colour, name) in enumerate(zip(colours(len(indices)), indices)):
            curves.append(Curve(_limited(name, limits), short_of(name),
                                dict(color=colour, lw=1.3, marker=MARKERS[k % len(MARKERS)], zorder=3),
                                [(r.get(xname), (r.get("limits") or {}).get(name) or {}) for r in rows]))
        for name in companions:
            curves.append(Curve(_limited(name, limits) + ", beside y1-y4", f"{short_of(name)} {limits.get(name, ''):g} W"
                                if name in limits else short_of(name),
                                dict(color="black", lw=1.3, ls="--", marker="*", zorder=4),
                                [(r.get(xname), e) for r, e in zip(rows, companion_entries(rows, name))]))
        title, what = "Threshold speeds vs road roughness", "Threshold speed of each ride index"
    else:
        xname = t.get("size_name") or "size_m"
        curves = [Curve(f"rated speed (y5 limit {t.get('limit_mps2', limits.get(SHOCK, '?'))} m/s²)", "rated speed",
                        dict(color="tab:blue", lw=1.8, marker="o"), [(r.get(xname), r) for r in rows])]
        title, what = f"Rated speed vs {variable_label(data, xname).lower()}", "Obstacle-crossing rated speed"
    key = f"figure-threshold-{slug(data.name)}"
    svg, said = _speed_figure(data, key, title, "Speed [km/h]", xname, ride, curves)
    companion = (" Dashed black with stars: the speed at which the driver's absorbed power reaches its limit (6 W, the "
                 "NRMM ride criterion), from its own surrogate and band, shown beside the ride indices and not part "
                 "of the ride-limited speed." if ride and any(c.style.get("ls") == "--" for c in curves) else "")
    return Figure(key, f"{title}, {data.name}",
                  f"{what} from the selected surrogates" + ("; wide grey band: the ride-limited speed (the lowest of "
                                                            "y1-y4)." if ride else ".") + companion + said
                  + (" Dotted verticals: ISO 8608 class boundaries; class means on the top axis." if ride else ""),
                  svg, data.name)


def threshold_models_figure(data: StudyData) -> Figure | None:
    """The ride-limited (road) or rated (obstacle) speed from each surrogate alone beside the selected
    speeds: how much the answer depends on the model. None without thresholds.json ``by_model``."""
    t = data.thresholds or {}
    by_model = {m: v for m, v in (t.get("by_model") or {}).items() if isinstance(v, list)}
    if not by_model:
        return None
    ride = t.get("kind") == "ride"
    xname = (t.get("roughness_name") or "gd_n0_m3") if ride else (t.get("size_name") or "size_m")

    def entries(rows):
        return [(r.get(xname), ride_entry(r) if ride else r) for r in rows if isinstance(r, dict)]

    curves = [Curve("selected surrogates", "selected", UNDERLAY, entries(t.get("rows", [])))]
    for model, rows in by_model.items():
        style = model_style(model)
        curves.append(Curve(f"{model_short_label(model)} alone", model_short_label(model),
                            dict(color=style["color"], marker=style["marker"], lw=1.2, zorder=3), entries(rows)))
    what = "Ride-limited speed" if ride else "Rated speed"
    key = f"figure-threshold-models-{slug(data.name)}"
    svg, said = _speed_figure(data, key, f"{what} by surrogate", f"{what} [km/h]", xname, ride, curves)
    return Figure(key, f"{what} from each surrogate alone, {data.name}",
                  f"The {what.lower()} if every index used the same surrogate (thresholds.json by_model) beside the "
                  "selected combination (wide grey band)." + said, svg, data.name)


def _limited(name: str, limits: dict) -> str:
    limit = limits.get(name)
    return short_of(name) + (f" (limit {limit_text(name, limit).split(' ', 1)[1]})" if limit is not None else "")


def _status(entry: dict) -> str:
    return entry.get("status") or (WITHIN if entry.get("speed_kmh") is not None else "")


def _speed_figure(data: StudyData, key: str, title: str, ylabel: str, xname: str, ride: bool,
                  curves: list[Curve]) -> tuple[str, str]:
    """The SVG of speed curves against ``xname`` with their marker rows, and the caption's sentence
    on those rows and on clipped bands."""
    smin, smax = speed_range(data)
    above = [c for c in curves if c.where(ABOVE)] if smax is not None else []
    below = [c for c in curves if c.where(BELOW)] if smin is not None else []
    rows = 1 + bool(above) + bool(below)
    top_in, bottom_in, plot_in = (0.75 if ride else 0.45), 0.6, 3.0
    marker_rows_in = MARKER_ROW_IN * (len(above) + len(below))
    height = top_in + bottom_in + plot_in + marker_rows_in + MARKER_GAP_IN * (rows - 1)
    ratios = [n * MARKER_ROW_IN for n in ([len(above)] if above else [])] + [plot_in] + \
        [n * MARKER_ROW_IN for n in ([len(below)] if below else [])]
    with rc(key):
        fig, axes = new_figure(height, rows=rows, right_in=LEGEND_WIDTH_IN, top_in=top_in, bottom_in=bottom_in,
                               hspace=MARKER_GAP_IN / ((plot_in + marker_rows_in) / rows), height_ratios=ratios,
                               share_y=False)
        axes = list(np.atleast_1d(axes))
        top = axes.pop(0) if above else None
        bottom = axes.pop() if below else None
        ax = axes[0]
        clipped = False
        for curve in curves:
            clipped |= _draw_within(ax, xname, curve, smin, smax)
        if top is not None:
            _marker_row(top, xname, above, ABOVE, "^", f"not reached up to {smax:g} km/h\n(the top of the studied speeds)")
        if bottom is not None:
            _marker_row(bottom, xname, below, BELOW, "v", f"already exceeded at {smin:g} km/h\n(the lowest studied speed)")
        if smin is not None and smax is not None:
            pad = 0.04 * (smax - smin)
            ax.set_ylim(smin - pad, smax + pad)
            for end in (smin, smax):
                ax.axhline(end, color="0.3", lw=0.8, ls="--", zorder=2)
            ticks = [v for v in ax.get_yticks() if smin + 0.5 * pad < v < smax - 0.5 * pad]
            ax.set_yticks([smin, *ticks, smax])
        xs = [x for c in curves for x, _ in c.points if isinstance(x, (int, float))]
        if ride and xs and all(x > 0 for x in xs):
            ax.set_xscale("log")
            if xname in ROUGHNESS_NAMES:
                first = top if top is not None else ax
                for panel in [a for a in (top, ax, bottom) if a is not None]:
                    mark_classes(panel, min(xs), max(xs), labels=panel is first)
        (bottom if bottom is not None else ax).set_xlabel(axis_label(xname, data=data))
        ax.set_ylabel(ylabel + (f"\nstudied {smin:g}-{smax:g} (dashed)" if smin is not None and smax is not None else ""))
        (top if top is not None else ax).set_title(title, loc="left", pad=22 if ride else 6)
        handles, labels = ax.get_legend_handles_labels()
        legend_beside(ax, handles=handles, labels=labels)
        svg = svg_markup(fig, key, title)
    said = ""
    if above:
        said += (f" Open triangles on the row above the plot: that curve's limit is not reached up to the top of the "
                 f"studied speeds ({smax:g} km/h), one row per curve.")
    if below:
        said += (f" Triangles on the row below: already exceeded at the lowest studied speed ({smin:g} km/h).")
    said += " Vertical bars: the uncertainty band where computed (an ensemble band need not hold the estimate)"
    said += ("; a bar ending in an arrowhead is cut off at the end of the studied speeds, the band goes on beyond."
             if clipped else ".")
    return svg, said


def _draw_within(ax, xname: str, curve: Curve, smin, smax) -> bool:
    """The curve's within-range speeds as a line broken where a point is not within range, its band
    as bars; returns whether a bar was cut off at the range end."""
    style = dict(curve.style)
    marker = style.pop("marker", "o")
    points = sorted((axis_values(xname, np.array([x]))[0], _status(e), e) for x, e in curve.points
                    if isinstance(x, (int, float)))
    line_x, line_y = [], []
    for x, status, entry in points:
        if status == WITHIN and entry.get("speed_kmh") is not None:
            line_x.append(x)
            line_y.append(entry["speed_kmh"])
        elif line_x and not np.isnan(line_y[-1]):
            line_x.append(x)
            line_y.append(np.nan)
    if not any(np.isfinite(line_y)):
        ax.plot([], [], marker=marker, label=curve.label, **{"ls": "-", **style})  # in the legend, for its marker row
        return False
    ax.plot(line_x, line_y, marker=marker, ms=4 if marker else 0, label=curve.label, **{"ls": "-", **style})
    if style.get("alpha") is not None:
        return False
    clipped = False
    for x, status, entry in points:
        low, high = entry.get("speed_low_kmh"), entry.get("speed_high_kmh")
        if status != WITHIN or low is None or high is None:
            continue
        ax.vlines(x, low, high, color=style["color"], lw=0.8, zorder=style.get("zorder", 2))
        for end, edge, head in ((low, smin, "v"), (high, smax, "^")):
            cut = edge is not None and abs(end - edge) <= 1e-6 * max(abs(edge), 1.0)
            clipped |= cut
            ax.plot([x], [end], head if cut else "_", ms=6 if cut else 5, color=style["color"], zorder=4)
    return clipped


def _marker_row(ax, xname: str, curves: list[Curve], status: str, marker: str, title: str) -> None:
    """One row per curve with a triangle at every x where its entry has ``status``; no speed axis."""
    for row, curve in enumerate(curves):
        xs = axis_values(xname, np.array(sorted(curve.where(status)), float))
        ax.plot(xs, [row] * len(xs), marker, mfc="none", ms=7, mew=1.2, ls="none",
                color=curve.style.get("color", "black") if curve.style.get("alpha") is None else "0.35")
    ax.set_ylim(-0.7, len(curves) - 0.3)
    ax.set_yticks(range(len(curves)), [c.short for c in curves])
    ax.tick_params(axis="y", length=0)
    ax.grid(False, axis="y")
    ax.text(1.005, 0.5, title, transform=ax.transAxes, va="center", ha="left", fontsize=9, color="0.25")
    ax.invert_yaxis()
