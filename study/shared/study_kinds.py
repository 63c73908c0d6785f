"""The kinds of study (a study file's ``study_type``), one object each: what the study varies,
how its threshold speeds are computed and which of the paper's tables and figures it gives.

- a road study (``road``) gives ride-limited speeds: per road roughness, the lowest speed at which
  a ride index y1..y4 reaches its limit (:func:`study.surrogates.thresholds.ride_limited_speeds`);
- an obstacle study (``trench``, ``wall``, ``half_round``, ``trapezoid``) gives rated speeds: per
  obstacle size (trench width, wall or obstacle height), the speed at which the shock peak y5
  reaches its limit (:func:`study.surrogates.thresholds.obstacle_rated_speeds`), and a speed x size grid of y5;
- ``other`` gives neither: its training points and surrogates only.

The paper (a 2020 study of high-speed tracked vehicles) has a road, a trench and a wall study; their
kinds carry its table and figure numbers, designs and best surrogates (:class:`PaperStudy`), which
the report prints beside this model's. The half-round and trapezoid have none.

Add a kind: a row in :data:`KINDS` (its terrain in study.config.terrain), then regenerate the
study-file schema (``run-study schema --out schemas``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Literal, Mapping

#: ``thresholds`` of a kind: ride-limited speeds per roughness, rated speeds per obstacle size
#: (the ``kind`` of its thresholds.json), or none.
RIDE, OBSTACLE = "ride", "obstacle"


@dataclass(frozen=True)
class PaperStudy:
    """What the paper has of a kind of study.

    ``points_table``: number of its table of the training samples (road: 6); ``grid_table``: of
    the y5 speed x size grid (trench 9, wall 10); ``accuracy_tables``: of the surrogates' accuracy,
    one per measure (road: R² 14, relative RMSE 15) or one for both (trench 16, wall 17);
    ``surface_figures``: its figures of the response surfaces, as a caption names them
    (``{response}``: the response's short label); ``training_runs``, ``test_points`` and
    ``ranges`` (variable -> (min, max)) of its design; ``best_surrogate`` (the most accurate on its
    test points), and where it names one ``worst_surrogate`` with its mean test R² over the responses.
    """

    surface_figures: str
    training_runs: int
    test_points: int
    best_surrogate: str
    points_table: str | None = None
    grid_table: str | None = None
    accuracy_tables: tuple[str, ...] = ()
    ranges: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    worst_surrogate: str | None = None
    worst_surrogate_r2: float | None = None


@dataclass(frozen=True)
class StudyKind:
    """One kind of study: ``name`` (the ``study_type`` value), ``label`` in table titles
    (``vertical-wall`` study), ``obstacle`` as a sentence names it (crossing the ``wall``), the
    ``size`` variable of an obstacle study and ``size_label`` (per ``wall height``),
    ``thresholds`` (:data:`RIDE`, :data:`OBSTACLE` or None), ``passability_limits`` (the keys of
    its group in passability.json drawn on the pass/fail map, with their labels) and ``paper``."""

    name: str
    label: str
    thresholds: Literal["ride", "obstacle"] | None
    obstacle: str = ""
    size: str | None = None
    size_label: str = ""
    passability_limits: tuple[tuple[str, str], ...] = ()
    paper: PaperStudy | None = None

    @property
    def ride(self) -> bool:
        """True for a ride study on random roads (ride-limited speeds)."""
        return self.thresholds == RIDE

    @property
    def crossing(self) -> bool:
        """True for an obstacle-crossing study (rated speeds, the y5 grid)."""
        return self.thresholds == OBSTACLE


KINDS = MappingProxyType({kind.name: kind for kind in (
    StudyKind("road", "uneven-road", RIDE, paper=PaperStudy(
        "Figures 24 (PRSM), 25 (Kriging) and 26 (RBF network) for {response}", 40, 15, "rbfnn",
        points_table="6", accuracy_tables=("14", "15"), worst_surrogate="kriging", worst_surrogate_r2=0.9)),
    StudyKind("trench", "trench", OBSTACLE, "trench", "width_m", "trench width",
              (("static_method_m", "static method"), ("kuhner_m", "Kuhner stand-in"),
               ("simulated_limit_m", "passed at 6 km/h")),
              PaperStudy("Figure 27 a-c", 64, 10, "rbfnn", grid_table="9", accuracy_tables=("16",),
                         ranges={"width_m": (2.0, 2.7), "speed_kmh": (7.2, 57.6)})),
    StudyKind("wall", "vertical-wall", OBSTACLE, "wall", "height_m", "wall height",
              (("stage1_m", "first stage"), ("stage1_bound_m", "first-stage bound"), ("stage2_m", "second stage"),
               ("simulated_limit_m", "passed at 6 km/h")),
              PaperStudy("Figure 28 a-c", 48, 10, "prsm", grid_table="10", accuracy_tables=("17",),
                         ranges={"height_m": (0.4, 0.9), "speed_kmh": (3.6, 28.8)})),
    StudyKind("half_round", "half-round", OBSTACLE, "half-round", "height_m", "half-round height"),
    StudyKind("trapezoid", "trapezoid", OBSTACLE, "trapezoid", "height_m", "trapezoid height"),
    StudyKind("other", "", None),
)})
STUDY_KIND_NAMES = tuple(KINDS)
#: The kinds the paper has, in its order.
PAPER_KINDS = tuple(kind for kind in KINDS.values() if kind.paper is not None)
