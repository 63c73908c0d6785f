"""Settled-state store (study/vehicle/settled.py): keys and files, without running Exudyn."""
from pathlib import Path

import numpy as np
from ruamel.yaml import YAML

from study.config.scenario import RunScenario
from study.vehicle.meshes import flat_ground_mesh
from study.vehicle.settled import SettledStore, settle_key

REFERENCE = Path(__file__).resolve().parents[2] / "scenarios" / "vehicles" / "reference.yaml"


def scenario(**kw) -> RunScenario:
    data = dict(vehicle=YAML(typ="safe").load(REFERENCE.read_text()), terrain={"type": "flat", "length_m": 60.0},
                speed_kmh=30.0, duration_s=1.0)
    data.update(kw)
    return RunScenario.model_validate(data)


def ground(x_max=60.0, dx=5.0, z=0.0):
    pts, tris = flat_ground_mesh(-10.0, x_max, 3.0, dx)
    pts[:, 2] += z
    return pts, tris, np.full(len(tris), 0.9)


def key(sc, mesh):
    return settle_key(sc, *mesh, "1.0", "m1")


def test_key_ignores_what_happens_after_settling():
    base = key(scenario(), ground())
    assert key(scenario(speed_kmh=50.0, duration_s=3.0), ground()) == base
    # ground beyond the footprint (|x| > 5 m) does not matter
    pts, tris, mu = ground(x_max=80.0)
    far = np.abs(pts[tris][..., 0]).min(axis=1) > 5.0
    mu[far] = 0.5
    assert key(scenario(), (pts, tris, mu)) == base


def test_key_follows_what_settling_depends_on():
    base = key(scenario(), ground())
    assert key(scenario(settle_s=0.5), ground()) != base
    assert key(scenario(solver={"step_size_s": 2.5e-4}), ground()) != base
    veh = YAML(typ="safe").load(REFERENCE.read_text())
    veh["hull"]["mass_kg"] += 1.0
    assert key(scenario(vehicle=veh), ground()) != base
    assert key(scenario(), ground(z=1e-6)) != base           # 1 um higher ground
    assert key(scenario(), ground(dx=2.0)) != base            # same plane, other triangles
    pts, tris, mu = ground()
    assert key(scenario(), (pts, tris, np.full(len(tris), 0.8))) != base
    assert settle_key(scenario(), *ground(), "1.0", "m2") != base
    assert settle_key(scenario(), *ground(), "1.1", "m1") != base


def test_store_round_trip_and_refusals(tmp_path):
    store = SettledStore(tmp_path / "settled")
    k = "ab" * 32
    assert store.load(k) is None
    q = np.linspace(-1.0, 1.0, 7)
    store.save(k, q, {"integral": 0.25, "torques": [1.0, -2.0], "last_t": 0.5}, {"hull_height_m": 1.04})
    got = store.load(k)
    np.testing.assert_array_equal(got["q"], q)
    assert got["controller"] == {"integral": 0.25, "torques": [1.0, -2.0], "last_t": 0.5}
    assert got["static"] == {"hull_height_m": 1.04}
    # same 16-character file name, other key: not this state
    assert store.load(k[:16] + "cd" * 24) is None
    store.path(k).write_bytes(b"not an npz file")
    assert store.load(k) is None
    assert [p.name for p in store.folder.iterdir()] == [store.path(k).name]  # no temporary files left
