"""Explicit step limit estimate: h * omega for the stiffest elements per inertia.

RK44 needs h * omega < ~2.8 (4 force evaluations per step); velocity Verlet h * omega < 2 (one
evaluation per step, so about 2.9x more step per evaluation). Estimates are single-element
frequencies omega = sqrt(k_eff / m) with the coupling factor of the element's neighbours (a chain
element between two springs: 2 sqrt(k/m); a body between two bushings: sqrt(2 k / m)); regularised
friction acts like a damper mu F_N / v_reg, limited by h d / m (RK44: < 2.8, velocity Verlet: < 4).

Measured on the reference vehicle (231 bodies): RK44 h = 5e-4 s stable, 1e-3 s diverges within
10 ms through the swing-arm rocking mode; velocity Verlet 1/3000 s stable, 4e-4 s diverges through
the arm rocking and shoe pitch modes. With a thin-disc tilt inertia (m r^2 / 4) of the 40 kg
support rollers their tilt bushing was the top undamped frequency (3,727 rad/s, linearised model)
and made velocity Verlet diverge at 2.5e-4 s; the dual-wheel cylinder inertia (builder) removes it.
"""
from __future__ import annotations

import math

from study.config.vehicle import VehicleSpec
from study.vehicle.builder import _crank_inertia, _disc_inertia, _dual_width

#: h * omega_max below which the integrator is stable (undamped oscillator)
STABILITY_LIMIT = {"rk44": 2.8, "velocity_verlet": 2.0}


def step_limits(spec: VehicleSpec, h: float) -> dict[str, float]:
    """h * omega (or h * d / m) per element type [-], largest first."""
    t, b, c, s, rw = spec.track, spec.bushings, spec.contact, spec.suspension, spec.road_wheels
    arm_offset = 0.5 * rw.gap_m + rw.disc_width_m + 0.15
    ix_arm = _crank_inertia(s.arm_mass_kg, s.arm_length_m, arm_offset)[0]
    lateral = 0.5 * arm_offset
    # the two bushings (pivot, wheel bearing) sit at +-(L/2, offset/2) from the arm's centre: rocking
    # about the horizontal axis normal to that diagonal has the full lever
    diagonal = math.hypot(0.5 * s.arm_length_m, 0.5 * arm_offset)
    wheel_load = spec.total_mass_kg * 9.81 / (2 * rw.count)
    pads_per_shoe = 2 * t.pads_per_lane
    pads_under_wheel = 2 * pads_per_shoe  # a dual wheel stands on about two shoes
    ro = spec.support_rollers
    roller_tilt = _disc_inertia(ro.mass_kg, ro.radius_m, _dual_width(ro))[0]
    out = {
        "pin translation (chain, 2 sqrt(k/m))": 2 * math.sqrt(t.pin_stiffness_npm / t.mass_kg),
        "shoe pitch (pins at +-p/2)": 2 * math.sqrt(2 * t.pin_stiffness_npm * (0.5 * t.pitch_m) ** 2 / t.inertia_kgm2[1]),
        "shoe tilt bushing": math.sqrt(2 * t.pin_tilt_stiffness_nmprad / t.inertia_kgm2[0]),
        "arm roll (bearings at lateral lever)": math.sqrt(2 * (b.translational_stiffness_npm * lateral ** 2
                                                               + b.tilt_stiffness_nmprad) / ix_arm),
        "arm rocking (bearings at the diagonal lever)": math.sqrt(2 * (b.translational_stiffness_npm * diagonal ** 2
                                                                       + b.tilt_stiffness_nmprad) / ix_arm),
        "arm translation": math.sqrt(2 * b.translational_stiffness_npm / s.arm_mass_kg),
        "support roller tilt bushing": math.sqrt(b.tilt_stiffness_nmprad / roller_tilt),
        "pad contact, shoe between rim and ground": math.sqrt(
            pads_per_shoe * (c.ground_stiffness_npm + c.wheel_stiffness_npm) / t.mass_kg),
        "shoe on ground between pins": math.sqrt((4 * t.pin_stiffness_npm + pads_per_shoe * c.ground_stiffness_npm)
                                                 / t.mass_kg),
        "pin/tooth contact": math.sqrt(c.tooth_stiffness_npm / t.mass_kg),
        "bump stop": math.sqrt(s.bump_stop_stiffness_npm * s.bump_stop_lever_m ** 2
                               / (rw.mass_kg * s.arm_length_m ** 2 + s.arm_mass_kg * s.arm_length_m ** 2 / 3)),
    }
    limits = {k: h * v for k, v in out.items()}
    limits["friction regularisation (h mu F_N / (v_reg m))"] = (
        h * 0.9 * wheel_load / pads_under_wheel / (0.1 * t.mass_kg))
    limits["support roller tilt damping (h d / I)"] = h * b.tilt_damping_nmsprad / roller_tilt
    return dict(sorted(limits.items(), key=lambda kv: -kv[1]))
