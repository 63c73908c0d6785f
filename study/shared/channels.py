"""The signals a run records: one table of channel names and the reader that gives their values.

Conventions: ``x_m`` hull CoM distance driven since the start of driving; ``speed_mps`` hull CoM
velocity along the hull x axis; ``vehicle_speed_mps`` the whole vehicle's centre-of-mass velocity
(every body's momentum over the total mass) along the hull x axis; seat and CoM accelerations are
kinematic (gravity excluded), seats in the hull frame, ``hull_az_mps2`` world vertical; ``hull_vz_mps`` and
``idler_vz_left_mps`` the world vertical velocities of the hull CoM and of the left idler's axle; ``pitch_rad`` positive nose down, ``roll_rad``
positive right side down (ISO 8855); ``travel_wheel1_m`` height of the left front road-wheel axle in
the hull frame minus its design static value (positive: wheel towards the hull); ``load_wheel<i>_<side>_n``
the vertical load the wheel carries from the track below its axle (upward positive; a slack top run
lying on the wheel is left out: :meth:`study.vehicle.probe.Probe.wheel_loads`); ``sprocket_torque_*``
applied drive torque (positive drives forward); ``hull_lateral_m`` CoM drift to the left of the start
line; ``track_slip`` = 1 - v / (omega_s r_p), omega_s the sprocket speed relative to the hull (0 below
0.1 m/s chain speed).

Adding a channel: one row in :data:`READERS` (its names and a function of the :class:`Sample`); a
name with ``{wheel}`` is one channel per road wheel of a side (1 = front), so the names follow the
vehicle (:class:`ChannelTable`). Adding a seat: its ``<seat>_m`` field in
:class:`study.config.vehicle.Seats` (and the vehicle files) and its name in :data:`SEATS`; the
probe, the channels and the ``metrics`` and ``compare`` commands follow.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SIDES = ("left", "right")
#: stands for the road wheel's number (1 = front) in a channel name of :data:`READERS`
WHEEL = "{wheel}"
#: the seats whose accelerations are recorded, each a ``<seat>_m`` position in the vehicle file's
#: ``seats:`` block (study.config.vehicle.Seats) and channels ``<seat>_ax/ay/az_mps2``
SEATS = ("driver", "gunner")
AXES = ("ax", "ay", "az")


@dataclass
class Sample:
    """The state one sample reads: driving time ``t_s`` [s], hull CoM ``pos``/``vel`` (3,) and ``rot``
    (3, 3), ``roll``/``pitch`` [rad], forward ``speed`` [m/s], sprocket speeds ``omegas`` (2,) [rad/s],
    applied ``torques`` (2,) [N m], the start of driving ``x0``/``y0`` [m], the ``probe`` and ``model``."""

    t_s: float
    pos: np.ndarray
    vel: np.ndarray
    rot: np.ndarray
    roll: float
    pitch: float
    speed: float
    omegas: tuple[float, float]
    torques: tuple[float, float]
    x0: float
    y0: float
    probe: object
    model: object


def _travel(s: Sample) -> list[float]:
    w1 = s.probe.wheel_position(s.model.sides[0].wheels[0])
    return [float((s.rot.T @ (w1 - s.pos))[2] - s.model.wheel_local_m[0, 2])]


def _slip(s: Sample) -> list[float]:
    chain = 0.5 * (s.omegas[0] + s.omegas[1]) * s.model.spec.sprocket_pitch_radius_m
    return [1.0 - s.speed / chain if abs(chain) > 0.1 else 0.0]


#: (channel names, reader giving their values) in recording order
READERS = (
    (("time_s",), lambda s: [s.t_s]),
    (("x_m",), lambda s: [s.pos[0] - s.x0]),
    (("speed_mps",), lambda s: [s.speed]),
    (("vehicle_speed_mps",), lambda s: [float(s.probe.vehicle_velocity() @ s.rot[:, 0])]),
    (tuple(f"{seat}_{axis}_mps2" for seat in SEATS for axis in AXES),
     lambda s: [v for seat in s.probe.seat_accelerations(s.rot) for v in seat]),
    (("hull_az_mps2",), lambda s: [s.probe.hull_acceleration()[2]]),
    (("hull_vz_mps",), lambda s: [s.vel[2]]),
    (("idler_vz_left_mps",), lambda s: [s.probe.body_velocity(s.model.sides[0].idler)[2]]),
    (("pitch_rad",), lambda s: [s.pitch]),
    (("roll_rad",), lambda s: [s.roll]),
    (("travel_wheel1_m",), _travel),
    (tuple(f"load_wheel{WHEEL}_{side}_n" for side in SIDES),
     lambda s: list(np.asarray(s.probe.wheel_loads()).reshape(-1))),
    (("sprocket_torque_left_nm", "sprocket_torque_right_nm"), lambda s: list(s.torques)),
    (("hull_lateral_m",), lambda s: [s.pos[1] - s.y0]),
    (("track_slip",), _slip),
)


class ChannelTable:
    """The channels of a vehicle with ``wheels_per_side`` road wheels a side: ``names`` in column order
    (:data:`READERS` with every ``{wheel}`` name once per wheel, front first) and one row per sample."""

    def __init__(self, wheels_per_side: int):
        self.wheels_per_side = int(wheels_per_side)
        self.rows = [(_expand(names, self.wheels_per_side), reader) for names, reader in READERS]
        self.names = [name for names, _ in self.rows for name in names]

    def read(self, sample: Sample) -> list[float]:
        """One row of values, in :attr:`names` order. Raises ValueError when a reader gives another number
        of values than its names (wheel loads of a vehicle with other than ``wheels_per_side`` road wheels a
        side), so that no column is ever shifted into another's name."""
        row = []
        for names, reader in self.rows:
            values = list(reader(sample))
            if len(values) != len(names):
                raise ValueError(f"channels {names[0]}..{names[-1]}: {len(values)} values for {len(names)} names "
                                 f"(a table for {self.wheels_per_side} road wheels a side)")
            row += values
        return row


def _expand(names: tuple[str, ...], wheels_per_side: int) -> tuple[str, ...]:
    """``names`` with each ``{wheel}`` name repeated for wheels 1..``wheels_per_side`` (in the order of
    ``names``, the wheels innermost: left 1..n, then right 1..n)."""
    out: list[str] = []
    for name in names:
        out += [name.replace(WHEEL, str(i)) for i in range(1, wheels_per_side + 1)] if WHEEL in name else [name]
    return tuple(out)
