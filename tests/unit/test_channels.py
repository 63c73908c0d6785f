"""The channel table (study.shared.channels): one value per name, or a clear error, never a shifted column."""
from types import SimpleNamespace

import numpy as np
import pytest

from study.shared.channels import CHANNELS, Sample, read


def sample(wheels_per_side: int) -> Sample:
    probe = SimpleNamespace(seat_accelerations=lambda rot: [np.zeros(3), np.zeros(3)],
                            hull_acceleration=lambda: np.zeros(3),
                            wheel_loads=lambda: np.ones((2, wheels_per_side)),
                            wheel_position=lambda body: np.zeros(3),
                            vehicle_velocity=lambda: np.array([4.5, 0.0, 0.0]))
    model = SimpleNamespace(sides=[SimpleNamespace(wheels=[None])], wheel_local_m=np.zeros((1, 3)),
                            spec=SimpleNamespace(sprocket_pitch_radius_m=0.3))
    return Sample(0.0, np.zeros(3), np.zeros(3), np.eye(3), 0.0, 0.0, 5.0, (10.0, 10.0), (1.0, 2.0), 0.0, 0.0,
                  probe, model)


def test_one_value_per_channel():
    row = read(sample(6))
    assert len(row) == len(CHANNELS)
    assert row[CHANNELS.index("sprocket_torque_right_nm")] == 2.0
    assert row[CHANNELS.index("track_slip")] == pytest.approx(1.0 - 5.0 / 3.0)
    assert row[CHANNELS.index("speed_mps")] == 5.0 and row[CHANNELS.index("vehicle_speed_mps")] == 4.5


def test_another_wheel_count_is_an_error_not_a_shifted_column():
    with pytest.raises(ValueError, match="10 values for 12 names"):
        read(sample(5))


def test_every_recorded_seat_has_its_position_in_the_vehicle_file_and_keeps_its_column_names():
    from study.shared.channels import CHANNELS, SEATS
    from study.config.vehicle import Seats

    assert all(f"{seat}_m" in Seats.model_fields for seat in SEATS)
    seat_columns = [c for c in CHANNELS if c.split("_")[0] in SEATS]
    assert seat_columns == ["driver_ax_mps2", "driver_ay_mps2", "driver_az_mps2",
                            "gunner_ax_mps2", "gunner_ay_mps2", "gunner_az_mps2"]
