"""Rigid-body inertia of the running-gear parts (no Exudyn): principal moments [kg m^2] about the
body's CoM in the hull axes (x forward, y axle / left, z up), from mass [kg] and dimensions [m]."""
from __future__ import annotations


def dual_width(wheel) -> float:
    """Overall axial width of a dual wheel (two discs and the horn gap between them) [m]."""
    return 2.0 * wheel.disc_width_m + wheel.gap_m


def disc_inertia(m: float, r: float, width: float = 0.0) -> tuple[float, float, float]:
    """Solid cylinder of radius ``r`` and axial ``width`` about its axle (local y): polar m r^2 / 2,
    tilt m (3 r^2 + w^2) / 12. The width matters: a thin-disc tilt inertia (m r^2 / 4) makes the
    light support rollers' tilt bushing the stiffest element of the model (explicit step limit)."""
    tilt = m * (3.0 * r * r + width * width) / 12.0
    return (tilt, 0.5 * m * r * r, tilt)


def crank_inertia(m: float, length: float, offset: float) -> tuple[float, float, float]:
    """Swing arm as a block: ``length`` along x, ``offset`` (pivot to wheel plane) along y, 0.12 m high."""
    a = 0.12
    return (m * (offset ** 2 + a * a) / 12.0, m * (length ** 2 + a * a) / 12.0, m * (length ** 2 + offset ** 2) / 12.0)
