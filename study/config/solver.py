"""Solver settings of a run (``solver:`` block): integrator, step, threads, contact search, limits."""
from __future__ import annotations

from typing import Literal

from pydantic import Field

from study.config.base import StrictModel


#: Longest interval of the failure checks [s]: a diverging explicit run grows without bound within a
#: few steps; checked every 0.1 s it is stopped as failed before its garbage reaches the responses.
MAX_CHECK_INTERVAL_S = 0.1


class SolverSettings(StrictModel):
    """Integrator and contact settings; the defaults are the tested, stable configuration."""

    integrator: Literal["velocity_verlet", "rk44", "rk33"] = Field(
        "velocity_verlet",
        description="Fixed-step explicit integrator (Lie-group rigid bodies): 'velocity_verlet' (default: one force "
        "evaluation per step; runs at h omega_max = 1.22-1.29 of the linearised model, diverged at 1.83), "
        "'rk44' (four evaluations, h omega_max < 2.8; use h = 5e-4 s) or 'rk33' (smaller stability "
        "limit: use a smaller step).")
    step_size_s: float = Field(
        1.0 / 3000.0, gt=0, le=2e-3,
        description="Time step [s]; signals are taken every 1 / (rate h) steps, which must be a whole number (a scenario file "
        "with another rate is refused; 1/3000 s: 500 Hz is every 6th step). The seat indices converge "
        "slowly with h while the friction regularisation is 0.1 m/s (class C road, 30 km/h, y1: model 0.4.0 0.518 "
        "at 1/3000, 0.559 at 1/6000); at 0.5 m/s (model 0.5.0) y1-y4 move less than 1 % from 1/3000 to 1/6000 s "
        "(benchmarks/step_convergence.py).")
    arm_tilt_inertia_scale: float = Field(
        1.0, ge=1.0, le=20.0,
        description="Selective mass scaling [-]: the swing arms' inertia about their longitudinal and vertical "
        "axes, directions in which they move only by bushing deflection, times this factor; their rotation "
        "about the pivot axis (the suspension motion) keeps its inertia. At 1 (physical) the arms' tilt modes "
        "(3,670 and 2,710 rad/s) are the top of the linearised model and stop velocity Verlet above 1/3000 s; "
        "at 4 they drop below the arm rocking in the pivot bushing (2,570 rad/s) and 1/2000 s runs "
        "(h omega_max 1.29), 1.5x faster, with y1-y4 1-2 % below their values at 1/6000 s and y5 7 % below "
        "(model 0.5.0, class C road, 30 km/h; model 0.4.0: 3-5 %, from the friction regularisation).")
    contact: Literal["vehicle", "general"] = Field(
        "vehicle",
        description="Contact path: 'vehicle' (the vehicle's own compiled contact kernel: candidates from the "
        "topology, Hunt-Crossley laws that never pull, Hertz rims, slip-dependent ground friction; "
        "study/vehicle/vehicle_contact.py) or 'general' (Exudyn's GeneralContact: linear penalty laws, the "
        "reference path; study/vehicle/general_contact.py).")
    threads: int = Field(1, ge=1, le=16, description="Solver threads (Exudyn task manager) [-].")
    contact_cell_size_m: float = Field(
        0.3, gt=0, le=10.0, description="Edge length of the contact search tree cells [m] (0.25-0.35 m measured fastest).")
    friction_regularisation_mps: float = Field(
        0.5, gt=0, le=1.0, description="Velocity below which Coulomb friction is linearly regularised [m/s]. Below "
        "it the friction is a damper mu N / v_reg; a pad under a road wheel carries ~4 kN (a wheel's 34 kN on "
        "~8 pads) on an effective mass of ~5 kg, so at 0.1 m/s (model 0.4.0) the explicit step h mu N / (m v_reg) "
        "was 0.9 on the rim (mu 0.3) and 2.3 on the ground (mu 0.9) at h = 1/3000 s: the pads' friction chattered "
        "and y1 rose 7 % from h = 1/3000 to 1/6000 s and 5 % more to 1/12000 s (with the rim friction off it "
        "moved 0.5 %). At 0.5 m/s it is 0.2-0.5 and y1 moves 0.6 % (benchmarks/RESULTS.md). Physically the "
        "regularisation stands in for the rubber pads' tangential compliance, which the contact law lacks: "
        "0.5 m/s gives a longitudinal slip stiffness mu N V / v_reg of 15 N at 30 km/h, a tyre's order (15-20 "
        "times the load, Pacejka) [assumed]; y1-y4 at 0.5 m/s are 10-15 % below those at 0.1 m/s (a model "
        "assumption named in the report).")
    penetration_limit_m: float = Field(
        0.05, gt=0, le=0.5, description="Pad penetration into the ground beyond which the run fails [m] (at most "
        "0.5 m: a deeper one is no contact any more, and a larger limit would switch the check off).")
    stuck_speed_fraction: float = Field(
        0.2, gt=0, lt=1, description="Hull speed below this fraction of the target counts as stuck [-].")
    stuck_time_s: float = Field(2.0, gt=0, le=600.0,
                                description="Time below the stuck speed after which the run ends 'not_passed' [s].")
    rollback_limit_m: float = Field(
        1.0, gt=0, le=10.0, description="Obstacle runs: a hull that moved back more than this from the farthest point it "
        "reached has bounced or rolled back, and the run ends 'not_passed' [m] (study/run/end_rules.py).")
    tip_limit_deg: float = Field(45.0, gt=0, le=90.0,
                                 description="Roll or pitch beyond which the vehicle counts as tipped [deg].")
    check_interval_s: float = Field(
        0.02, gt=0, le=MAX_CHECK_INTERVAL_S,
        description="Interval of the failure checks (divergence, penetration, tipping, stuck) [s]; at most "
        "0.1 s, so a diverging run is stopped within a tenth of a second: the checks cannot be switched off.")
