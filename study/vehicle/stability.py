"""Explicit step limit estimate: h * omega for the stiffest elements per inertia.

RK44 needs h * omega < ~2.8 (4 force evaluations per step); velocity Verlet h * omega < 2 in theory
(one evaluation per step), but on this model it diverged at h omega_max = 1.83 of the linearised
model (below). Estimates are single-element
frequencies omega = sqrt(k_eff / m) with the coupling factor of the element's neighbours (a chain
element between two springs: 2 sqrt(k/m); a body between two bushings: sqrt(2 k / m)); regularised
friction acts like a damper mu F_N / v_reg, limited by h d / m (RK44: < 2.8, velocity Verlet: < 4).

Measured on the reference vehicle (231 bodies): RK44 h = 5e-4 s stable, 1e-3 s diverges within
10 ms through the swing-arm rocking mode; velocity Verlet 1/3000 s stable, 4e-4 s diverges through
the arm rocking and shoe pitch modes. With a thin-disc tilt inertia (m r^2 / 4) of the 40 kg
support rollers their tilt bushing was the top undamped frequency (3,727 rad/s, linearised model)
and made velocity Verlet diverge at 2.5e-4 s; the dual-wheel cylinder inertia (builder) removes it.

:func:`linearised_top_modes` gives the exact picture: the eigenvalues of the model linearised at
its settled state (contact stiffness included). With the physical arm inertia the top modes are
the swing arms' tilt in their bushings (3,666 rad/s about the arm's longitudinal axis, 2,706 rad/s
about the vertical), so velocity Verlet runs at 1/3000 s (h omega_max = 1.22) and diverged at
1/2000 s within 20 ms (1.83; with half the bushing stiffness too). Selective mass scaling of those
two arm rotations by 4 (``SolverSettings.arm_tilt_inertia_scale``) leaves the arm rocking against
its pivot bushing (2,570 rad/s) and the shoe pitch (1,906 rad/s) on top: 1/2000 s then has
h omega_max = 1.29 and ran a 9 s road run (1.6x faster, but the seat indices are step-sensitive:
see ``SolverSettings.step_size_s``).
"""
from __future__ import annotations

import math

import numpy as np

from study.config.vehicle import VehicleSpec
from study.vehicle.geometry import arm_offset_m
from study.vehicle.inertia import crank_inertia, disc_inertia, dual_width


def step_limits(spec: VehicleSpec, h: float, arm_tilt_inertia_scale: float = 1.0,
                friction_regularisation_mps: float = 0.5) -> dict[str, float]:
    """h * omega (or h * d / m) per element type [-], largest first (single-element estimates);
    ``friction_regularisation_mps`` the solver's friction regularisation velocity [m/s]."""
    t, b, c, s, rw = spec.track, spec.bushings, spec.contact, spec.suspension, spec.road_wheels
    arm_offset = arm_offset_m(spec)
    ix_arm = arm_tilt_inertia_scale * crank_inertia(s.arm_mass_kg, s.arm_length_m, arm_offset)[0]
    lateral = 0.5 * arm_offset
    # the two bushings (pivot, wheel bearing) sit at +-(L/2, offset/2) from the arm's centre: rocking
    # about the horizontal axis normal to that diagonal has the full lever
    diagonal = math.hypot(0.5 * s.arm_length_m, 0.5 * arm_offset)
    wheel_load = spec.total_mass_kg * 9.81 / (2 * rw.count)
    pads_per_shoe = 2 * t.pads_per_lane
    pads_under_wheel = 2 * pads_per_shoe  # a dual wheel stands on about two shoes
    out = {
        "pin translation (chain, 2 sqrt(k/m))": 2 * math.sqrt(t.pin_stiffness_npm / t.mass_kg),
        "shoe pitch (pins at +-p/2)": 2 * math.sqrt(2 * t.pin_stiffness_npm * (0.5 * t.pitch_m) ** 2 / t.inertia_kgm2[1]),
        "shoe tilt bushing": math.sqrt(2 * t.pin_tilt_stiffness_nmprad / t.inertia_kgm2[0]),
        "arm roll (bearings at lateral lever)": math.sqrt(2 * (b.translational_stiffness_npm * lateral ** 2
                                                               + b.tilt_stiffness_nmprad) / ix_arm),
        "arm rocking (bearings at the diagonal lever)": math.sqrt(2 * (b.translational_stiffness_npm * diagonal ** 2
                                                                       + b.tilt_stiffness_nmprad) / ix_arm),
        "arm translation": math.sqrt(2 * b.translational_stiffness_npm / s.arm_mass_kg),
        "pad contact, shoe between rim and ground": math.sqrt(
            pads_per_shoe * (c.ground_stiffness_npm + c.wheel_stiffness_npm) / t.mass_kg),
        "shoe on ground between pins": math.sqrt((4 * t.pin_stiffness_npm + pads_per_shoe * c.ground_stiffness_npm)
                                                 / t.mass_kg),
        "pin/tooth contact": math.sqrt(c.tooth_stiffness_npm / t.mass_kg),
        "bump stop": math.sqrt(s.bump_stop_stiffness_npm * s.bump_stop_lever_m ** 2
                               / (rw.mass_kg * s.arm_length_m ** 2 + s.arm_mass_kg * s.arm_length_m ** 2 / 3)),
    }
    limits = {k: h * v for k, v in out.items()}
    # a pad under a road wheel: its load share on its share of the shoe's mass, ground friction 0.9
    limits["friction regularisation (h mu F_N / (v_reg m))"] = (
        h * 0.9 * wheel_load / pads_under_wheel / (friction_regularisation_mps * t.mass_kg / pads_per_shoe))
    ro = spec.support_rollers
    if ro is not None:
        roller_tilt = disc_inertia(ro.mass_kg, ro.radius_m, dual_width(ro))[0]
        limits["support roller tilt bushing"] = h * math.sqrt(b.tilt_stiffness_nmprad / roller_tilt)
        limits["support roller tilt damping (h d / I)"] = h * b.tilt_damping_nmsprad / roller_tilt
    return dict(sorted(limits.items(), key=lambda kv: -kv[1]))


def body_names(model) -> dict[int, str]:
    """First ODE2 index of every body -> a readable name (``hull``, ``arm0_2``: side 0, station 2...)."""
    names = {model.hull.ode2: "hull"}
    for i, side in enumerate(model.sides):
        names[side.sprocket.ode2] = f"sprocket{i}"
        names[side.idler.ode2] = f"idler{i}"
        for kind in ("wheels", "arms", "rollers", "shoes"):
            for j, body in enumerate(getattr(side, kind)):
                names[body.ode2] = f"{kind[:-1]}{i}_{j}"
    return names


def linearised_top_modes(model, count: int = 10) -> list[dict]:
    """The ``count`` highest undamped angular frequencies of ``model`` linearised at its current
    state (call it settled: contact stiffness enters where contacts are closed).

    Each entry: ``omega_rps`` [rad/s], ``body`` (name of the body with the largest modal
    coordinate) and ``coordinate`` (0-2 position, 3-5 rotation vector, in the body's frame)."""
    values, vectors = model.mbs.ComputeODE2Eigenvalues(computeComplexEigenvalues=False, useAbsoluteValues=True)
    omega = np.sqrt(np.abs(np.asarray(values, float)))
    names = body_names(model)
    starts = np.array(sorted(names))
    out = []
    for k in np.argsort(-omega)[:count]:
        i = int(np.argmax(np.abs(vectors[:, k])))
        first = int(starts[np.searchsorted(starts, i, side="right") - 1])
        out.append({"omega_rps": float(omega[k]), "body": names[first], "coordinate": i - first})
    return out
