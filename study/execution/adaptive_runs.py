"""An adaptive study (``design: {method: adaptive, ...}``) run by the study runner.

:func:`study.design.adaptive.threshold_design` chooses the points; each of its calls of ``evaluate``
becomes runs through the runner's cache and executor (:meth:`study.execution.runner._RunState.evaluate_points`),
and each run's record becomes a design value (:func:`design_value`): a completed run gives its
responses, a ``not_passed`` run lies beyond every limit (the vehicle did not cross the obstacle),
a failed run gives no value. The design is a pure function of the study file and the records, so a
study interrupted and run again replays the finished batches from the cache and proposes the same
next points.

``adaptive.json`` (:data:`ADAPTIVE_JSON`, written with the tables) records the points in the order
chosen with their batch, outcome and run key, the design's history and stop reason, the fitted
scatter of each response (``noise``: the sd of ``ln y`` or of ``y``, :meth:`AdaptiveResult.noise`),
and, for two variables, the threshold curve with its band (and the thresholds at the other
variable's levels when it has ``levels``), in the units of the variables' names.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from study.config.study_file import ADAPTIVE_ALONG, StudyFile
from study.design.adaptive import threshold_design
from study.design.adaptive_model import BEYOND_LIMIT
from study.design.adaptive_result import AdaptiveResult
from study.design.points import round_value

ADAPTIVE_JSON = "adaptive.json"
#: Runs per batch when the study file gives none: the two cores of the reference machine.
DEFAULT_BATCH = 2
#: Tolerance of the stopping rule when the study file gives none (fraction of the along range).
DEFAULT_TOLERANCE = 0.05
#: Values of the other variable on the threshold curve of adaptive.json.
CURVE_POINTS = 41
METHOD = ("Gaussian process with a fitted noise variance, of ln y for positive responses, threshold and band of "
          "the latent mean (noisy level set, Lyu et al. 2021); EGRA's expected feasibility (Bichon et al. 2008), "
          "composite for several responses (Bichon et al. 2011), batches by Kriging believer (Ginsbourger et al. 2010)")


def design_arguments(study: StudyFile) -> dict:
    """The keyword arguments of :func:`threshold_design` for ``study`` (``evaluate`` aside)."""
    design = study.design
    return {"variables": {v.name: (v.min, v.max) for v in study.variables}, "limit": study.adaptive_limits(),
            "along": design.along or ADAPTIVE_ALONG, "budget": design.budget, "batch": design.batch or DEFAULT_BATCH,
            "seed": design.seed, "initial": design.initial,
            "tolerance": design.tolerance or DEFAULT_TOLERANCE}


def run_adaptive_design(study: StudyFile, run_points: Callable[[list[dict]], list[dict]],
                        log: Callable[[str], None] | None = None) -> AdaptiveResult:
    """The adaptive design of ``study``; ``run_points(points) -> records`` runs a batch."""
    limits = study.adaptive_limits()

    def evaluate(points: list[dict]) -> list:
        return [design_value(record, limits) for record in run_points(points)]

    return threshold_design(evaluate, log=log, **design_arguments(study))


def design_value(record: dict | None, limits: dict[str, float]) -> dict | None:
    """A run record as a design value: ``{response: value or None}`` of a completed run,
    ``BEYOND_LIMIT`` for every response of a not_passed run, None for a failed (or missing) run."""
    if record is None or record.get("outcome") == "failed":
        return None
    if record.get("outcome") == "not_passed":
        return {name: BEYOND_LIMIT for name in limits}
    responses = record.get("responses", {})
    return {name: responses.get(name) for name in limits}


def adaptive_document(study: StudyFile, design: AdaptiveResult, keys: list[str], records: dict) -> dict:
    """``adaptive.json``: the design's points in order, its history and, for two variables, the curve."""
    names = list(design.variables)
    points = [{"order": i, "batch": batch, **{n: point[n] for n in names},
               "outcome": (records.get(key) or {}).get("outcome"), "run_key": key[:16]}
              for i, (point, batch, key) in enumerate(zip(design.points, design.batches, keys), start=1)]
    document = {"method": METHOD, "along": design.along, "limits": design.limits, "k_sigma": design.k_sigma,
                "budget": study.design.budget, "batch": study.design.batch or DEFAULT_BATCH,
                "initial": design.batches.count(0), "seed": study.design.seed, "stop_reason": design.stop_reason,
                "points": points, "history": design.history, "noise": design.noise()}
    if len(design.fixed_names) == 1:
        other = design.fixed_names[0]
        document["curve"] = design.curve(CURVE_POINTS)
        variable = next(v for v in study.variables if v.name == other)
        if variable.levels:
            rows = []
            for value in np.linspace(variable.min, variable.max, variable.levels):
                t = design.threshold_at(**{other: round_value(value)})
                rows.append({other: round_value(value), "threshold": t.value, "status": t.status,
                             "low": t.low, "high": t.high, "response": t.response})
            document["levels"] = rows
    return document
