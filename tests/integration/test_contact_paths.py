"""The compiled contact path against the reference path (Exudyn's GeneralContact) on the same short
run: they model the same contacts with different laws (Hunt-Crossley with Hertz rims against linear
penalty; exact cylinders against 48-facet rims), so what must agree is what the laws do not decide:
the static loads, the speed held, the track's tension. And the compiled path never pulls."""
from pathlib import Path

import numpy as np
import pytest
from ruamel.yaml import YAML

from study.config.scenario import RunScenario
from study.run.simulate import simulate

REFERENCE = Path(__file__).resolve().parents[2] / "scenarios" / "vehicles" / "reference.yaml"


@pytest.fixture(scope="module")
def runs():
    vehicle = YAML(typ="safe").load(REFERENCE.read_text())
    vehicle["contact"]["ground_friction_decay_spm"] = 0.0   # GeneralContact has one Coulomb coefficient a pair
    out = {}
    for path in ("vehicle", "general"):
        sc = RunScenario.model_validate(dict(vehicle=vehicle, terrain={"type": "flat", "length_m": 60.0},
                                             speed_kmh=30.0, duration_s=0.6, settle_s=0.6,
                                             solver={"contact": path}))
        out[path] = simulate(sc)
    return out


def test_both_paths_complete(runs):
    for path, r in runs.items():
        assert r.outcome == "completed", (path, r.reason)


def test_static_loads_and_track_tension_agree(runs):
    """Each wheel's static load within 2 % of the reference path's (wheel loads of 33-39 kN), their sum
    too, and the track tension within 2 %: the geometry and the tensioner decide these, not the law."""
    a, b = (runs[p].summary["static"] for p in ("vehicle", "general"))
    la, lb = np.asarray(a["wheel_loads_n"]), np.asarray(b["wheel_loads_n"])
    assert np.max(np.abs(la - lb) / lb) < 0.02
    assert a["wheel_load_sum_over_weight"] == pytest.approx(b["wheel_load_sum_over_weight"], rel=0.02)
    assert a["ground_reaction_over_weight"] == pytest.approx(1.0, abs=0.02)
    assert a["track_tension_n"] == pytest.approx(b["track_tension_n"], rel=0.02)


def test_speed_held_alike(runs):
    speeds = {p: float(np.mean(r.timeseries["speed_mps"])) for p, r in runs.items()}
    assert speeds["vehicle"] == pytest.approx(speeds["general"], rel=0.03)
    assert speeds["vehicle"] == pytest.approx(30 / 3.6, rel=0.03)


def test_the_compiled_path_never_pulls(runs):
    """Every wheel-load sample of the compiled path is a push (the reference path's linear damper pulls
    while a contact opens: it went to -7 kN in the quick study of model 0.5.0)."""
    ts = runs["vehicle"].timeseries
    loads = np.array([ts[n] for n in ts if n.startswith("load_wheel")])
    assert loads.min() >= 0.0
