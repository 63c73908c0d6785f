"""ISO 8608 road classes for the report: class labels of roughness values and class axes on plots.

Roughness is the displacement PSD Gd(n0) [m³] at n0 = 0.1 cycles/m; classes A-H have geometric
means 16e-6 * 4^k m³ and boundaries at twice and half of them (study.terrain.iso8608). Plots show
Gd(n0) in units of 1e-4 m³ with the classes marked.
"""
from __future__ import annotations

from study.terrain.iso8608 import ROAD_CLASS_GD_N0_M3, ROAD_CLASS_LOWER_BOUND_M3, classify_gd

#: Names of roughness quantities (design variables of road studies).
ROUGHNESS_NAMES = ("gd_n0_m3",)
#: Plots show Gd(n0) times this factor, in :data:`AXIS_UNIT`.
AXIS_FACTOR = 1e4
AXIS_UNIT = "1e-4 m³"
#: A roughness within this relative distance of a class mean is "the class mean".
MEAN_TOLERANCE = 1e-6


def class_label(gd_n0_m3: float | None) -> str | None:
    """``"C"`` for a Gd(n0) [m³] in class C, ``"C (mean)"`` at its geometric mean; None for None."""
    if gd_n0_m3 is None or not gd_n0_m3 > 0:
        return None
    found = classify_gd(gd_n0_m3)
    mean = ROAD_CLASS_GD_N0_M3[found]
    return f"{found} (mean)" if abs(gd_n0_m3 - mean) <= MEAN_TOLERANCE * mean else found


def class_mean_of(gd_n0_m3: float) -> str | None:
    """The class whose geometric mean ``gd_n0_m3`` is (within :data:`MEAN_TOLERANCE`), else None."""
    return next((c for c, mean in ROAD_CLASS_GD_N0_M3.items() if abs(gd_n0_m3 - mean) <= MEAN_TOLERANCE * mean), None)


def mark_classes(ax, low_m3: float, high_m3: float, axis: str = "x", inside: bool = False,
                 labels: bool = True) -> None:
    """On a plot whose ``axis`` shows Gd(n0) in 1e-4 m³ from ``low_m3`` to ``high_m3``: dotted lines
    at the class boundaries inside, and (with ``labels``) the class letters at the class means, on a
    secondary axis (top or right) or, with ``inside``, written inside the plot (for panels side by
    side)."""
    from matplotlib.ticker import FuncFormatter, NullLocator

    inside_bounds = [b for b in ROAD_CLASS_LOWER_BOUND_M3.values() if low_m3 < b < high_m3]
    line = ax.axvline if axis == "x" else ax.axhline
    for bound in inside_bounds:
        line(bound * AXIS_FACTOR, color="0.45", ls=":", lw=0.8, zorder=1)
    means = [(c, m) for c, m in ROAD_CLASS_GD_N0_M3.items() if low_m3 <= m * (1 + MEAN_TOLERANCE)
             and m <= high_m3 * (1 + MEAN_TOLERANCE)]
    scaled = ax.xaxis if axis == "x" else ax.yaxis
    if scaled.get_scale() == "log":
        plain = FuncFormatter(lambda v, _: f"{v:g}")
        scaled.set_major_formatter(plain)
        scaled.set_minor_formatter(FuncFormatter(lambda v, _: f"{v:g}" if f"{v:g}"[0] in "25" else ""))
    if not labels:
        return
    if inside:
        for c, m in means:
            x, y = (m * AXIS_FACTOR, 0.03) if axis == "x" else (0.97, m * AXIS_FACTOR)
            transform = ax.get_xaxis_transform() if axis == "x" else ax.get_yaxis_transform()
            ax.text(x, y, f"ISO {c}", transform=transform, fontsize=9, color="white", ha="center" if axis == "x"
                    else "right", va="bottom" if axis == "x" else "center", zorder=5,
                    bbox=dict(boxstyle="round,pad=0.15", fc="0.2", ec="none", alpha=0.6))
        return
    secondary = ax.secondary_xaxis("top") if axis == "x" else ax.secondary_yaxis("right")
    (secondary.xaxis if axis == "x" else secondary.yaxis).set_minor_locator(NullLocator())
    ticks, names = [m * AXIS_FACTOR for _, m in means], [f"ISO {c}" for c, _ in means]
    if axis == "x":
        secondary.set_xticks(ticks, names)
        secondary.tick_params(axis="x", labelsize=9, pad=1)
    else:
        secondary.set_yticks(ticks, names)
        secondary.tick_params(axis="y", labelsize=9, pad=1)
