"""What follows a study's simulations: fit the surrogates, find the threshold speeds, build the report.

``after_study(study_dir)`` reads ``study.json``, ``table.csv`` and ``test.csv`` and writes
``fit.json`` (surrogate accuracy and surfaces), ``thresholds.json`` (ride-limited or
obstacle-rated speeds from the best model of each response, every surrogate's under ``by_model``;
roads at the ISO 8608 class means in the range too, and beside the ride indices the 6 W
absorbed-power speed from the same surrogates and bands; which of them the study's kind says,
:mod:`study.shared.study_kinds`) and the HTML/Excel report. It reruns
no simulation. Surrogates are fitted on completed runs only; a response that cannot be fitted
(too few completed runs, constant values) is skipped with its reason printed, never guessed.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from study.shared.errors import InputError, Problem
from study.shared.files import write_json
from study.shared.responses import COMPANION_RESPONSES, PAPER_THRESHOLDS, RIDE_RESPONSES, SHOCK
from study.shared.study_kinds import KINDS, OBSTACLE, RIDE
from study.shared.tables import read_table
from study.terrain.iso8608 import ROAD_CLASS_GD_N0_M3

SPEED_INPUT = "speed_kmh"
#: Roughness values per threshold-speed table of a road study (equally spaced over the studied range).
RIDE_TABLE_ROWS = 6
#: Band of the threshold speeds: the best model's mean +- this many predictive standard deviations
#: when its std is a band (study.surrogates.registry ``band_from_std``: Kriging), else the spread of
#: a k-fold ensemble of the best model.
K_SIGMA = 2.0


def after_study(study_dir: str | Path, log=print) -> dict[str, Path]:
    """Fit, thresholds and report for a finished study folder; returns the written files by name."""
    out = Path(study_dir)
    meta = _read_meta(out)
    inputs = [v["name"] for v in meta["variables"]]
    written: dict[str, Path] = {}
    if write_passability(out, meta):
        written["passability"] = out / "passability.json"
    fits = fit_study(out, meta, inputs, log)
    thresholds = threshold_document(meta, inputs, fits) if fits else None
    if fits:
        written["fit"] = out / "fit.json"
    else:
        (out / "fit.json").unlink(missing_ok=True)  # an earlier study's surfaces: not of these tables
    if thresholds is not None:
        write_json(out / "thresholds.json", thresholds, sort_keys=False)
        written["thresholds"] = out / "thresholds.json"
    else:
        (out / "thresholds.json").unlink(missing_ok=True)
    from study.report.build import build_report

    written.update(build_report([out], out))
    return written


def write_passability(out: Path, meta: dict) -> bool:
    """``passability.json`` (Tables 7/8) from the study's vehicle, unless one for this vehicle is
    there already (``run-study passability --verify --out`` writes one with simulated limits); one
    computed for another vehicle is replaced."""
    from study.config.loader import load_run_file, resolve_vehicle
    from study.execution.folder import passability_matches
    from study.answers.passability import passability

    target = out / "passability.json"
    base = meta.get("base_file")
    if not base or not Path(base).is_file():
        return False
    run_file, doc = load_run_file(base)
    vehicle = resolve_vehicle(run_file, doc)
    if target.is_file() and passability_matches(target, vehicle):
        return False
    write_json(target, passability(vehicle), sort_keys=False)
    return True


def fit_study(out: Path, meta: dict, inputs: list[str], log=print) -> dict:
    """Fit every response of the study; write ``fit.json``; return response -> fit_all result."""
    from study.surrogates.document import fit_document
    from study.surrogates.selection import fit_all, min_training_points

    if len(inputs) != 2:
        log(f"fit: skipped, the surrogates' figures and thresholds need two design variables, not {len(inputs)}")
        return {}
    rel_rmse = meta.get("report", {}).get("rel_rmse", "rmse_over_mean")
    results = {}
    for response in fitted_responses(out, meta, inputs, log):
        X, y = _completed(out / "table.csv", inputs, response)
        Xt, yt = _completed(out / "test.csv", inputs, response) if (out / "test.csv").is_file() else (None, None)
        if len(y) < min_training_points(len(inputs)):
            log(f"fit: {response} skipped: {len(y)} completed runs, at least {min_training_points(len(inputs))} needed")
            continue
        try:
            has_test = yt is not None and len(yt) > 0
            results[response] = fit_all(X, y, Xt if has_test else None, yt if has_test else None,
                                        seed=0, rel_rmse_formula=rel_rmse)
            results[response]["training_data"] = (X, y)
        except ValueError as exc:
            log(f"fit: {response} skipped: {exc}")
    if results:
        bounds = [(v["min"], v["max"]) for v in meta["variables"]]
        document = fit_document(results, inputs, rel_rmse, bounds)
        write_json(out / "fit.json", document, sort_keys=False)
    return results


def fitted_responses(out: Path, meta: dict, inputs: list[str], log=print) -> list[str]:
    """The study's responses, and on a road (ride-limited speeds) the companions
    (:data:`study.shared.responses.COMPANION_RESPONSES`, the driver's absorbed power) when table.csv has a
    value for every completed run: their limits give speeds beside the ride indices'."""
    responses = list(meta["responses"])
    kind = KINDS.get(meta.get("study_type"))
    if kind is None or kind.thresholds != RIDE:
        return responses
    for companion in COMPANION_RESPONSES:
        if companion in responses:
            continue
        try:
            _completed(out / "table.csv", inputs, companion)
        except InputError as exc:
            log(f"fit: {companion} not fitted beside the ride indices: {exc.problems[0].message}")
            continue
        responses.append(companion)
    return responses


def threshold_document(meta: dict, inputs: list[str], fits: dict) -> dict | None:
    """``thresholds.json`` as the study's kind computes it (:mod:`study.shared.study_kinds`): ride-limited
    speeds per roughness (road) or rated speeds per obstacle size (trench, wall, half-round,
    trapezoid); None for a kind without thresholds, without a speed variable or without the
    fitted responses they need."""
    kind = KINDS.get(meta.get("study_type"))
    if SPEED_INPUT not in inputs or kind is None:
        return None
    study = _ThresholdInputs(meta, inputs, fits)
    if kind.thresholds == RIDE:
        return study.ride_limited()
    if kind.thresholds == OBSTACLE:
        return study.rated()
    return None


class _ThresholdInputs:
    """What a study's threshold speeds are computed from: the speed range, the other variable,
    the limits and the fitted models of each response."""

    def __init__(self, meta: dict, inputs: list[str], fits: dict):
        self.inputs, self.fits = inputs, fits
        self.other = next(name for name in inputs if name != SPEED_INPUT)
        variables = {v["name"]: v for v in meta["variables"]}
        self.variable = variables[self.other]
        self.speed_range = (variables[SPEED_INPUT]["min"], variables[SPEED_INPUT]["max"])
        self.limits = meta.get("thresholds", {})

    def best(self, response):
        result = self.fits[response]
        return result["models"][result["best"]]

    def ensemble(self, response):
        """A k-fold ensemble of the best model (its spread is the band), unless that model's
        predictive std is the band."""
        from study.surrogates.registry import band_from_std
        from study.surrogates.validation import fold_models

        if band_from_std(self.fits[response]["best"]):
            return ()
        X, y = self.fits[response]["training_data"]
        return fold_models(self.best(response), X, y)

    def ride_limited(self) -> dict | None:
        """Per roughness (RIDE_TABLE_ROWS over the range and the ISO 8608 class means in it), each
        fitted ride index's threshold speed and the ride-limited speed."""
        from study.surrogates import thresholds as th

        fitted = [r for r in RIDE_RESPONSES if r in self.fits]
        if not fitted:
            return None
        companions = [r for r in COMPANION_RESPONSES if r in self.fits]
        values = np.linspace(self.variable["min"], self.variable["max"], RIDE_TABLE_ROWS)
        values = np.union1d(values, [g for g in ROAD_CLASS_GD_N0_M3.values() if values[0] <= g <= values[-1]])
        limits = {r: self.limits.get(r, PAPER_THRESHOLDS[r]) for r in fitted + companions}

        def document(models: dict, banded: bool) -> dict:
            def band(names):
                return dict(k_sigma=K_SIGMA, ensembles={r: self.ensemble(r) for r in names}) if banded else {}

            rows = th.ride_limited_speeds({r: models[r] for r in fitted}, values, self.speed_range,
                                          {r: limits[r] for r in fitted}, input_names=self.inputs, **band(fitted))
            extra = th.companion_speeds({r: models[r] for r in companions}, values, self.speed_range,
                                        {r: limits[r] for r in companions}, input_names=self.inputs,
                                        **band(companions)) if companions else None
            return th.ride_document(rows, roughness_name=self.other, companions=extra)

        return dict(document({r: self.best(r) for r in fitted + companions}, banded=True), by_model=th.speeds_by_model(
            {r: self.fits[r] for r in fitted + companions}, lambda models: document(models, banded=False)))

    def rated(self) -> dict | None:
        """Per obstacle size (the levels of the size variable, else RIDE_TABLE_ROWS over its range),
        the speed at which the shock peak y5 reaches its limit."""
        from study.surrogates import thresholds as th

        if SHOCK not in self.fits:
            return None
        sizes = np.linspace(self.variable["min"], self.variable["max"], self.variable.get("levels") or RIDE_TABLE_ROWS)
        limit = self.limits.get(SHOCK, th.SHOCK_LIMIT_MPS2)
        rows = th.obstacle_rated_speeds(self.best(SHOCK), sizes, self.speed_range, limit, input_names=self.inputs,
                                        k_sigma=K_SIGMA, ensemble=self.ensemble(SHOCK))
        return dict(th.obstacle_document(rows, size_name=self.other, limit_mps2=limit), by_model=th.speeds_by_model(
            {SHOCK: self.fits[SHOCK]}, lambda models: th.obstacle_document(th.obstacle_rated_speeds(
                models[SHOCK], sizes, self.speed_range, limit, input_names=self.inputs), size_name=self.other)))


def _completed(path: Path, inputs: list[str], response: str) -> tuple[np.ndarray, np.ndarray]:
    """Inputs ``(n, len(inputs))`` and one response ``(n,)`` of the completed rows of a study table
    (a missing value in a completed row is an InputError naming file, line and column)."""
    table, _ = read_table(str(path), inputs + [response])
    return table[:, :-1], table[:, -1]


def _read_meta(out: Path) -> dict:
    path = out / "study.json"
    if not path.is_file():
        raise InputError(Problem(str(path), 0, 0, "", "not a study folder: study.json is missing"))
    try:
        meta = json.loads(path.read_text())
    except ValueError as exc:
        raise InputError(Problem(str(path), getattr(exc, "lineno", 0), getattr(exc, "colno", 0), "",
                                 f"malformed JSON: {exc}")) from None
    for key in ("variables", "responses"):
        if key not in meta:
            raise InputError(Problem(str(path), 0, 0, key, "missing in study.json"))
    return meta
