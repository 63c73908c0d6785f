"""The JSON document of a fit (``fit.json``), in the shape the report reads.

    {"inputs": [name1, name2], "rel_rmse_formula": {"name": ..., "text": ...},
     "responses": {response: {"prsm": {metrics}, "kriging": {...}, "rbfnn": {...},
                              "best": name, "best_by_test": name or null, "criterion": "q2_loo",
                              "surfaces": {model: {"x1": [n], "x2": [n], "z": [n rows of n]}}}}}

``z[i][j]`` is the prediction at ``(x1[j], x2[i])``. Undefined numbers (NaN) become null.
"""
from __future__ import annotations

import math

from study.surrogates.surface import surface_grid
from study.surrogates.validation import REL_RMSE_FORMULAS


def fit_summary(result: dict) -> dict:
    """One response's entry without its fitted models: metrics per model, best, best_by_test, criterion."""
    summary = {name: json_safe(result[name]) for name in result["models"]}
    summary.update(best=result["best"], best_by_test=result["best_by_test"], criterion=result["criterion"])
    return summary


def fit_document(results: dict, inputs: list[str], rel_rmse_formula: str, bounds, n: int = 41) -> dict:
    """``fit.json`` for ``results`` (response -> :func:`~study.surrogates.selection.fit_all` result)
    of two ``inputs``, with every model's surface on an ``n`` x ``n`` grid over ``bounds``."""
    responses = {}
    for response, result in results.items():
        entry = fit_summary(result)
        entry["surfaces"] = {}
        for name, model in result["models"].items():
            G1, G2, Z = surface_grid(model, bounds, n)
            entry["surfaces"][name] = json_safe({"x1": G1[0].tolist(), "x2": G2[:, 0].tolist(), "z": Z.tolist()})
        responses[response] = entry
    return {"inputs": list(inputs),
            "rel_rmse_formula": {"name": rel_rmse_formula, "text": REL_RMSE_FORMULAS[rel_rmse_formula]},
            "responses": responses}


def json_safe(value):
    """``value`` with every non-finite float replaced by None (strict JSON has no NaN)."""
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, list):
        return [json_safe(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
