"""The obstacle-run end rules (study.run.end_rules): completed only when the whole track is past the
obstacle and moving; bounced/rolled back and the time limit end a run not_passed with the place."""
import numpy as np
import pytest

from study.run.end_rules import ObstacleWatch, obstacle_end_x_m, rear_of_track_x_m, time_limit_s
from study.terrain.obstacles import ObstacleInfo

PITCH = 0.1335
WALL = ObstacleInfo("wall", 7.0, 7.0, {"height_m": 0.6, "edge_radius_m": 0.0})
TRENCH = ObstacleInfo("trench", 7.0, 9.5, {"width_m": 2.5, "depth_m": 2.0, "edge_radius_m": 0.1})


def track(rear_x: float, length: float = 6.0) -> np.ndarray:
    """A straight bottom run of shoes whose rear end is at ``rear_x`` (shoe centres half a pitch in)."""
    x = rear_x + 0.5 * PITCH + np.arange(0.0, length, PITCH)
    return np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])


def watch(obstacle=WALL, nominal=2.0) -> ObstacleWatch:
    return ObstacleWatch(obstacle, nominal, target_mps=8.0, moving_fraction=0.2, rollback_limit_m=1.0,
                         pitch_m=PITCH, stuck_time_s=2.0)


def test_geometry_helpers():
    assert rear_of_track_x_m(track(3.0), PITCH) == pytest.approx(3.0)
    assert obstacle_end_x_m(WALL) == 7.0
    assert obstacle_end_x_m(TRENCH) == pytest.approx(9.6)  # the far edge's rounding lies on the ground beyond
    assert time_limit_s(2.0, 2.0) == 6.0


def test_crossed_and_moving_completes_at_the_nominal_time_not_before():
    w = watch()
    assert w.update(1.0, 8.0, 8.0, 8.0, track(7.2), 13.0) is None  # crossed early: drive on to the nominal time
    assert w.crossed and w.t_crossed_s == 1.0
    end = w.update(2.0, 16.0, 16.0, 8.0, track(15.0), 21.0)
    assert end.outcome == "completed" and end.reason == ""
    assert w.summary()["crossed"] and w.summary()["past_obstacle_m"] == pytest.approx(8.0)


def test_clock_alone_never_completes_a_run_short_of_the_obstacle():
    w = watch()
    for t in np.arange(0.0, 5.99, 0.5):  # creeping forward, never across (speed above the stuck rule)
        assert w.update(t, 2.0 + 0.1 * t, 2.0 + 0.1 * t, 3.0, track(1.0 + 0.1 * t), 6.9) is None
    end = w.update(6.0, 2.6, 2.6, 3.0, track(1.6), 6.9)
    assert end.outcome == "not_passed"
    assert "time limit 6.00 s" in end.reason and "not across" in end.reason
    assert "front of the track 0.10 m before the wall" in end.reason
    assert w.expired().outcome == "not_passed" and not w.summary()["crossed"]


def test_crossed_but_stopped_at_nominal_time_goes_on():
    w = watch()
    w.update(1.5, 12.0, 12.0, 8.0, track(7.5), 13.5)
    assert w.update(2.0, 12.1, 12.1, 0.5, track(7.6), 13.6) is None  # crossed, but below the moving speed
    assert w.update(2.5, 12.5, 12.5, 2.0, track(8.0), 14.0).outcome == "completed"


def test_bounce_back_from_a_wall_is_not_passed_with_the_place():
    w = watch()
    w.update(0.4, 3.7, 3.7, 7.8, track(-0.4), 7.0)
    w.update(0.5, 3.5, 3.5, -6.0, track(-0.6), 6.8)
    end = w.update(0.6, 2.6, 2.6, -3.0, track(-1.5), 5.9)
    assert end.outcome == "not_passed"
    assert end.reason.startswith("bounced back 1.10 m from the farthest point reached (x = 3.70 m)")
    assert "reversing at up to 6.00 m/s" in end.reason and "before the wall (x = 7.00 m)" in end.reason


def test_slow_roll_back_is_named_as_such():
    w = watch()
    w.update(1.0, 5.0, 5.0, 1.0, track(1.0), 7.0)
    end = None
    for i, x in enumerate(np.linspace(4.9, 3.9, 11)):
        end = w.update(1.1 + 0.1 * i, x, x, -0.3, track(x - 4.0), x + 2.0) or end
    assert end is not None and end.reason.startswith("rolled back")


def test_a_run_that_moves_back_less_than_the_limit_goes_on():
    w = watch()
    w.update(0.4, 3.7, 3.7, 7.8, track(-0.4), 7.0)
    assert w.update(0.6, 2.8, 2.8, -2.0, track(-1.3), 6.1) is None  # 0.9 m back: still attacking
    assert w.update(0.8, 3.6, 3.6, 3.0, track(-0.5), 6.9) is None
