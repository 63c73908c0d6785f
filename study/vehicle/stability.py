"""Explicit step limit estimate: h * omega for the stiffest elements per inertia (RK44 needs < ~2.8).

Estimates are single-element frequencies omega = sqrt(k_eff / m) with the coupling factor of the
element's neighbours (a chain element between two springs: 2 sqrt(k/m); a body between two
bushings: sqrt(2 k / m)); regularised friction acts like a damper mu F_N / v_reg, limited by
h d / m. Measured: h = 5e-4 s is stable; h = 1e-3 s diverges within 10 ms through the swing-arm
roll mode (arm between hull pivot and wheel bearing) and the shoe pitch mode, the two largest here.
"""
from __future__ import annotations

import math

from study.config.vehicle import VehicleSpec
from study.vehicle.builder import _crank_inertia


def step_limits(spec: VehicleSpec, h: float) -> dict[str, float]:
    """h * omega (or h * d / m) per element type [-], largest first."""
    t, b, c, s, rw = spec.track, spec.bushings, spec.contact, spec.suspension, spec.road_wheels
    arm_offset = 0.5 * rw.gap_m + rw.disc_width_m + 0.15
    ix_arm = _crank_inertia(s.arm_mass_kg, s.arm_length_m, arm_offset)[0]
    lever = 0.5 * arm_offset
    wheel_load = spec.total_mass_kg * 9.81 / (2 * rw.count)
    pads_loaded = 4 * t.pads_per_lane
    out = {
        "pin translation (chain, 2 sqrt(k/m))": 2 * math.sqrt(t.pin_stiffness_npm / t.mass_kg),
        "shoe pitch (pins at +-p/2)": 2 * math.sqrt(2 * t.pin_stiffness_npm * (0.5 * t.pitch_m) ** 2 / t.inertia_kgm2[1]),
        "shoe tilt bushing": math.sqrt(2 * t.pin_tilt_stiffness_nmprad / t.inertia_kgm2[0]),
        "arm roll (bearings at lateral lever)": math.sqrt(2 * (b.translational_stiffness_npm * lever ** 2
                                                               + b.tilt_stiffness_nmprad) / ix_arm),
        "arm translation": math.sqrt(2 * b.translational_stiffness_npm / s.arm_mass_kg),
        "pad/ground contact": math.sqrt(pads_loaded * c.ground_stiffness_npm / t.mass_kg),
        "pin/tooth contact": math.sqrt(c.tooth_stiffness_npm / t.mass_kg),
        "bump stop": math.sqrt(s.bump_stop_stiffness_npm * s.bump_stop_lever_m ** 2
                               / (rw.mass_kg * s.arm_length_m ** 2 + s.arm_mass_kg * s.arm_length_m ** 2 / 3)),
    }
    limits = {k: h * v for k, v in out.items()}
    limits["friction regularisation (h mu F_N / (v_reg m))"] = (
        h * 0.9 * wheel_load / pads_loaded / (0.1 * t.mass_kg))
    return dict(sorted(limits.items(), key=lambda kv: -kv[1]))
