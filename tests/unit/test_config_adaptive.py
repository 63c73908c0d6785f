"""Adaptive designs in study files: ``design: {method: adaptive, initial, budget, batch}`` validates,
and every misuse is reported at the design with a message that says what to change."""
from __future__ import annotations

from pathlib import Path

import pytest

from study.cli import main
from study.config.loader import load_study
from study.shared.errors import InputError

GRID = "design:\n  method: grid\n"


def _adaptive(scenarios_copy: Path, design: str) -> Path:
    path = scenarios_copy / "paper" / "trench.yaml"
    text = path.read_text()
    assert GRID in text
    path.write_text(text.replace(GRID, design, 1))
    return path


def _line_of(path: Path, needle: str) -> int:
    return next(i for i, line in enumerate(path.read_text().splitlines(), 1) if needle in line)


def test_an_adaptive_trench_study_validates(scenarios_copy, capsys):
    path = _adaptive(scenarios_copy, "design:\n  method: adaptive\n  initial: 10\n  budget: 21\n  batch: 2\n")
    study = load_study(path).study
    assert (study.design.initial, study.design.budget, study.design.batch) == (10, 21, 2)
    assert study.adaptive_limits() == {"y5_shock_peak_mps2": 25.0}
    assert main(["validate", str(path)]) == 0, capsys.readouterr().err


@pytest.mark.parametrize("design, message", [
    ("design:\n  method: adaptive\n  batch: 2\n", "an adaptive design needs budget"),
    ("design:\n  method: adaptive\n  initial: 30\n  budget: 21\n", "initial (30) must not exceed budget (21)"),
    ("design:\n  method: adaptive\n  budget: 21\n  samples: 21\n", "samples is for lhs and random designs"),
    ("design:\n  method: adaptive\n  budget: 21\n  along: width\n", "along: 'width' is not a design variable"),
    ("design:\n  method: grid\n  budget: 21\n", "design fields budget are for method: adaptive only"),
])
def test_a_misused_adaptive_design_is_reported_at_the_design(scenarios_copy, design, message):
    path = _adaptive(scenarios_copy, design)
    with pytest.raises(InputError) as exc:
        load_study(path)
    (problem,) = exc.value.problems
    assert problem.field == "design" and message in problem.message
    assert problem.line == _line_of(path, "design:") and problem.path == str(path)


def test_an_adaptive_design_needs_a_limit_for_a_response(scenarios_copy):
    path = _adaptive(scenarios_copy, "design:\n  method: adaptive\n  budget: 21\nthresholds: {}\n")
    with pytest.raises(InputError) as exc:
        load_study(path)
    assert "needs a threshold for at least one of the responses" in exc.value.problems[0].message


def test_validate_exits_2_on_a_bad_adaptive_design(scenarios_copy, capsys):
    path = _adaptive(scenarios_copy, "design:\n  method: adaptive\n  budget: 2\n")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:{_line_of(path, 'budget: 2')}:3: design.budget: Input should be greater than or equal to 3" in err
