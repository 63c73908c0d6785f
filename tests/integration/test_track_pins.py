"""The track's pins store and return energy; they never take it.

Model 0.7.0 held the track's stretch as each pin spring's offset in the frame of the shoe ahead of the
pin: a force with no matching torque, which does net work whenever the shoes articulate under
tension. On the M113 (120 kN of static tension on 3.5e7 N/m pins) it took 24 kW of the 52 kW the
tracks drew at 3 m/s, half the tracks' resistance (benchmarks/RESULTS.md, "Model 0.8.0"). Since 0.8.0
the stretch moves the bushing points apart (:class:`study.vehicle.track.PinStretch`). Over a short
drive the work the shoes do on the pins must equal the change of the pins' stored energy plus what
their dampers dissipate.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]

RUN = f"""kind: run
name: m113_pins
vehicle: {ROOT / 'scenarios' / 'vehicles' / 'm113.yaml'}
terrain: {{type: flat, length_m: 60.0, friction_static: 0.8}}
speed_kmh: 10.8
duration_s: 0.4
settle_s: 1.0
sample_rate_hz: 500.0
solver: {{step_size_s: 8.333333333333333e-5}}
"""

#: the pins' power is sampled every this many steps (3 kHz; the pins' axial mode is at 222 Hz)
EVERY = 4


class PinLedger:
    """Integrates, over the drive, the power the shoes put into the pins (force . rate over their six
    local directions) and the part their dampers take, and the drive's power (torque x sprocket rate
    relative to the hull); keeps the pins' stored energy at the first and the last sample [J]."""

    def __init__(self):
        self.steps = 0
        self.work_j = self.damped_j = self.drive_j = 0.0
        self.first_energy_j = self.last_energy_j = None
        self.h = None

    def __call__(self, t_s: float, model) -> None:
        from study.vehicle.exu import exu

        self.steps += 1
        if (self.steps - 1) % EVERY:
            return
        mbs, out = model.mbs, exu.OutputVariableType
        power = damped = energy = 0.0
        for side in model.sides:
            for pin in side.pins:
                d = mbs.GetObject(pin)
                k, c = np.diag(np.asarray(d["stiffness"])), np.diag(np.asarray(d["damping"]))
                u = np.asarray(mbs.GetObjectOutput(pin, out.DisplacementLocal))
                phi = np.asarray(mbs.GetObjectOutput(pin, out.Rotation))
                v = np.asarray(mbs.GetObjectOutput(pin, out.VelocityLocal))
                w = np.asarray(mbs.GetObjectOutput(pin, out.AngularVelocityLocal))
                f = np.asarray(mbs.GetObjectOutput(pin, out.ForceLocal))
                m = np.asarray(mbs.GetObjectOutput(pin, out.TorqueLocal))
                power += float(f @ v + m @ w)
                damped += float(c[:3] @ (v * v) + c[3:] @ (w * w))
                energy += 0.5 * float(k[:3] @ (u * u) + k[3:] @ (phi * phi))
        c = model.contact
        rot, omega = c.work["rot"][0], c.work["omega"]
        drive = 0.0
        for side, b in zip(model.sides, c.arrays["sprocket_body"]):
            torque = mbs.GetLoadParameter(side.sprocket_load, "loadVector")[1]
            drive += torque * float((omega[b] - omega[0]) @ rot[:, 1])
        dt = EVERY * self.h
        self.work_j += power * dt
        self.damped_j += damped * dt
        self.drive_j += drive * dt
        if self.first_energy_j is None:
            self.first_energy_j = energy
        self.last_energy_j = energy


def test_the_pins_do_no_work_of_their_own(tmp_path):
    from study.config.loader import load_run_scenario
    from study.run.simulate import simulate

    path = tmp_path / "pins.yaml"
    path.write_text(RUN)
    sc = load_run_scenario(path)
    ledger = PinLedger()
    ledger.h = sc.solver.step_size_s
    result = simulate(sc, observer=ledger)
    assert result.outcome == "completed", result.reason
    stored = ledger.last_energy_j - ledger.first_energy_j
    unexplained = ledger.work_j - stored - ledger.damped_j
    # measured: model 0.7.0 9.0 kJ unexplained of 8.3 kJ of drive work; 0.8.0 (the M113's hub without
    # friction) 0.7 J of 2.0 kJ (the pins took 328 J: 220 J stored, 107 J damped). The bound, 2 % of the
    # drive's work, leaves room for the rectangle rule at 3 kHz on the pins' 222 Hz axial mode and for the
    # rotation output's small-angle energy; the drive's work only has to show that the tracks are driven.
    assert ledger.drive_j > 1e3
    assert abs(unexplained) < 0.02 * ledger.drive_j, (ledger.work_j, stored, ledger.damped_j, ledger.drive_j)
