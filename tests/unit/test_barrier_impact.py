"""The impact figures of benchmarks/barrier.py on an analytic impact: a mass on a linear
spring-damper wall contact, whose coefficient of restitution is exp(-zeta pi / sqrt(1 - zeta^2))."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
from barrier import impact  # noqa: E402

from study.vehicle.contact import damping_ratio  # noqa: E402


@pytest.mark.parametrize("restitution", [0.3, 0.8])
def test_impact_speed_rebound_and_ratio_of_a_spring_damper_impact(restitution):
    v0, fn_hz, fs_hz, t_contact_s = 8.0, 20.0, 500.0, 0.2
    zeta = damping_ratio(restitution)
    wn = 2.0 * math.pi * fn_hz
    wd = wn * math.sqrt(1.0 - zeta ** 2)
    t = np.arange(0.0, 0.6, 1.0 / fs_hz)
    tau = t - t_contact_s
    during = (tau >= 0.0) & (tau <= math.pi / wd)
    # x(tau) = v0 / wd e^(-zeta wn tau) sin(wd tau) into the wall; v = dx/dtau
    decay = np.exp(-zeta * wn * tau)
    v_contact = v0 * decay * (np.cos(wd * tau) - zeta * wn / wd * np.sin(wd * tau))
    v = np.where(tau < 0.0, v0, np.where(during, v_contact, -restitution * v0))
    f = impact(t, v)
    assert f["impact_speed_mps"] == v0
    assert f["impact_t_s"] <= t_contact_s < f["rebound_peak_t_s"] < f["separation_t_s"]
    # separation: within two samples after the contact's end (pi / wd; the acceleration is a central
    # difference, one sample either side); from there the speed is constant
    assert 0.0 < f["separation_t_s"] - t_contact_s - math.pi / wd <= 2.0 / fs_hz
    assert f["separation_speed_mps"] == pytest.approx(-restitution * v0, rel=1e-12)
    assert f["restitution"] == pytest.approx(restitution, rel=1e-12)
    # while the damper pulls (F = k d + c d' < 0 as d returns to 0) the speed peaks above the final one
    assert f["peak_ratio"] > restitution
