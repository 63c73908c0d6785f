"""The channel table (study.shared.channels): one value per name, names that follow the vehicle, or a
clear error, never a shifted column."""
from types import SimpleNamespace

import numpy as np
import pytest

from study.shared.channels import ChannelTable, Sample


def sample(wheels_per_side: int) -> Sample:
    loads = np.arange(2 * wheels_per_side, dtype=float).reshape(2, wheels_per_side)  # (left, right) x front..rear
    probe = SimpleNamespace(seat_accelerations=lambda rot: [np.zeros(3), np.zeros(3)],
                            hull_acceleration=lambda: np.zeros(3),
                            wheel_loads=lambda: loads,
                            wheel_position=lambda body: np.zeros(3),
                            body_velocity=lambda body: np.zeros(3),
                            vehicle_velocity=lambda: np.array([4.5, 0.0, 0.0]))
    model = SimpleNamespace(sides=[SimpleNamespace(wheels=[None], idler=None)], wheel_local_m=np.zeros((1, 3)),
                            spec=SimpleNamespace(sprocket_pitch_radius_m=0.3))
    return Sample(0.0, np.zeros(3), np.zeros(3), np.eye(3), 0.0, 0.0, 5.0, (10.0, 10.0), (1.0, 2.0), 0.0, 0.0,
                  probe, model)


def test_one_value_per_channel():
    table = ChannelTable(6)
    row = table.read(sample(6))
    names = table.names
    assert len(row) == len(names)
    assert row[names.index("sprocket_torque_right_nm")] == 2.0
    assert row[names.index("track_slip")] == pytest.approx(1.0 - 5.0 / 3.0)
    assert row[names.index("speed_mps")] == 5.0 and row[names.index("vehicle_speed_mps")] == 4.5


@pytest.mark.parametrize("wheels", [5, 6, 7])
def test_wheel_load_channels_follow_the_vehicle_left_then_right_front_first(wheels):
    table = ChannelTable(wheels)
    loads = [n for n in table.names if n.startswith("load_wheel")]
    assert loads == ([f"load_wheel{i}_left_n" for i in range(1, wheels + 1)]
                     + [f"load_wheel{i}_right_n" for i in range(1, wheels + 1)])
    row = dict(zip(table.names, table.read(sample(wheels))))
    assert row["load_wheel1_left_n"] == 0.0 and row[f"load_wheel{wheels}_left_n"] == wheels - 1
    assert row["load_wheel1_right_n"] == wheels and row[f"load_wheel{wheels}_right_n"] == 2 * wheels - 1
    assert table.names[:4] == ["time_s", "x_m", "speed_mps", "vehicle_speed_mps"]
    assert table.names[-1] == "track_slip" and len(set(table.names)) == len(table.names)


def test_another_wheel_count_is_an_error_not_a_shifted_column():
    with pytest.raises(ValueError, match="10 values for 12 names"):
        ChannelTable(6).read(sample(5))


def test_every_recorded_seat_has_its_position_in_the_vehicle_file_and_keeps_its_column_names():
    from study.shared.channels import SEATS
    from study.config.vehicle import Seats

    assert all(f"{seat}_m" in Seats.model_fields for seat in SEATS)
    seat_columns = [c for c in ChannelTable(6).names if c.split("_")[0] in SEATS]
    assert seat_columns == ["driver_ax_mps2", "driver_ay_mps2", "driver_az_mps2",
                            "gunner_ax_mps2", "gunner_ay_mps2", "gunner_az_mps2"]
