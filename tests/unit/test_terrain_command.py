"""``run-study terrain SCENARIO --out DIR``: the files it writes and its input errors."""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pytest

from study.commands import terrain as terrain_command
from study.shared.errors import InputError

REFERENCE_VEHICLE = Path(__file__).resolve().parents[2] / "scenarios" / "vehicles" / "reference.yaml"


def _scenario(tmp_path: Path, terrain_block: str) -> Path:
    path = tmp_path / "run.yaml"
    path.write_text(f"kind: run\nvehicle: {REFERENCE_VEHICLE}\nspeed_kmh: 6.0\ndistance_m: 20.0\n"
                    f"terrain:\n{terrain_block}")
    return path


def _run(*argv: str) -> int:
    parser = argparse.ArgumentParser()
    terrain_command.add_arguments(parser)
    return terrain_command.run(parser.parse_args(list(argv)))


def test_writes_profile_nodes_triangles_and_figure(tmp_path):
    scenario = _scenario(tmp_path, "  type: wall\n  height_m: 0.9\n  position_m: 12.0\n  length_m: 40.0\n")
    out = tmp_path / "out"
    assert _run(str(scenario), "--out", str(out)) == 0
    assert (out / "profile.csv").read_text().splitlines()[0] == "x_m,z_left_m,z_right_m"
    profile = np.loadtxt(out / "profile.csv", delimiter=",", skiprows=1)
    assert profile[0, 0] == 0.0 and profile[-1, 0] == pytest.approx(40.0)
    assert profile[:, 1].max() == pytest.approx(0.9)
    assert (out / "nodes.csv").read_text().startswith("id,x_m,y_m,z_m\n")
    assert (out / "triangles.csv").read_text().startswith("id,n1,n2,n3,nx,ny,nz,friction\n")
    assert (out / "profile.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_default_step_is_half_the_shoe_pitch(tmp_path):
    scenario = _scenario(tmp_path, "  type: flat\n  length_m: 40.0\n")
    _run(str(scenario), "--out", str(tmp_path / "out"))
    x = np.loadtxt(tmp_path / "out" / "profile.csv", delimiter=",", skiprows=1)[:, 0]
    pitch = 0.1335                                           # scenarios/vehicles/reference.yaml
    assert np.diff(x).max() <= pitch / 2 + 1e-12


def test_bad_terrain_is_an_input_error_at_its_line(tmp_path):
    scenario = _scenario(tmp_path, "  type: trench\n  width_m: -2.0\n")
    with pytest.raises(InputError) as caught:
        _run(str(scenario), "--out", str(tmp_path / "out"))
    problem = caught.value.problems[0]
    assert problem.line == 7 and problem.field == "terrain.width_m" and "greater than 0" in problem.message


def test_a_step_too_coarse_for_the_road_is_an_input_error(tmp_path):
    scenario = _scenario(tmp_path, "  type: iso8608\n  road_class: C\n  length_m: 100.0\n")
    with pytest.raises(InputError, match="too coarse"):
        _run(str(scenario), "--out", str(tmp_path / "out"), "--max-dx-m", "0.3")
