"""A fitted two-input surrogate evaluated on a fine grid, for surface and contour figures."""
from __future__ import annotations

import numpy as np


def surface_grid(model, bounds, n: int = 41) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Evaluate ``model`` on an ``n`` x ``n`` grid over ``bounds = ((lo1, hi1), (lo2, hi2))``, given
    in the model's input-column order and units.

    Returns ``(G1, G2, Z)``, each of shape ``(n, n)`` as from ``numpy.meshgrid`` (``G1`` varies
    along axis 1, ``G2`` along axis 0), ready for matplotlib's ``contour`` or ``plot_surface``.
    """
    if len(bounds) != 2:
        raise ValueError(f"surface_grid needs bounds for exactly 2 inputs, got {len(bounds)}")
    (lo1, hi1), (lo2, hi2) = bounds
    G1, G2 = np.meshgrid(np.linspace(lo1, hi1, n), np.linspace(lo2, hi2, n))
    Z = np.asarray(model.predict(np.column_stack([G1.ravel(), G2.ravel()]))).reshape(G1.shape)
    return G1, G2, Z
