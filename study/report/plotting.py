"""What every report figure shares: the page-wide size, fonts, margins in inches, legends outside
the data, and the SVG written for inlining with a check of where its legends sit.

The report's page is 1180 px wide with 2 rem of padding: a figure of :data:`PAGE_WIDTH_IN` inches
(at 96 px per inch) fills it at 100 % zoom, so a font of ``n`` pt reads as ``4/3 n`` px; nothing
is drawn smaller than :data:`SMALLEST_FONT_PT`. Legends go beside or above the axes, never on the
data; :func:`svg_markup` measures every legend against every axes of its figure (matplotlib's own
extents) and writes the result into the SVG as ``data-legend-overlaps`` (0 when none overlaps), so
a test of the rendered page can check it.

Matplotlib is used through :class:`matplotlib.figure.Figure` (no pyplot, no global state, no GUI
backend). The SVG is reproducible: ``svg.hashsalt`` is the figure's id, text stays text
(``svg.fonttype: none``) and the date is left out of the metadata. Every id inside a figure's SVG
is prefixed with the figure's id, so that inline SVGs never clash.
"""
from __future__ import annotations

import io
import re

#: Width of a report figure [in]: the page's 1116 px of content less the figure frame, at 96 px/in.
PAGE_WIDTH_IN = 11.2
#: Base font size [pt] (13 px on the page), legends and tick labels one point smaller.
FONT_PT = 10.0
SMALLEST_FONT_PT = 9.0
RC = {"svg.fonttype": "none", "font.size": FONT_PT, "axes.titlesize": FONT_PT + 1, "axes.labelsize": FONT_PT,
      "legend.fontsize": SMALLEST_FONT_PT, "xtick.labelsize": SMALLEST_FONT_PT, "ytick.labelsize": SMALLEST_FONT_PT,
      "axes.grid": True, "grid.alpha": 0.3, "axes.formatter.limits": (-3, 4), "legend.frameon": False}
#: Room [in] a legend beside the axes takes (its text at 9 pt, about 36 characters).
LEGEND_WIDTH_IN = 3.0
#: The frequency range ISO 2631-1 weights for comfort and health [Hz]: the axis of every PSD.
ISO_RANGE_HZ = (0.5, 80.0)
#: A PSD's plotted levels span at most this many decades below its peak in ISO_RANGE_HZ.
PSD_DECADES = 5.0
#: Octave centres among the one-third-octave bands 1-80 Hz (exact, nominal) for the top axis.
OCTAVE_CENTRES_HZ = ((1.0, "1"), (2.0, "2"), (3.98, "4"), (7.94, "8"), (15.8, "16"), (31.6, "31.5"), (63.1, "63"))
#: An id, or a reference to one, inside matplotlib's SVG: ``id="x"``, ``url(#x)``, ``href="#x"``.
SVG_REFERENCE = re.compile(r'(\bid="|url\(#|href="#)([^")]+)')


def new_figure(height_in: float, rows: int = 1, cols: int = 1, *, left_in: float = 0.85,
               right_in: float = 0.25, top_in: float = 0.45, bottom_in: float = 0.6, hspace: float = 0.15,
               wspace: float = 0.1, share_x: bool = True, share_y: bool = True, width_in: float = PAGE_WIDTH_IN,
               height_ratios: list[float] | None = None):
    """A page-wide figure ``height_in`` tall with its margins in inches (so they stay the same at
    any size; no layout engine, which would cost more than the drawing) and its axes: one, or a
    grid of ``rows`` x ``cols`` (a 1-D array when one of them is 1) sharing x down a column and y
    along a row when asked."""
    from matplotlib.figure import Figure as MplFigure

    fig = MplFigure(figsize=(width_in, height_in))
    fig.subplots_adjust(left=left_in / width_in, right=1 - right_in / width_in, bottom=bottom_in / height_in,
                        top=1 - top_in / height_in, hspace=hspace, wspace=wspace)
    if rows == 1 and cols == 1:
        return fig, fig.add_subplot()
    axes = fig.subplots(rows, cols, sharex=share_x if rows > 1 else False, sharey=share_y if cols > 1 else False,
                        squeeze=True, gridspec_kw={"height_ratios": height_ratios} if height_ratios else None)
    return fig, axes


def legend_beside(ax, **kw):
    """The legend of ``ax`` right of its axes, top-aligned (the figure needs
    :data:`LEGEND_WIDTH_IN` of right margin)."""
    return ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, **kw)


def legend_above(ax, ncol: int, **kw):
    """The legend of ``ax`` in a row above its axes (the figure needs about 0.35 in of top margin
    per legend row, and the title goes above that)."""
    return ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.01), borderaxespad=0.0, ncol=ncol, **kw)


def colours(n: int) -> list:
    """``n`` distinct colours: tab10 up to ten, else sampled from viridis."""
    from matplotlib import colormaps

    cmap = colormaps["tab10" if n <= 10 else "viridis"]
    return [cmap(i if n <= 10 else i / max(n - 1, 1)) for i in range(n)]


def frequency_axis(ax, top_hz: float = ISO_RANGE_HZ[1], centres: bool = True) -> None:
    """A log frequency axis over 0.5 Hz .. ``top_hz`` (at most 80 Hz) with plain-number ticks, every
    other one-third-octave band of ISO 2631-1 (the 20 bands 1-80 Hz) shaded and, with ``centres``,
    the octave centres among them on a top axis."""
    from matplotlib.ticker import FixedLocator, NullFormatter

    from study.metrics.weighting import BAND_EDGES_HZ

    top_hz = min(top_hz, ISO_RANGE_HZ[1])
    for k, (low, high) in enumerate(BAND_EDGES_HZ):
        if k % 2 == 0 and low < top_hz:
            ax.axvspan(low, min(high, top_hz), color="0.93", lw=0, zorder=0)
    ax.set_xscale("log")
    ax.set_xlim(ISO_RANGE_HZ[0], top_hz)
    ticks = [v for v in (0.5, 1, 2, 5, 10, 20, 50, 80) if v <= top_hz * 1.0001]
    ax.xaxis.set_major_locator(FixedLocator(ticks))
    ax.set_xticklabels([f"{v:g}" for v in ticks])
    ax.xaxis.set_minor_formatter(NullFormatter())
    if not centres:
        return
    top = ax.secondary_xaxis("top")
    shown = [(c, t) for c, t in OCTAVE_CENTRES_HZ if c <= top_hz]
    top.set_xticks([c for c, _ in shown], [t for _, t in shown])
    top.minorticks_off()
    top.set_xlabel("one-third-octave band centre [Hz]", labelpad=2)


def clip_levels(ax, levels, decades: float = PSD_DECADES) -> None:
    """The y range of a log plot of ``levels`` (the plotted values): from its smallest positive value,
    but at most ``decades`` below the largest, to twice the largest."""
    import numpy as np

    values = np.asarray(levels, float)
    values = values[np.isfinite(values) & (values > 0)]
    if values.size:
        peak = float(values.max())
        ax.set_ylim(max(float(values.min()), peak * 10 ** -decades) / 1.5, peak * 2.0)


def in_band(f, p, top_hz: float):
    """The spectrum bins ``(f, p)`` within 0.5 Hz .. ``top_hz``, one bin either side kept so that a
    line reaches the axis edges (the zero-frequency bin never)."""
    import numpy as np

    f, p = np.asarray(f, float), np.asarray(p, float)
    inside = np.flatnonzero((f >= ISO_RANGE_HZ[0]) & (f <= top_hz))
    if not inside.size:
        return f[f > 0], p[f > 0]
    lo, hi = max(inside[0] - 1, 0), min(inside[-1] + 2, len(f))
    keep = slice(lo, hi)
    return f[keep][f[keep] > 0], p[keep][f[keep] > 0]


def rc(salt: str):
    """The report's matplotlib settings, with ``salt`` for reproducible SVG ids."""
    import matplotlib

    return matplotlib.rc_context({**RC, "svg.hashsalt": salt})


def legend_overlaps(fig) -> list[tuple[int, int]]:
    """(legend, axes) index pairs whose boxes overlap, from matplotlib's extents: figure legends
    first, then each axes' legend; axes in ``fig.axes`` order (colour bars and twin axes included)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    renderer = FigureCanvasAgg(fig).get_renderer()
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    found = []
    for i, legend in enumerate(legends):
        box = legend.get_window_extent(renderer)
        for j, ax in enumerate(fig.axes):
            if box.overlaps(ax.bbox):
                found.append((i, j))
    return found


def svg_markup(fig, key: str, label: str) -> str:
    """The figure as SVG markup for inlining: no XML prolog, an id, an accessible name, the count of
    legend/axes overlaps as ``data-legend-overlaps``, and every id inside (and every reference to
    one) prefixed with ``key``, since matplotlib numbers its groups the same way in every figure
    (``figure_1``, ``axes_1``) and one HTML page may hold only one element of each id."""
    overlaps = len(legend_overlaps(fig))
    buf = io.StringIO()
    fig.savefig(buf, format="svg", metadata={"Date": None})
    text = buf.getvalue()
    text = SVG_REFERENCE.sub(lambda m: f"{m.group(1)}{key}-{m.group(2)}", text[text.index("<svg"):])
    label = label.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;")
    return text.replace("<svg ", f'<svg id="{key}-svg" role="img" aria-label="{label}" '
                                 f'data-legend-overlaps="{overlaps}" ', 1)
