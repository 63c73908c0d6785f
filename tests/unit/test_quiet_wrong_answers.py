"""Files that used to pass validation and then give a study or a run that finishes with a wrong
answer (exit 0) or fails later: each is now refused by ``validate``, with exit code 2 and the file,
line and field, before anything is simulated. Geometry is checked from the vehicle file alone."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from study.cli import main

REFERENCE = "vehicles/reference.yaml"


def _validate(capsys, *paths: Path) -> tuple[int, str]:
    code = main(["validate", *map(str, paths)])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return code, err


def _no_simulation(monkeypatch):
    """Any simulation started fails the test: the refusal must come first."""
    import study.run.simulate

    def refuse(*args, **kwargs):
        raise AssertionError("a simulation started for a scenario that should have been refused")

    monkeypatch.setattr(study.run.simulate, "simulate", refuse)


def _edit(path: Path, replace: dict[str, str], to: Path | None = None) -> Path:
    text = path.read_text()
    for old, new in replace.items():
        assert old in text, old
        text = text.replace(old, new, 1)
    (to or path).write_text(text)
    return to or path


def _located(err: str, path: Path, field: str) -> bool:
    return re.search(re.escape(str(path)) + r":\d+:\d+: " + re.escape(field) + ": ", err) is not None


@pytest.mark.parametrize("old, name", [("- name: speed_kmh", "outcome"), ("- name: gd_n0_m3", "y1_driver_av_mps2"),
                                       ("- name: gd_n0_m3", "run_key"), ("- name: speed_kmh", "point")])
def test_a_design_variable_named_like_a_result_column_is_refused(scenarios_copy, capsys, old, name):
    """The table would get two columns of that name (and the fit read the wrong one: "0 completed runs")."""
    study = _edit(scenarios_copy / "quick.yaml", {old: f"- name: {name}"}, scenarios_copy / "named.yaml")
    code, err = _validate(capsys, study)
    index = 0 if "speed" in old else 1
    assert code == 2 and _located(err, study, f"variables.{index}.name"), err
    assert f"{name!r} is the name of a result column" in err, err


def test_two_variables_setting_one_field_are_refused(scenarios_copy, capsys):
    study = _edit(scenarios_copy / "quick.yaml", {"path: terrain.gd_n0_m3": "path: speed_kmh"},
                  scenarios_copy / "twice.yaml")
    code, err = _validate(capsys, study)
    assert code == 2 and "set the same field twice (speed_kmh)" in err, err


@pytest.mark.parametrize("terrain, position", [("wall", "0.1"), ("wall", "3.2"), ("trench", "3.5")])
def test_an_obstacle_under_the_vehicle_at_the_start_is_refused(scenarios_copy, capsys, monkeypatch, terrain, position):
    """A wall at 0.1 m was driven through and reported completed and crossed (exit 0); the hull's
    front reaches 3.4 m, so a wall at 3.2 m or a trench at 3.5 m with its 0.2 m rounding starts under it."""
    _no_simulation(monkeypatch)
    source = scenarios_copy / "checks" / ("wall_0p9_6kmh.yaml" if terrain == "wall" else "trench_2p7_6kmh.yaml")
    replace = {"position_m: 7.0": f"position_m: {position}"}
    if terrain == "trench":
        replace["depth_m: 2.0"] = "depth_m: 2.0\n  edge_radius_m: 0.2"
    run = _edit(source, replace)
    code, err = _validate(capsys, run)
    assert code == 2 and _located(err, run, "terrain.position_m") and "under the vehicle at the start" in err, err
    assert "its hull x = 3.400 m" in err and "put the obstacle beyond 3.400 m" in err, err
    code = main(["simulate", str(run), "--out", str(scenarios_copy / "out"), "--quiet"])
    assert code == 2


def test_an_obstacle_just_ahead_of_the_vehicle_is_accepted(scenarios_copy, capsys):
    run = _edit(scenarios_copy / "checks" / "wall_0p9_6kmh.yaml", {"position_m: 7.0": "position_m: 3.5"})
    code, err = _validate(capsys, run)
    assert code == 0, err


def test_an_obstacle_range_reaching_under_the_vehicle_is_refused_at_the_variable(scenarios_copy, capsys):
    study = _edit(scenarios_copy / "paper" / "wall.yaml",
                  {"  - name: height_m\n    path: terrain.height_m\n    min: 0.4\n    max: 0.9\n    levels: 6":
                   "  - name: position_m\n    path: terrain.position_m\n    min: 1.0\n    max: 9.0\n    levels: 6"})
    code, err = _validate(capsys, study)
    assert code == 2 and _located(err, study, "variables.0.min") and "under the vehicle at the start" in err, err


@pytest.mark.parametrize("replace, field, message", [
    ({"duration_s: 10.0": "distance_m: 1\nspeed_kmh: 1.0e-6", "speed_kmh: 30.0": ""}, "distance_m",
     "1 m at 1e-06 km/h is a drive of 3.6e+06 s, longer than the 3600 s a run may last"),
    ({"duration_s: 10.0": "duration_s: 1.0e-12"}, "duration_s", "shorter than the 2 samples a run must record"),
    ({"duration_s: 10.0": "distance_m: 1.0e-9"}, "distance_m", "shorter than the 2 samples a run must record"),
    ({"duration_s: 10.0": "duration_s: 3600", "sample_rate_hz: 500.0": "sample_rate_hz: 1000.0"}, "duration_s",
     "more than the 2,000,000 a run may hold"),
    ({"sample_rate_hz: 500.0": "sample_rate_hz: 500.0\nsolver:\n  step_size_s: 1.0e-7"}, "solver.step_size_s",
     "more than the 50,000,000 a run may take"),
])
def test_a_drive_no_run_can_record_or_finish_is_refused(scenarios_copy, capsys, monkeypatch, replace, field, message):
    """``speed_kmh: 1e-6`` with ``distance_m: 1`` passed validation and failed as a "divergence at
    t = -0.031 s"; a drive of 1e-12 s wrote no time series and said it had."""
    _no_simulation(monkeypatch)
    run = _edit(scenarios_copy / "checks" / "flat_30kmh.yaml", replace)
    code, err = _validate(capsys, run)
    assert code == 2 and _located(err, run, field) and message in err, err


def test_a_whole_number_field_as_a_sampled_variable_is_refused(scenarios_copy, capsys):
    """``terrain.seed`` as an LHS variable passed validation; the run then refused 1.37 as a seed."""
    seed = "  - name: seed\n    path: terrain.seed\n    min: 1\n    max: 4"
    gd = "  - name: gd_n0_m3\n    path: terrain.gd_n0_m3\n    min: 6.4e-5\n    max: 1.024e-3"
    study = _edit(scenarios_copy / "quick.yaml", {gd: seed}, scenarios_copy / "seeds.yaml")
    code, err = _validate(capsys, study)
    assert code == 2 and _located(err, study, "variables.1.path") and "a lhs design gives it fractional" in err, err
    assert _located(err, study, "test_points.count"), err
    grid = _edit(study, {"method: lhs\n  samples: 8": "method: grid", "max: 40.0": "max: 40.0\n    levels: 3",
                         "max: 4\n": "max: 4\n    levels: 3\n", "count: 3": "count: 0"}, scenarios_copy / "grid.yaml")
    code, err = _validate(capsys, grid)
    assert code == 2 and _located(err, grid, "variables.1.levels") and "fall on 2.5" in err, err
    whole = _edit(grid, {"max: 4\n    levels: 3": "max: 4\n    levels: 4"})
    assert _validate(capsys, whole)[0] == 0


@pytest.mark.parametrize("old, new, field, message", [
    ("  radius_m: 0.33 ", "  radius_m: 5.0 #", "road_wheels.radius_m",
     "road wheels 1 and 2 overlap: their axles are 0.78 m apart, less than a wheel's diameter 10 m"),
    ("  shoes: 98 ", "  shoes: 80 #", "track.shoes", "track of 80 shoes x 0.1335 m cannot be closed"),
    ("  z_m: -0.30 ", "  z_m: -0.9 #", "idler.z_m", "the vehicle would stand on it"),
    ("  belly_z_m: -0.58 ", "  belly_z_m: -1.2 #", "hull.belly_z_m", "below the ground"),
])
def test_a_vehicle_that_cannot_stand_is_refused_by_validate(scenarios_copy, capsys, monkeypatch, old, new, field,
                                                            message):
    """A 5 m road wheel passed validate; passability then raised a traceback and simulate failed."""
    _no_simulation(monkeypatch)
    vehicle = _edit(scenarios_copy / REFERENCE, {old: new})
    code, err = _validate(capsys, vehicle)
    assert code == 2 and _located(err, vehicle, field) and message in err, err
    code, err = _validate(capsys, scenarios_copy / "checks" / "flat_30kmh.yaml")
    assert code == 2 and field in err, err
    assert main(["passability", str(vehicle)]) == 2
    assert main(["simulate", str(scenarios_copy / "checks" / "flat_30kmh.yaml"), "--out",
                 str(scenarios_copy / "out"), "--quiet"]) == 2
    assert "Traceback" not in capsys.readouterr().err
