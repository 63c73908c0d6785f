"""The registries of responses (study.shared.responses), surrogates (study.surrogates.registry) and study
kinds (study.shared.study_kinds) agree with the code that reads them: the study-file schema, the report's
units, the estimators and the terrains."""
from __future__ import annotations

import json
import typing

import numpy as np
import pytest
from scipy.stats import qmc

from study.config.schema import schema_text
from study.config.study_file import StudyFile
from study.config.terrain import TerrainSpec
from study.report.tables import unit_of
from study.shared.responses import BY_NAME, COMFORT_RESPONSE, KEPT_WHEN_NOT_PASSED, RESPONSES, RIDE_RESPONSES, SHOCK
from study.shared.study_kinds import KINDS, STUDY_KIND_NAMES
from study.surrogates.registry import SURROGATE_NAMES, SURROGATES
from study.surrogates.selection import default_estimators


def test_every_response_unit_is_the_unit_its_name_ends_with():
    assert [(r.name, r.unit) for r in RESPONSES] == [(r.name, unit_of(r.name)) for r in RESPONSES]


def test_the_named_responses_are_rows_of_the_registry():
    assert {COMFORT_RESPONSE, SHOCK, *RIDE_RESPONSES, *KEPT_WHEN_NOT_PASSED} <= set(BY_NAME)
    assert KEPT_WHEN_NOT_PASSED == {SHOCK}


def test_study_file_schema_and_defaults_are_the_registered_names():
    study = json.loads(schema_text("study"))
    assert study["properties"]["study_type"]["enum"] == list(STUDY_KIND_NAMES)
    assert study["properties"]["surrogates"]["items"]["enum"] == list(SURROGATE_NAMES)
    defaults = {name: f.default_factory() for name, f in StudyFile.model_fields.items() if f.default_factory}
    assert defaults["surrogates"] == list(SURROGATE_NAMES)
    assert defaults["responses"] == list(RIDE_RESPONSES)
    assert defaults["thresholds"] == {r.name: r.threshold for r in RESPONSES}


def test_default_estimators_are_the_registered_surrogates_in_order():
    estimators = default_estimators(seed=3, kriging_restarts=2)
    assert list(estimators) == list(SURROGATE_NAMES)
    assert estimators["kriging"].get_params()["n_restarts_optimizer"] == 2
    assert estimators["kriging"].get_params()["random_state"] == 3


@pytest.mark.parametrize("surrogate", SURROGATES, ids=lambda s: s.name)
def test_a_band_from_std_is_a_finite_positive_std(surrogate):
    """A surrogate whose std is its threshold band must predict one; the others may (PRSM) or not (NaN)."""
    X = qmc.LatinHypercube(d=2, seed=1).random(20)
    y = np.exp(X[:, 0]) * np.sin(2.0 * X[:, 1] + 0.5)
    _, std = surrogate.make(0, 1).fit(X, y).predict(X[:5] + 0.01, return_std=True)
    if surrogate.band_from_std:
        assert np.all(np.isfinite(std)) and np.all(std > 0)


def _terrain_fields() -> dict[str, set[str]]:
    """Terrain type -> its fields (study.config.terrain)."""
    union = typing.get_args(typing.get_args(TerrainSpec)[0])
    return {model.model_fields["type"].default: set(model.model_fields) for model in union}


@pytest.mark.parametrize("kind", [k for k in KINDS.values() if k.crossing], ids=lambda k: k.name)
def test_an_obstacle_kind_sizes_its_terrain(kind):
    """An obstacle kind is named as its terrain type and its size variable is one of that terrain's fields."""
    assert kind.size in _terrain_fields()[kind.name]
    assert kind.size_label and kind.obstacle


def test_the_paper_kinds_name_registered_surrogates():
    for kind in KINDS.values():
        if kind.paper:
            assert {kind.paper.best_surrogate, kind.paper.worst_surrogate} - {None} <= set(SURROGATE_NAMES)
