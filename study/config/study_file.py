"""Study file (``kind: study``): a base run scenario, design variables, a design, responses.

Each design point overrides the base run scenario at the variables' ``path`` (a dotted path into
the run scenario, e.g. ``speed_kmh`` or ``terrain.width_m``) and becomes one run.
"""
from __future__ import annotations

import math
from typing import Literal, Optional

from pydantic import Field, field_validator, model_validator

from study.config.base import StrictModel
from study.shared.responses import PAPER_THRESHOLDS, RESPONSE_NAMES, RIDE_RESPONSES
from study.shared.study_kinds import STUDY_KIND_NAMES
from study.surrogates.registry import SURROGATE_NAMES

#: Most runs a study may plan (training or test points): 10,000 full-model runs of 10 s are about
#: a week on 100 cores; a bigger number is a typing error (``samples: 1e8``), refused before planning.
MAX_STUDY_RUNS = 10_000
#: A study name is one folder name: letters, digits, '.', '_', '-', not starting with '.'.
STUDY_NAME_PATTERN = r"^[A-Za-z0-9_][A-Za-z0-9._-]{0,99}$"
#: The variable an adaptive design's threshold is a value of, unless ``design.along`` says otherwise.
ADAPTIVE_ALONG = "speed_kmh"


class DesignVariable(StrictModel):
    """One design variable: its column name, where it goes in the run scenario, its range."""

    name: str = Field(..., description="Column name in the study table, unit in the name (e.g. speed_kmh).")
    path: str = Field(..., description="Dotted path into the run scenario that this variable sets (e.g. terrain.width_m).")
    min: float = Field(..., description="Lower bound, in the unit of the name.")
    max: float = Field(..., description="Upper bound, in the unit of the name.")
    levels: Optional[int] = Field(None, ge=2, le=MAX_STUDY_RUNS,
                                  description="Number of equally spaced levels (grid designs).")

    @model_validator(mode="after")
    def _range(self):
        if self.min >= self.max:
            raise ValueError(f"min ({self.min}) must be below max ({self.max})")
        return self


#: Fields of ``design`` that only the adaptive method reads.
ADAPTIVE_FIELDS = ("initial", "budget", "batch", "along", "tolerance")


class Design(StrictModel):
    """How the training points are chosen.

    ``adaptive`` (study.adaptive): an initial Latin hypercube of ``initial`` runs, then batches of
    ``batch`` runs placed where the responses reach their thresholds along ``along``, up to
    ``budget`` runs in all, or fewer when the threshold band is narrower than ``tolerance``.
    """

    method: Literal["grid", "lhs", "random", "adaptive"] = Field(
        ..., description="Full-factorial grid, Latin hypercube, uniform random, or adaptive (runs placed where the "
                         "responses reach their thresholds).")
    samples: Optional[int] = Field(None, ge=1, le=MAX_STUDY_RUNS, description="Number of points (lhs, random).")
    seed: int = Field(0, ge=0, description="Random seed (lhs, random, adaptive).")
    initial: Optional[int] = Field(None, ge=3, le=MAX_STUDY_RUNS, description="Runs of the initial design (adaptive; default: five per "
                                                           "variable, at most half the budget).")
    budget: Optional[int] = Field(None, ge=3, le=MAX_STUDY_RUNS, description="Runs in all, the initial design included (adaptive).")
    batch: Optional[int] = Field(None, ge=1, le=MAX_STUDY_RUNS, description="Runs per batch after the initial design, run in parallel "
                                                         "(adaptive; default 2).")
    along: Optional[str] = Field(None, description="The variable the threshold is a value of (adaptive; default "
                                                   "speed_kmh).")
    tolerance: Optional[float] = Field(None, gt=0, le=1, description=(
        "Stop before the budget when the widest threshold band is at most this fraction of the along variable's "
        "range (adaptive; default 0.05)."))

    @model_validator(mode="after")
    def _fields_of_the_method(self):
        given = [name for name in ADAPTIVE_FIELDS if getattr(self, name) is not None]
        if self.method == "adaptive":
            if self.samples is not None:
                raise ValueError("samples is for lhs and random designs; an adaptive design takes budget "
                                 "(runs in all) and initial")
            if self.budget is None:
                raise ValueError("an adaptive design needs budget (runs in all, the initial design included)")
            if self.initial is not None and self.initial > self.budget:
                raise ValueError(f"initial ({self.initial}) must not exceed budget ({self.budget})")
        elif given:
            raise ValueError(f"design fields {', '.join(given)} are for method: adaptive only (method is {self.method!r})")
        return self


class TestPoints(StrictModel):
    """Random test points for the surrogates' held-out accuracy, distinct from the training points."""

    count: int = Field(0, ge=0, le=MAX_STUDY_RUNS, description="Number of random test points (0: none).")
    seed: int = Field(1, ge=0, description="Random seed.")


class ReportOptions(StrictModel):
    """What the report shows."""

    title: str = Field("", description="Report title (default: the study name).")
    rel_rmse: Literal["rmse_over_mean", "mean_relative"] = Field(
        "rmse_over_mean", description="Relative-RMSE formula (the paper's is lost; both are named options).")
    evaluation_start_s: float = Field(0.0, ge=0, description="Start of the evaluation window after driving starts [s].")


class StudyFile(StrictModel):
    """A study YAML file (``kind: study``)."""

    kind: Literal["study"] = Field("study", description="File kind marker: 'study'.")
    name: str = Field(..., pattern=STUDY_NAME_PATTERN,
                      description="Study name (folder and report name): one folder name, no '/' and no leading '.'.")
    description: str = Field("", description="Free text.")
    study_type: Literal[STUDY_KIND_NAMES] = Field(
        "other", description="The kind of study (study.study_kinds): selects its tables and its threshold speeds "
                             "(ride-limited per road roughness, or rated per obstacle size).")
    base: str = Field(..., description="Path of the base run scenario file, relative to this file.")
    variables: list[DesignVariable] = Field(..., min_length=1, description="Design variables.")
    design: Design
    test_points: TestPoints = Field(default_factory=TestPoints)
    responses: list[str] = Field(default_factory=lambda: list(RIDE_RESPONSES), description="Responses to fit.")
    thresholds: dict[str, float] = Field(default_factory=lambda: dict(PAPER_THRESHOLDS),
                                         description="Limit per response, in its unit.")
    surrogates: list[Literal[SURROGATE_NAMES]] = Field(
        default_factory=lambda: list(SURROGATE_NAMES), description="Surrogates to fit.")
    report: ReportOptions = Field(default_factory=ReportOptions)

    @field_validator("responses", "thresholds")
    @classmethod
    def _known_responses(cls, v, info):
        for r in v:
            if r not in RESPONSE_NAMES:
                raise ValueError(f"unknown response {r!r} in {info.field_name}; known: {', '.join(RESPONSE_NAMES)}")
        return v

    @field_validator("design")
    @classmethod
    def _adaptive_along(cls, design, info):
        names = [v.name for v in info.data.get("variables") or []]
        if design.method == "adaptive":
            along = design.along or ADAPTIVE_ALONG
            if names and along not in names:
                raise ValueError(f"along: {along!r} is not a design variable; variables: {', '.join(names)}")
            if names and len(names) < 2:
                raise ValueError("an adaptive design needs at least two variables: the threshold's and another")
        return design

    @model_validator(mode="after")
    def _design_consistent(self):
        names = [v.name for v in self.variables]
        if len(set(names)) != len(names):
            raise ValueError(f"duplicate variable names: {names}")
        if self.design.method == "grid":
            missing = [v.name for v in self.variables if v.levels is None]
            if missing:
                raise ValueError(f"grid design needs levels on every variable; missing on {missing}")
            points = math.prod(v.levels for v in self.variables)
            if points > MAX_STUDY_RUNS:
                raise ValueError(f"grid of {points} points: more than the {MAX_STUDY_RUNS} runs a study may have")
        elif self.design.method == "adaptive":
            if not self.adaptive_limits():
                raise ValueError(f"an adaptive design needs a threshold for at least one of the responses "
                                 f"{self.responses}; thresholds has {sorted(self.thresholds)}")
        elif self.design.samples is None:
            raise ValueError(f"design method {self.design.method!r} needs samples")
        return self

    def adaptive_limits(self) -> dict[str, float]:
        """The responses an adaptive design locates, with their limits: the study's responses that
        have a threshold, in the order of ``responses``."""
        return {r: float(self.thresholds[r]) for r in self.responses if r in self.thresholds}
