"""Real runs of the M113 (scenarios/vehicles/m113.yaml, 151 bodies): its static equilibrium after settling.

Slow: the M113 built from Chrono's data settles slower than the reference vehicle (its torsion preload
lowers every wheel about 10 deg below the design angle against the tensioned track, and the hull bounce
decays by about 0.6 a cycle of 0.4 s), so the settle is SETTLE_S long."""
from pathlib import Path

import numpy as np
import pytest
from ruamel.yaml import YAML

from study.shared.channels import ChannelTable
from study.config.scenario import RunScenario
from study.run.simulate import simulate

M113 = Path(__file__).resolve().parents[2] / "scenarios" / "vehicles" / "m113.yaml"
#: settling time [s] after which the ground reaction's mean over 0.25 s stays within 0.5 % of the weight
#: (model 0.8.0, ground friction 0.8: 0.25 s means 1.0059, 1.0010, 1.0028, 1.0032, 1.0016, 1.0024 from 2.5 s
#: to 4 s; the hull still bouncing before 1.5 s). From step to step it swings by +-3.5 % at 4 s, the track's
#: pads and teeth vibrating while the hull stands still to 0.1 mm: one instant is read within 4 %
SETTLE_S = 4.0
#: the M113's step [s]: its pins (3.5e7 N/m) and its sprocket under the track's tension need a quarter of
#: the default (as scenarios/m113/ set it)
STEP_S = 1.0 / 12000.0


@pytest.fixture(scope="module")
def settled():
    doc = YAML(typ="safe").load(M113.read_text())
    terrain = {"type": "flat", "length_m": 60.0, "friction_static": 0.8}  # as scenarios/m113/flat_36kmh.yaml
    sc = RunScenario.model_validate(dict(vehicle=doc, terrain=terrain, speed_kmh=1.0, duration_s=0.01,
                                         settle_s=SETTLE_S, solver={"step_size_s": STEP_S}))
    return sc.vehicle, simulate(sc)


@pytest.mark.slow
def test_static_loads_balance_the_weight(settled):
    """The ground carries the weight: its mean over the settle's last 0.25 s within 2 % (one instant
    within 4 %: the track's vibration at rest, see SETTLE_S); the road-wheel
    loads add the track's tension where it bends round the end wheels, so they sum to more than the
    weight (2.34 times at the 117 kN of the pretensioned track), the front wheel's most."""
    spec, run = settled
    assert run.outcome == "completed", run.reason
    st = run.summary["static"]
    assert run.summary["bodies"] == 151 and run.summary["coordinates"] == 906
    assert st["ground_reaction_mean_over_weight"] == pytest.approx(1.0, abs=0.02)
    assert st["ground_reaction_window_s"] == 0.25
    assert st["ground_reaction_over_weight"] == pytest.approx(1.0, abs=0.04)
    loads = np.asarray(st["wheel_loads_n"])
    assert loads.shape == (2, 5) and np.all(loads > 0)
    np.testing.assert_allclose(loads[0], loads[1], rtol=1e-6)  # the right side mirrors the left
    assert st["wheel_load_sum_over_weight"] > 1.0 and loads[0, 0] == loads[0].max()
    assert list(run.timeseries) == ChannelTable(5).names


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="at the 120 kN track tension Chrono's tensioner force gives, contact forces "
                   "swing from one step to the next: at 1/6000 s the sprocket's by 187 kN (the figure read -1.03 "
                   "and 3.37), at 1/12000 s the idler's pads' by 17.5 kN (1.106); issue #29")
def test_the_track_carries_every_other_body(settled):
    """The track carries every other body's weight: the vertical contact force on all bodies but the
    shoes over their weight is 1 at rest whatever the tension (4 %: the jitter of the tooth contacts)."""
    _, run = settled
    assert run.summary["static"]["off_track_contact_over_weight"] == pytest.approx(1.0, abs=0.04)
