"""Design of experiments: the training points and the test points of a study.

A point is a ``dict`` ``{variable name: value}`` in the study's variable order, values in the
unit of the variable's name (``speed_kmh`` in km/h, ``width_m`` in m, ...). Every value is
rounded to :data:`SIGNIFICANT_DIGITS` significant digits, so that a point, and the run cache key
made from it, is the same on every machine and every run.

Designs (``design.method`` of the study file):

- ``grid``: full factorial over ``levels`` equally spaced values of each variable, min and max
  included. Row order is fixed: **the first variable varies slowest, the last fastest**, every
  variable ascending. For the trench study (``width_m`` then ``speed_kmh``) the rows are all
  speeds at the narrowest width, then all speeds at the next width, and so on: the order of the
  paper's tables.
- ``lhs``: Latin hypercube of ``samples`` points (:class:`scipy.stats.qmc.LatinHypercube`,
  scrambled, ``rng=numpy.random.default_rng(seed)``): each variable's range is cut into
  ``samples`` equal strata and every stratum holds exactly one point.
- ``random``: ``samples`` points uniform in the box (``numpy.random.default_rng(seed)``).
- ``adaptive``: no fixed points; :mod:`study.design.adaptive` chooses them batch by batch while the study
  runs (:mod:`study.execution.adaptive_runs`), so :func:`make_design` refuses it.

Test points are uniform random in the box (``numpy.random.default_rng(test_points.seed)``),
drawn one by one; a candidate closer than :data:`MIN_TEST_DISTANCE` (in the unit cube, where
every variable's range is 0..1) to a training point or an earlier test point is rejected.
Duplicate training points (equal after rounding) are removed, keeping the first.
"""
from __future__ import annotations

import itertools

import numpy as np

from study.config.study_file import DesignVariable, StudyFile

#: Significant digits every design value is rounded to.
SIGNIFICANT_DIGITS = 12

#: Least Euclidean distance, in the unit cube, between a test point and any other point [-].
MIN_TEST_DISTANCE = 0.01

#: Candidates drawn per requested test point before giving up (the box is full) [-].
MAX_DRAWS_PER_TEST_POINT = 1000


def make_design(study: StudyFile) -> list[dict[str, float]]:
    """The training points of ``study``, in design order (see the module docstring)."""
    variables = study.variables
    method = study.design.method
    if method == "adaptive":
        raise ValueError("an adaptive design has no fixed points: they are chosen while the study runs "
                         "(study.execution.adaptive_runs)")
    if method == "grid":
        rows = itertools.product(*(np.linspace(v.min, v.max, v.levels) for v in variables))
    else:
        rng = np.random.default_rng(study.design.seed)
        if method == "lhs":
            from scipy.stats import qmc  # slow to import; only LHS designs need it

            unit_rows = qmc.LatinHypercube(d=len(variables), rng=rng).random(study.design.samples)
        else:
            unit_rows = rng.random((study.design.samples, len(variables)))
        rows = (_from_unit(variables, u) for u in unit_rows)
    return unique_points([_point(variables, row) for row in rows])


def make_test_points(study: StudyFile, training: list[dict[str, float]] | None = None) -> list[dict[str, float]]:
    """``study.test_points.count`` random points, none near a training point or another test point.

    ``training`` defaults to :func:`make_design` of ``study``. Raises ``ValueError`` when the box
    cannot hold that many points this far apart.
    """
    variables = study.variables
    count = study.test_points.count
    if count == 0:
        return []
    if training is None:
        training = make_design(study)
    taken = np.array([_to_unit(variables, p) for p in training]).reshape(-1, len(variables))
    rng = np.random.default_rng(study.test_points.seed)
    points: list[dict[str, float]] = []
    for _ in range(count * MAX_DRAWS_PER_TEST_POINT):
        point = _point(variables, _from_unit(variables, rng.random(len(variables))))
        unit = _to_unit(variables, point)
        if len(taken) == 0 or np.linalg.norm(taken - unit, axis=1).min() >= MIN_TEST_DISTANCE:
            points.append(point)
            taken = np.vstack([taken, unit])
            if len(points) == count:
                return points
    raise ValueError(f"could only place {len(points)} of {count} test points at least "
                     f"{MIN_TEST_DISTANCE} (unit-cube distance) away from every other point")


def unique_points(points: list[dict[str, float]]) -> list[dict[str, float]]:
    """``points`` without repeats (equal values in every variable), first occurrences kept in order."""
    seen: set[tuple] = set()
    out = []
    for p in points:
        key = tuple(p.items())
        if key not in seen:
            seen.add(key)
            out.append(p)
    return out


def round_value(x: float) -> float:
    """``x`` rounded to :data:`SIGNIFICANT_DIGITS` significant digits (e.g. 21.599999999999998 -> 21.6)."""
    return float(f"{float(x):.{SIGNIFICANT_DIGITS}g}")


def _point(variables: list[DesignVariable], row) -> dict[str, float]:
    return {v.name: round_value(x) for v, x in zip(variables, row)}


def _from_unit(variables: list[DesignVariable], unit_row) -> list[float]:
    """Map a row of the unit cube (shape ``(n_variables,)``) into the variables' ranges."""
    return [v.min + u * (v.max - v.min) for v, u in zip(variables, unit_row)]


def _to_unit(variables: list[DesignVariable], point: dict[str, float]) -> np.ndarray:
    """A point in the unit cube, shape ``(n_variables,)``."""
    return np.array([(point[v.name] - v.min) / (v.max - v.min) for v in variables])
