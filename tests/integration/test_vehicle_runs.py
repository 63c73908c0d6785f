"""Short real runs of the full 233-body model (about 25-40 wall s per simulated s on a shared
2-core machine): static equilibrium, a short straight drive, and the failure path."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from ruamel.yaml import YAML

from study.shared.channels import ChannelTable
from study.config.scenario import RunScenario
from study.run.simulate import simulate

REFERENCE = Path(__file__).resolve().parents[2] / "scenarios" / "vehicles" / "reference.yaml"


def scenario(**kw) -> RunScenario:
    data = dict(vehicle=YAML(typ="safe").load(REFERENCE.read_text()), terrain={"type": "flat", "length_m": 60.0})
    data.update(kw)
    return RunScenario.model_validate(data)


@pytest.fixture(scope="module")
def settled():
    return simulate(scenario(speed_kmh=1.0, duration_s=0.01, settle_s=1.5))


def test_static_equilibrium(settled):
    """Load sums at rest: the ground carries the weight; the track carries the tension its tensioner
    holds (the cylinder's force through the crank, study/vehicle/geometry.py), and that tension, where
    the track bends up from the ground to the idler and to the sprocket, presses the front and rear
    wheels down on it: the wheels carry the weight less the bottom run's own weight plus that pull."""
    from study.vehicle import geometry

    assert settled.outcome == "completed", settled.reason
    st = settled.summary["static"]
    vehicle = scenario(speed_kmh=1.0, duration_s=0.01).vehicle
    geo = geometry.side_geometry(vehicle)
    assert st["ground_reaction_over_weight"] == pytest.approx(1.0, abs=0.02)
    # the moment balance of each crank: the measured tension is what the measured cylinder force holds
    # in the design geometry; within 8 %: the front run leaves the idler less steeply once the wheels
    # bear the hull (measured 5 %; the moment per newton of tension is 0.327 m in the design, 0.348 m
    # with the run's slope of the settled state)
    for tension, cylinder in zip(st["track_tension_n"], st["tensioner_force_n"]):
        assert tension == pytest.approx(geometry.track_tension_held_n(vehicle, geo, cylinder), rel=0.08)
        # and the crank stands near its design angle: the cylinder near its preload
        assert cylinder == pytest.approx(vehicle.idler.tensioner_preload_n, rel=0.1)
    # the wheels: weight - bottom run + the tension's pull down on the end wheels, along the free spans
    # (front road wheel to idler, rear road wheel to sprocket; slopes of the design)
    pins = geo.pins
    bottom = pins[:, 1] < pins[:, 1].min() + 1e-6
    rw, t = vehicle.road_wheels, vehicle.track

    def on_circle(x, z, r):
        return np.flatnonzero(np.abs(np.hypot(pins[:, 0] - x, pins[:, 1] - z) - r) < 1e-6)

    wheel_r = rw.radius_m + t.pad_radius_m
    idler = on_circle(geo.idler_x, vehicle.idler.z_m, geometry.wrap_radius(vehicle.idler.radius_m, t.pad_radius_m, t.pitch_m))
    sprocket = on_circle(*geo.sprocket, vehicle.sprocket_pitch_radius_m)
    first, last = on_circle(*geo.wheels[0], wheel_r), on_circle(*geo.wheels[-1], wheel_r)
    # each span from the wheel's foremost (rearmost) pin to the lowest pin on the idler (sprocket)
    spans = [pins[idler[np.argmin(pins[idler, 1])]] - pins[first[np.argmax(pins[first, 0])]],
             pins[sprocket[np.argmin(pins[sprocket, 1])]] - pins[last[np.argmin(pins[last, 0])]]]
    pull = sum(tension * sum(abs(d[1]) / np.hypot(*d) for d in spans) for tension in st["track_tension_n"])
    bottom_weight = 2 * bottom.sum() * vehicle.track.mass_kg * 9.81
    expected = (st["ground_reaction_over_weight"] * st["weight_n"] - bottom_weight + pull) / st["weight_n"]
    assert st["wheel_load_sum_over_weight"] == pytest.approx(expected, abs=0.03)   # measured 1.063 against 1.081
    spec = vehicle.suspension
    bump = -np.degrees(np.arcsin(np.sin(np.radians(spec.static_arm_angle_deg)) - spec.design_travel_m / spec.arm_length_m))
    angles = np.asarray(st["arm_angles_deg"])
    assert np.all(angles < spec.installation_angle_deg) and np.all(angles > -bump)
    assert np.all(np.abs(angles - spec.static_arm_angle_deg) < 5.0)


def test_summary_contract(settled):
    s = settled.summary
    for key in ("bodies", "coordinates", "contacts", "solver", "wall_time_s", "simulated_time_s",
                "real_time_factor", "outcome", "reason", "model_version", "settle_s"):
        assert key in s
    assert s["bodies"] >= 220
    assert list(settled.timeseries) == ChannelTable(6).names


def test_short_drive_holds_speed():
    r = simulate(scenario(speed_kmh=30.0, duration_s=1.0, settle_s=0.5, sample_rate_hz=500.0))
    assert r.outcome == "completed", r.reason
    ts = r.timeseries
    dt = np.diff(ts["time_s"])
    assert np.allclose(dt, 1 / 500.0, rtol=1e-6) and ts["time_s"][0] == pytest.approx(0.0, abs=1e-9)
    assert np.mean(ts["speed_mps"]) == pytest.approx(30 / 3.6, rel=0.03)
    # momentum: the running gear (a quarter of the mass) moves with the hull, the closed tracks carry no
    # net momentum relative to it; what differs are the bodies' oscillations about the hull (mm/s)
    assert np.mean(ts["vehicle_speed_mps"]) == pytest.approx(np.mean(ts["speed_mps"]), rel=0.01)
    assert abs(np.mean(ts["track_slip"])) < 0.05
    assert np.max(np.abs(ts["hull_lateral_m"])) < 0.05
    assert r.summary["max_shoe_lateral_offset_m"] < 0.02


def test_exudyn_console_output_stays_off_stdout():
    """stdout carries results only (``passability --verify --json`` is piped into JSON readers):
    Exudyn's import banner and its velocity Verlet warning (printed once per process, hence a fresh
    one) go to stderr."""
    code = ("import sys; sys.path.insert(0, sys.argv[1]); from test_vehicle_runs import scenario, simulate; "
            "simulate(scenario(speed_kmh=1.0, duration_s=0.01, settle_s=0.05))")
    run = subprocess.run([sys.executable, "-c", code, str(Path(__file__).parent)], capture_output=True, text=True,
                         check=True)
    assert run.stdout == ""
    assert "Imported exudyn" in run.stderr and "VelocityVerlet" in run.stderr


def test_divergence_is_a_failed_run_not_an_exception():
    r = simulate(scenario(speed_kmh=30.0, duration_s=0.2, settle_s=0.05, solver={"step_size_s": 2e-3}))
    assert r.outcome == "failed"
    assert r.reason
    assert all(np.all(np.isfinite(v)) for v in r.timeseries.values())


def test_impassable_wall_is_not_passed_and_the_impact_is_dissipative():
    """A 1.6 m wall (above the 1.28 m second stage) met at 28.8 km/h: the run is not_passed with the
    place, never completed on the clock, and the vehicle does not spring back. The old per-pair
    dampers returned 0.79 of the impact speed; the hull row's restitution is 0.3 and the barrier
    benchmark measures 0.33 (benchmarks/barrier.py, wall 7 m ahead): 0.5 tells the two apart with room
    for this shorter approach."""
    r = simulate(scenario(speed_kmh=28.8, distance_m=10.0, settle_s=0.3,
                          terrain={"type": "wall", "height_m": 1.6, "position_m": 5.0, "length_m": 30.0},
                          solver={"stuck_time_s": 0.5}))
    assert r.outcome == "not_passed", r.reason
    assert r.summary["crossed"] is False and r.summary["past_obstacle_m"] < 0
    v = r.timeseries["speed_mps"]
    assert v[0] > 7.5 and -np.min(v) < 0.5 * v[0]
    assert r.timeseries["x_m"][-1] < 5.0 - 3.0  # the hull CoM stayed before the face (the nose is 3.4 m ahead)


@pytest.mark.slow
def test_flat_30kmh_10s():
    """The issue's flat-ground check (about 6 wall minutes)."""
    r = simulate(scenario(speed_kmh=30.0, duration_s=10.0, settle_s=1.0, terrain={"type": "flat", "length_m": 120.0}))
    assert r.outcome == "completed", r.reason
    ts = r.timeseries
    after = ts["time_s"] >= 1.0
    assert np.mean(ts["speed_mps"][after]) == pytest.approx(30 / 3.6, rel=0.03)
    assert abs(np.mean(ts["track_slip"][after])) < 0.05
    assert np.max(np.abs(ts["hull_lateral_m"])) < 0.2
    assert r.summary["max_shoe_lateral_offset_m"] < 0.02


def test_settled_state_reuse(tmp_path):
    """A run driving from a stored settled state is the run that settled it, bit for bit; another
    ground mesh under the footprint is another key (study/vehicle/settled.py)."""
    sc = scenario(speed_kmh=30.0, duration_s=0.2, settle_s=0.2)
    fresh = simulate(sc, settled_dir=tmp_path)
    stored = list(tmp_path.glob("*.npz"))
    reused = simulate(sc, settled_dir=tmp_path)
    assert fresh.outcome == reused.outcome == "completed"
    assert not fresh.summary["settle_reused"] and reused.summary["settle_reused"]
    assert len(stored) == 1 and list(tmp_path.glob("*.npz")) == stored
    for name in ChannelTable(6).names:
        np.testing.assert_array_equal(reused.timeseries[name], fresh.timeseries[name], err_msg=name)
    assert reused.summary["static"] == fresh.summary["static"]
    assert reused.summary["simulated_time_s"] == pytest.approx(fresh.summary["simulated_time_s"])
    road = scenario(speed_kmh=30.0, duration_s=0.01, settle_s=0.01,
                    terrain={"type": "iso8608", "road_class": "C", "length_m": 60.0, "lead_in_m": 15.0})
    assert not simulate(road, settled_dir=tmp_path).summary["settle_reused"]
    assert len(list(tmp_path.glob("*.npz"))) == 2
