"""Scenario files: every shipped file validates; bad input names file, line and field; exit 2."""
from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from study.cli import main
from study.config.loader import load_run_scenario, load_study, read_yaml
from study.config.schema import SCHEMA_FILES, schema_text
from study.shared.errors import InputError

REPO = Path(__file__).resolve().parents[2]
SHIPPED = sorted((REPO / "scenarios").rglob("*.yaml"))


def test_there_are_shipped_scenarios():
    names = {p.relative_to(REPO / "scenarios").as_posix() for p in SHIPPED}
    for required in ("vehicles/reference.yaml", "paper/uneven_road.yaml", "paper/trench.yaml",
                     "paper/wall.yaml", "quick.yaml", "checks/flat_30kmh.yaml",
                     "checks/road_C_30kmh.yaml", "checks/trench_2p7_6kmh.yaml", "checks/wall_0p9_6kmh.yaml"):
        assert required in names


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.relative_to(REPO).as_posix())
def test_shipped_file_validates_and_names_its_schema(path, capsys):
    assert main(["validate", str(path)]) == 0, capsys.readouterr().err
    first = path.read_text().splitlines()[0]
    match = re.fullmatch(r"# yaml-language-server: \$schema=(\S+)", first)
    assert match, f"{path} does not begin with a yaml-language-server schema line"
    schema_path = (path.parent / match.group(1)).resolve()
    assert schema_path.is_file(), schema_path
    assert schema_path.name == SCHEMA_FILES[_kind(path)]


def _kind(path: Path) -> str:
    return read_yaml(path).node.get("kind", "vehicle")


@pytest.mark.parametrize("kind", sorted(SCHEMA_FILES))
def test_committed_schema_equals_models(kind):
    committed = (REPO / "schemas" / SCHEMA_FILES[kind]).read_text()
    assert committed == schema_text(kind), (
        f"schemas/{SCHEMA_FILES[kind]} is out of date: run `run-study schema --out schemas`")


def test_schema_command_prints_the_committed_schemas(capsys):
    assert main(["schema", "--kind", "run"]) == 0
    out = capsys.readouterr().out
    body = out.split("\n", 1)[1]
    assert json.loads(body) == json.loads((REPO / "schemas" / "run.schema.json").read_text())


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, f"{old!r} not in {path}"
    path.write_text(text.replace(old, new, 1))


def _line_of(path: Path, needle: str) -> int:
    return next(i for i, line in enumerate(path.read_text().splitlines(), 1) if needle in line)


def test_unknown_key_names_file_line_field_and_a_guess(scenarios_copy, capsys):
    f = scenarios_copy / "checks" / "road_C_30kmh.yaml"
    _edit(f, "  waviness: 2.0", "  wavyness: 2.0")
    assert main(["validate", str(f)]) == 2
    err = capsys.readouterr().err
    line = _line_of(f, "wavyness")
    assert f"{f}:{line}:3: terrain.wavyness: unknown key 'wavyness'; did you mean 'waviness'?" in err


def test_negative_speed_names_file_line_field(scenarios_copy, capsys):
    f = scenarios_copy / "checks" / "flat_30kmh.yaml"
    _edit(f, "speed_kmh: 30.0", "speed_kmh: -30.0")
    assert main(["validate", str(f)]) == 2
    err = capsys.readouterr().err
    assert f"{f}:{_line_of(f, 'speed_kmh')}:1: speed_kmh: Input should be greater than 0 (got -30.0)" in err


def test_missing_vehicle_file_names_file_line_field(scenarios_copy, capsys):
    f = scenarios_copy / "checks" / "flat_30kmh.yaml"
    _edit(f, "../vehicles/reference.yaml", "../vehicles/no_such_vehicle.yaml")
    assert main(["validate", str(f)]) == 2
    err = capsys.readouterr().err
    assert f"{f}:{_line_of(f, 'vehicle:')}:1: vehicle: vehicle file not found" in err


def test_sample_rate_not_a_division_of_the_solver_rate_is_refused(scenarios_copy, capsys):
    """Signals are taken at solver steps: 400 Hz at 3000 Hz would silently become 428.6 Hz."""
    f = scenarios_copy / "checks" / "flat_30kmh.yaml"
    _edit(f, "sample_rate_hz: 500.0", "sample_rate_hz: 400.0")
    assert main(["validate", str(f)]) == 2
    err = capsys.readouterr().err
    assert (f"{f}:{_line_of(f, 'sample_rate_hz')}:1: sample_rate_hz: 400 Hz is not the solver rate 3000 Hz "
            "(step 0.000333333 s) divided by a whole number") in err
    assert "choose one of 1500, 1000, 750, 600, 500, 375, 300, 250 Hz" in err


def test_every_problem_is_reported_at_once(scenarios_copy):
    f = scenarios_copy / "checks" / "flat_30kmh.yaml"
    _edit(f, "speed_kmh: 30.0", "speed_kmh: -30.0")
    _edit(f, "settle_s: 1.0", "settle_time: 1.0")
    with pytest.raises(InputError) as exc:
        load_run_scenario(f)
    fields = {p.field for p in exc.value.problems}
    assert {"speed_kmh", "settle_time"} <= fields


def test_study_min_above_max_and_bad_path(scenarios_copy):
    f = scenarios_copy / "paper" / "trench.yaml"
    _edit(f, "    min: 2.0\n    max: 2.7", "    min: 2.7\n    max: 2.0")
    with pytest.raises(InputError) as exc:
        load_study(f)
    (problem,) = exc.value.problems
    assert problem.field == "variables.0" and "must be below max" in problem.message
    assert problem.line == _line_of(f, "- name: width_m")


def test_study_variable_path_must_exist_in_base(scenarios_copy):
    f = scenarios_copy / "paper" / "trench.yaml"
    _edit(f, "path: terrain.width_m", "path: terrain.widht_m")
    with pytest.raises(InputError) as exc:
        load_study(f)
    (problem,) = exc.value.problems
    assert problem.field == "variables.0.path" and problem.line == _line_of(f, "terrain.widht_m")


def test_study_range_giving_an_invalid_run_is_reported_at_the_bound(scenarios_copy):
    f = scenarios_copy / "paper" / "wall.yaml"
    _edit(f, "    min: 3.6", "    min: -3.6")
    with pytest.raises(InputError) as exc:
        load_study(f)
    (problem,) = exc.value.problems
    assert problem.field == "variables.1.min" and "greater than 0" in problem.message


def test_yaml_tags_are_refused(tmp_path):
    f = tmp_path / "evil.yaml"
    f.write_text("kind: run\nname: !!python/object/apply:os.system ['echo hacked']\n")
    with pytest.raises(InputError) as exc:
        read_yaml(f)
    assert "not allowed" in str(exc.value) and ":2:" in str(exc.value)


def test_yaml_syntax_error_has_a_line(tmp_path, capsys):
    f = tmp_path / "broken.yaml"
    f.write_text("kind: run\nterrain: [flat\nspeed_kmh: 3\n")
    assert main(["validate", str(f)]) == 2
    assert f"{f}:" in capsys.readouterr().err


def test_missing_file_exits_2(tmp_path, capsys):
    assert main(["validate", str(tmp_path / "nope.yaml")]) == 2
    assert "file not found" in capsys.readouterr().err


def test_console_script_exit_codes(tmp_path):
    """The installed entry point: 0 on valid input, 2 on bad input."""
    ok = subprocess.run([sys.executable, "-m", "study.cli", "validate", str(REPO / "scenarios/quick.yaml")],
                        capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    bad = subprocess.run([sys.executable, "-m", "study.cli", "validate", str(tmp_path / "x.yaml")],
                         capture_output=True, text=True)
    assert bad.returncode == 2
