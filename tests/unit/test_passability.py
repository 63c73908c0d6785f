"""Geometric passability formulas and the bisection that checks them by simulation."""
from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import pytest

from study.cli import main
from study.config.loader import load_vehicle
from study.answers.passability import (passability, static_method_m, vehicle_dimensions, verify_limit, wall_stage1_bound_m,
                               wall_stage1_m, wall_stage2_m)

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def reference():
    return load_vehicle(REPO / "scenarios/vehicles/reference.yaml")


def test_reference_vehicle_matches_the_papers_surviving_geometry(reference):
    d = vehicle_dimensions(reference)
    # the paper: static trench method 2.68 m, idler axle 0.74 m above the ground; the vehicle file
    # is built to these, so 5 mm (the loop closure moves the idler) is the tolerance
    assert static_method_m(d) == pytest.approx(2.68, abs=0.005)
    assert d.idler_axle_height_m == pytest.approx(0.74, abs=0.005)
    assert 40000 <= d.total_mass_kg <= 45000


def test_wall_formulas_by_hand(reference):
    d = replace(vehicle_dimensions(reference), idler_axle_height_m=0.74, idler_outer_radius_m=0.3,
                ground_friction=1.0, com_to_sprocket_m=2.7, com_height_m=1.0, sprocket_axle_height_m=0.6,
                sprocket_pitch_radius_m=0.3)
    assert wall_stage1_bound_m(d) == pytest.approx(0.74 + 0.3 * math.sqrt(0.5), rel=1e-12)
    a = math.radians(30)
    expected = (2.7 - (0.4 + 0.3) * math.tan(a)) * math.sin(a) + 0.3 * (1 - math.cos(a))
    assert wall_stage2_m(d) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("mu", [0.5, 0.9, 1.2])
def test_wall_stage1_is_where_the_rear_wheel_runs_out_of_traction(reference, mu):
    """At H1 the vehicle, lifted at the front edge and pivoting on its rearmost road wheel, is in
    force and moment equilibrium with that wheel's traction exactly mu times its load."""
    d = replace(vehicle_dimensions(reference), ground_friction=mu)
    height = wall_stage1_m(d)
    theta = math.asin((height - d.idler_axle_height_m) / d.idler_outer_radius_m)
    weight = 1.0
    # the edge's push per unit normal force: backwards and up (the track slides down the edge)
    fx, fz = -math.cos(theta) - mu * math.sin(theta), mu * math.cos(theta) - math.sin(theta)
    arm = d.com_to_rear_wheel_m + d.com_to_idler_m + d.idler_outer_radius_m * math.cos(theta)
    normal = weight * d.com_to_rear_wheel_m / (arm * fz - height * fx)   # moments about the rear wheel's contact
    traction, load = -normal * fx, weight - normal * fz                  # forces on the rear wheel
    assert load > 0 and traction == pytest.approx(mu * load, rel=1e-9)
    assert d.idler_axle_height_m - d.idler_outer_radius_m < height < wall_stage1_bound_m(d)


def test_wall_stage1_reaches_its_bound_when_no_moment_is_needed(reference):
    d = replace(vehicle_dimensions(reference), com_to_rear_wheel_m=0.0)
    assert wall_stage1_m(d) == pytest.approx(wall_stage1_bound_m(d), rel=1e-12)


def test_more_friction_climbs_higher(reference):
    assert (passability(reference, ground_friction=1.0)["wall"]["stage1_m"]
            > passability(reference, ground_friction=0.5)["wall"]["stage1_m"])


@pytest.mark.parametrize("limit", [2.52, 2.68, 2.7249])
def test_bisection_brackets_the_limit_within_tolerance(limit):
    result = verify_limit(lambda w: w <= limit, 2.4, 3.0, tolerance_m=0.05, log=lambda m: None)
    assert result["status"] == "bracketed"
    assert result["passed_m"] <= limit < result["failed_m"]
    assert result["failed_m"] - result["passed_m"] <= 0.05
    assert len(result["runs"]) <= 2 + math.ceil(math.log2(0.6 / 0.05))


def test_bisection_reports_a_wrong_bracket():
    assert verify_limit(lambda w: False, 2.4, 3.0, log=lambda m: None)["status"] == "lower bracket does not pass"
    passing = verify_limit(lambda w: True, 2.4, 3.0, log=lambda m: None)
    assert passing["status"] == "upper bracket passes" and passing["passed_m"] == pytest.approx(4.2)
    assert [size for size, _ in passing["runs"]] == [2.4, 3.0, 3.6, 4.2]  # two expansions, then it stops


def test_a_passing_upper_bracket_is_moved_up():
    result = verify_limit(lambda w: w <= 3.3, 2.4, 3.0, tolerance_m=0.05, log=lambda m: None)
    assert result["status"] == "bracketed"
    assert result["passed_m"] <= 3.3 < result["failed_m"] and result["failed_m"] - result["passed_m"] <= 0.05
    assert [size for size, _ in result["runs"]][:3] == [2.4, 3.0, 3.6]


def test_command_json(capsys):
    assert main(["passability", str(REPO / "scenarios/vehicles/reference.yaml"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"vehicle", "trench", "wall", "formulas"}
    assert out["trench"]["simulated_limit_m"] is None


def test_command_bad_input(tmp_path, capsys):
    assert main(["passability", str(tmp_path / "none.yaml")]) == 2
    assert "file not found" in capsys.readouterr().err
    assert main(["passability", str(REPO / "scenarios/vehicles/reference.yaml"), "--friction", "-1"]) == 2
