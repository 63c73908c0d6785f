"""Where a stopped crossing is held: the geometric diagnosis appended to a not_passed reason."""
from pathlib import Path

import numpy as np
import pytest

from study.run.crossing import far_wall_strike, far_wall_track_depth, hull_outline_xz, stop_diagnosis
from study.terrain.obstacles import ObstacleInfo, VerticalFace

PAD_R = 0.03
OUTLINE = np.array([[-3.2, -0.58], [2.1, -0.58], [3.2, 0.25]])   # hull frame: belly 0.58 m below the CoM
LEVEL = np.eye(3)

TRENCH = ObstacleInfo("trench", 7.0, 9.8, {"width_m": 2.8, "depth_m": 2.0})
TRENCH_FACES = (VerticalFace(7.0, -2.0, 0.0, +1), VerticalFace(9.8, -2.0, 0.0, -1))
WALL = ObstacleInfo("wall", 7.0, 7.0, {"height_m": 1.0})
WALL_FACES = (VerticalFace(7.0, 0.0, 1.0, -1),)


def _run(x_from, x_to, z=PAD_R, n=40):
    """One straight run of shoes from x_from to x_to, pin line at height z (pads on z - PAD_R)."""
    x = np.linspace(x_from, x_to, n)
    return np.column_stack([x, np.zeros(n), np.full(n, z)])


def test_level_vehicle_on_flat_ground_before_the_trench_is_not_held():
    shoes = _run(-2.5, 2.5)
    hull = np.array([0.0, 0.0, 1.0])
    assert stop_diagnosis(TRENCH_FACES, TRENCH, shoes, PAD_R, hull, LEVEL, OUTLINE) == ""


def test_front_down_in_the_trench_names_the_front_the_depth_and_the_far_wall():
    # CoM at the near edge, the front 2.5 m of the run sloping 0.4 m down into the trench
    rear, front = _run(4.5, 7.0), _run(7.0, 9.5)
    front[:, 2] -= np.linspace(0.0, 0.4, len(front))
    text = stop_diagnosis(TRENCH_FACES, TRENCH, np.vstack([rear, front]), PAD_R, np.array([7.0, 0.0, 1.0]),
                          LEVEL, OUTLINE)
    assert "front of the track 0.40 m down in the trench against its far wall (x = 9.80 m)" in text
    assert "rear" not in text


def test_rear_down_in_the_trench_is_the_rear():
    rear, front = _run(8.6, 9.8), _run(9.8, 13.6)
    rear[:, 2] -= np.linspace(0.3, 0.0, len(rear))
    text = stop_diagnosis(TRENCH_FACES, TRENCH, np.vstack([rear, front]), PAD_R, np.array([11.5, 0.0, 1.0]),
                          LEVEL, OUTLINE)
    assert text.startswith("rear of the track 0.30 m down in the trench")
    assert "front" not in text


def test_hull_belly_resting_on_the_near_edge():
    # the belly (0.58 m below the CoM) 0.01 m above the edge, tracks hanging 0.3 m into the trench
    shoes = _run(5.0, 9.0, z=-0.3)
    text = stop_diagnosis(TRENCH_FACES, TRENCH, shoes, PAD_R, np.array([7.5, 0.0, 0.59]), LEVEL, OUTLINE)
    assert "hull belly on the near edge (x = 7.00 m)" in text


def test_track_front_at_the_wall_face_with_the_height_it_climbed():
    # front of the run pressed against the face and risen 0.6 m on it; hull level, nose well above
    run = _run(3.0, 6.9)
    up = np.column_stack([np.full(10, 6.9), np.zeros(10), np.linspace(0.05, 0.6, 10)])
    text = stop_diagnosis(WALL_FACES, WALL, np.vstack([run, up]), PAD_R, np.array([4.0, 0.0, 1.6]), LEVEL, OUTLINE)
    assert text == "track front at the wall face (x = 7.00 m), climbed 0.60 of its 1.00 m"


def test_hull_nose_against_the_wall_face_below_its_edge():
    # level hull, CoM 3.0 m before the face and 0.75 m up: the glacis at the face (local x 3.0 m) is
    # 0.099 m above the CoM, 0.849 m above the ground, 0.15 m below the 1.0 m edge
    hull = np.array([4.0, 0.0, 0.75])
    glacis_z = -0.58 + (3.0 - 2.1) / (3.2 - 2.1) * (0.25 + 0.58)
    text = stop_diagnosis(WALL_FACES, WALL, _run(1.0, 6.9), PAD_R, hull, LEVEL, OUTLINE)
    assert f"hull nose against the face {1.0 - (0.75 + glacis_z):.2f} m below the wall edge (x = 7.00 m)" in text


def test_pitched_hull_is_rotated_before_it_is_compared():
    # CoM 0.75 m up, 1 m past the near edge: level, the belly is 0.17 m above the edge; pitched nose up
    # 10 deg, the belly point above the edge (1.117 m behind the CoM) is 0.194 m lower: 0.015 m below it
    a = np.radians(10.0)
    nose_up = np.array([[np.cos(a), 0, -np.sin(a)], [0, 1, 0], [np.sin(a), 0, np.cos(a)]])
    shoes = _run(5.0, 9.0, z=-0.5)
    hull = np.array([8.0, 0.0, 0.75])
    assert "hull belly" not in stop_diagnosis(TRENCH_FACES, TRENCH, shoes, PAD_R, hull, LEVEL, OUTLINE)
    assert "hull belly on the near edge" in stop_diagnosis(TRENCH_FACES, TRENCH, shoes, PAD_R, hull, nose_up, OUTLINE)


def test_a_nose_below_the_far_edge_is_a_strike_with_its_depth():
    # pitched 20 deg nose down, CoM 0.4 m above the rim, 2.9 m before the far wall: the outline's
    # glacis reaches over the face; its height there is computed by hand from the rotation
    a = np.radians(20.0)
    nose_down = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    hull = np.array([9.8 - 2.9, 0.0, 0.4])
    strike = far_wall_strike(TRENCH_FACES, hull, nose_down, OUTLINE)
    assert strike is not None and strike[0] is TRENCH_FACES[1] and strike[2] == "front"
    wx = hull[0] + OUTLINE[:, 0] * np.cos(a) + OUTLINE[:, 1] * np.sin(a)
    wz = hull[2] - OUTLINE[:, 0] * np.sin(a) + OUTLINE[:, 1] * np.cos(a)
    assert strike[1] == pytest.approx(0.0 - np.interp(9.8, wx, wz), abs=1e-12)
    assert strike[1] > 0.5


def test_a_tail_below_the_far_edge_is_a_rear_strike():
    # level hull 0.5 m low, CoM 2 m past the far wall: the belly's rear end (3.2 m behind) is over the trench
    strike = far_wall_strike(TRENCH_FACES, np.array([9.8 + 2.0, 0.0, 0.5]), LEVEL, OUTLINE)
    assert strike is not None and strike[2] == "rear"
    assert strike[1] == pytest.approx(0.0 - (0.5 - 0.58))


def test_a_level_hull_over_the_far_edge_and_a_wall_face_are_no_strikes():
    assert far_wall_strike(TRENCH_FACES, np.array([9.0, 0.0, 1.0]), LEVEL, OUTLINE) is None
    # pressed against a wall's face: the stuck check's business, not a trench strike
    assert far_wall_strike(WALL_FACES, np.array([4.0, 0.0, 0.75]), LEVEL, OUTLINE) is None


def test_the_outline_follows_the_lowest_points_of_the_model_s_hull_spheres():
    from study.config.loader import load_vehicle
    from study.vehicle.geometry import hull_contact_spheres

    hull = load_vehicle(Path(__file__).resolve().parents[2] / "scenarios" / "vehicles" / "reference.yaml").hull
    centres, r = hull_contact_spheres(hull), hull.contact_sphere_radius_m
    outline = hull_outline_xz(hull)
    assert np.all(np.diff(outline[:, 0]) > 0)
    # every sphere's bottom lies on the outline (the same section at every lateral position)
    np.testing.assert_allclose(np.interp(centres[:, 0], *outline.T), centres[:, 2] - r, atol=1e-12)
    # the ends: belly rear at the hull's rear plus a radius, nose top at the front minus a radius
    assert outline[0].tolist() == pytest.approx([-0.5 * hull.length_m + r, hull.belly_z_m])
    assert outline[-1].tolist() == pytest.approx([0.5 * hull.length_m - r, hull.nose_top_z_m - r])
    assert hull.glacis_bottom_x_m in outline[:, 0]


def test_track_depth_on_the_far_wall_is_the_lowest_pin_line_at_the_face():
    # a straight run spanning the trench at rim level touches no face; a front bent 0.3 m down
    # against the far face (pin line 0.1 m before it) presses on it 0.3 m below the edge
    spanning = _run(6.0, 11.0)
    assert far_wall_track_depth(TRENCH_FACES, spanning, PAD_R) == 0.0
    bent = np.vstack([_run(6.0, 9.6), [[9.7, 0.0, -0.3], [9.7, 0.0, -0.1]]])
    assert far_wall_track_depth(TRENCH_FACES, bent, PAD_R) == pytest.approx(0.3)
    # the same shoes 0.3 m before the face are in the trench, not on its wall
    assert far_wall_track_depth(TRENCH_FACES, bent - [0.3, 0.0, 0.0], PAD_R) == 0.0
    # a wall's face is no trench wall
    assert far_wall_track_depth(WALL_FACES, bent - [2.7, 0.0, 0.0], PAD_R) == 0.0
