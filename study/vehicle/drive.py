"""Sprocket torque controller (no Exudyn): PI on hull forward speed, yaw hold, power and torque limits."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from study.config.vehicle import Drive


@dataclass
class SpeedController:
    """Computes the left and right sprocket torques [N m] from the hull state.

    Total tractive force F = Kp (v* - v) + Ki integral(v* - v) dt (anti-windup: the integral stops
    while the output saturates), turned into a total sprocket torque F r_p and split equally, plus a
    left/right difference -Kpsi (psi + Ky y) - Kr r that holds the start line (psi heading from the
    initial one [rad], y lateral drift [m], r yaw rate [rad/s]; positive yaw is a turn to the left,
    corrected by more torque on the left). Limits: each sprocket
    |T| <= ``max_sprocket_torque_nm``; the driving power sum T_i omega_i <= ``engine_power_w``
    (braking is not power limited). Steering has priority, as in a tracked vehicle's steering
    drive: at the power limit the common torque is lowered and the left/right difference kept, so
    a power-limited vehicle loses speed, not its line (scaling both torques instead let the yaw
    correction vanish at the limit: 6 of the 55 road-study runs above 45 km/h drifted 1.1-1.2 m
    sideways and drove off the pavement). The result passes a first-order filter of
    ``torque_filter_s``.
    """

    drive: Drive
    pitch_radius_m: float
    target_mps: float = 0.0
    integral: float = 0.0
    torques: list = field(default_factory=lambda: [0.0, 0.0])
    last_t: float | None = None

    def update(self, t: float, speed_mps: float, yaw_rad: float, yaw_rate_rps: float,
               sprocket_omega_rps: tuple[float, float], lateral_m: float = 0.0) -> tuple[float, float]:
        """Advance to time ``t`` [s]; returns the (left, right) torques [N m] to apply.

        ``yaw_rad`` heading from the initial heading, ``lateral_m`` drift to the left of the start line."""
        d = self.drive
        dt = 0.0 if self.last_t is None else max(t - self.last_t, 0.0)
        self.last_t = t
        err = self.target_mps - speed_mps
        force = d.speed_gain_nspm * err + d.speed_integral_gain_npm * self.integral
        total = force * self.pitch_radius_m
        yaw_error = yaw_rad + d.lane_gain_radpm * lateral_m
        diff = -(d.yaw_gain_nmprad * yaw_error + d.yaw_rate_gain_nmsprad * yaw_rate_rps)
        want = [0.5 * total - 0.5 * diff, 0.5 * total + 0.5 * diff]
        limited = self._limit(0.5 * total, diff, sprocket_omega_rps)
        saturated = any(abs(a - b) > 1e-9 * (1.0 + abs(b)) for a, b in zip(limited, want))
        if not saturated or err * self.integral < 0:
            self.integral += err * dt
        a = 1.0 - math.exp(-dt / d.torque_filter_s) if dt > 0 else 1.0
        self.torques = [tq + a * (lim - tq) for tq, lim in zip(self.torques, limited)]
        return self.torques[0], self.torques[1]

    def _limit(self, common_nm: float, diff_nm: float, omegas) -> list[float]:
        """(left, right) = common -+ diff / 2 within the torque limit of each sprocket and, lowering
        only the common part, within the engine power [N m]."""
        d = self.drive

        def torques(c: float) -> list[float]:
            return [max(-d.max_sprocket_torque_nm, min(d.max_sprocket_torque_nm, c + s * 0.5 * diff_nm))
                    for s in (-1.0, 1.0)]

        def power(c: float) -> float:
            return sum(max(tq * om, 0.0) for tq, om in zip(torques(c), omegas))

        if power(common_nm) <= d.engine_power_w:
            return torques(common_nm)
        wl, wr = omegas
        if wl > 0.0 and wr > 0.0:  # usual case, both sides driving within their torque limit: power linear in c
            c = (d.engine_power_w - 0.5 * diff_nm * (wr - wl)) / (wl + wr)
            t = torques(c)
            if all(0.0 < tq < d.max_sprocket_torque_nm for tq in t):
                return t
        # power(c) is continuous and non-decreasing in c (sprockets turning forward): bisect for the
        # common torque that uses exactly the engine power; at c = lo one side brakes, no driving power
        lo, hi = -d.max_sprocket_torque_nm - 0.5 * abs(diff_nm), common_nm
        if power(lo) > d.engine_power_w:
            return torques(lo)
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if power(mid) <= d.engine_power_w else (lo, mid)
        return torques(lo)
