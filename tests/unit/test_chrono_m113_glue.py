"""The Chrono cross-check glue (benchmarks/chrono_m113/) without Chrono: the OBJ export of a workbench
road, and a run through a stand-in driver that writes the driver's CSV for a known motion."""
from __future__ import annotations

import json
import math
import stat
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from study.metrics.weighting import analog_response

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks" / "chrono_m113"))
from chrono_csv import TRACK_REAR_BEHIND_REFERENCE_M, DriverRecord, crossing  # noqa: E402
from export_terrain import build_for_m113, main as export_main, terrain_from_block, write_obj  # noqa: E402
from run_chrono import (M113_VEHICLE_FILE, REFERENCE_AHEAD_OF_COM_M, ChronoRun, WorkbenchDrive, driver_command,  # noqa: E402
                        primitive_ground, run_chrono)

from study.config.loader import load_vehicle  # noqa: E402
from study.shared.errors import InputError  # noqa: E402


def _read_obj(path: Path) -> tuple[np.ndarray, np.ndarray]:
    vertices, faces = [], []
    for line in path.read_text().splitlines():
        if line.startswith("v "):
            vertices.append([float(v) for v in line.split()[1:]])
        elif line.startswith("f "):
            faces.append([int(i) - 1 for i in line.split()[1:]])
    return np.array(vertices), np.array(faces)


def test_obj_holds_the_workbench_mesh_with_normals_up(tmp_path):
    spec = terrain_from_block({"type": "wall", "height_m": 0.6, "position_m": 7.0, "length_m": 20.0})
    terrain = build_for_m113(spec, apron_m=12.0)
    write_obj(terrain, tmp_path / "wall.obj")
    points, faces = _read_obj(tmp_path / "wall.obj")
    np.testing.assert_allclose(points, terrain.mesh.points, atol=1e-8)
    np.testing.assert_array_equal(faces, terrain.mesh.triangles)
    normals = np.cross(points[faces[:, 1]] - points[faces[:, 0]], points[faces[:, 2]] - points[faces[:, 0]])
    vertical = np.abs(normals[:, 2]) < 1e-12
    assert np.all(normals[~vertical, 2] > 0)                       # road surface: normals up
    assert np.all(normals[vertical, 0] < 0)                        # the wall's face looks at the vehicle (-x)
    assert points[:, 0].min() == pytest.approx(-12.0)              # the apron behind x = 0
    assert points[:, 2].max() == pytest.approx(0.6)                # the wall's top, in the workbench's frame
    assert points[:, 1].min() == pytest.approx(-3.0) and points[:, 1].max() == pytest.approx(3.0)


def test_export_refuses_a_bad_terrain_block_with_exit_2(tmp_path, capsys):
    code = export_main(["--terrain-json", '{"type": "wall", "height_m": -1}', "--out", str(tmp_path / "x.obj")])
    assert code == 2
    assert "height_m" in capsys.readouterr().err
    assert not (tmp_path / "x.obj").exists()


#: A stand-in for m113_driver: drives the chassis reference point from --start-x at --speed-mps times
#: its own option --speed-factor (default 1), seat az = A sin(2 pi f t) once the centre of mass is past
#: x = 0 (zero before), static wheel loads summing to the weight; ends as the driver does (--distance-m
#: driven, or --duration-s from the CoM at --clock-from-com-x); prints the driver's closing lines.
FAKE_DRIVER = textwrap.dedent('''\
    #!{python}
    import math, sys
    args = dict(zip(sys.argv[1::2], sys.argv[2::2]))
    v, x0 = float(args["--speed-mps"]) * float(args.get("--speed-factor", 1.0)), float(args["--start-x"])
    fs, ahead = float(args["--sample-hz"]), {ahead}
    if "--distance-m" in args:
        d = float(args["--distance-m"])
    else:   # the clock starts when the CoM reaches x = X
        d = v * float(args["--duration-s"]) + float(args["--clock-from-com-x"]) + ahead - x0
    mass = 11000.0
    wheels = ["load_wheel%d_%s_n" % (i, s) for s in ("left", "right") for i in range(1, 6)]
    with open(args["--out"], "w") as out:
        out.write("time_s,ax_mps2,ay_mps2,az_mps2,x_m,y_m,z_m,com_x_m,com_z_m,speed_mps,pitch_rad,roll_rad,"
                  "sprocket_torque_left_nm,sprocket_torque_right_nm,sprocket_speed_left_radps,sprocket_speed_right_radps,"
                  + ",".join(wheels) + "\\n")
        n = int(d / v * fs) + 1
        for k in range(n):
            t = k / fs
            x = x0 + v * t
            com = x - ahead
            az = 2.0 * math.sin(2 * math.pi * 6.0 * t) if com >= 0 else 0.0
            loads = [mass * 9.81 / 10] * 10
            drive = [1000.0, 1000.0, v / 0.25, v / 0.25]   # 1 kN m on sprockets of 0.25 m pitch radius
            com_z = 1.0 if t < float(args.get("--fall-after-s", 1e9)) else 1.0 - 9.81 * t   # its own option
            out.write(",".join("%.9g" % c for c in [t, 0, 0, az, x, 0, 0.6, com, com_z, v, 0, 0] + drive + loads) + "\\n")
    print("M113 (stand-in): mass %g kg, 63+64 shoes" % mass)
    print("wall time: %g s for %g s simulated (settling included): %g s per simulated s; "
          "driving alone %g s per simulated s" % (2.0, d / v + 1, 2.0 / (d / v + 1), 0.1))
''')


@pytest.fixture
def fake_driver(tmp_path) -> Path:
    path = tmp_path / "fake_driver"
    path.write_text(FAKE_DRIVER.format(python=sys.executable, ahead=REFERENCE_AHEAD_OF_COM_M))
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return path


def test_a_road_run_is_measured_on_the_workbench_stretch(tmp_path, fake_driver):
    spec = terrain_from_block({"type": "flat", "length_m": 100.0})
    summary = run_chrono(ChronoRun(spec, 10.0, duration_s=4.0, run_up_m=15.0), tmp_path / "run", fake_driver)
    assert summary["status"] == "completed"
    assert summary["window_start_s"] == pytest.approx(1.5, abs=2 / 500)   # 15 m run-up at 10 m/s
    assert summary["window_s"] == pytest.approx(4.0, abs=2 / 500)
    assert summary["speed_error_pct"] == pytest.approx(0.0, abs=1e-6)
    assert summary["static_load_error_pct"] == pytest.approx(0.0, abs=1e-6)
    assert summary["sprocket_power_over_speed_n"] == pytest.approx(2 * 1000.0 / 0.25)  # the tracks' resistance
    assert summary["wall_per_simulated_s"] > 0
    # A 6 Hz sine of amplitude 2 m/s^2 from the window start: its Wk-weighted RMS is 2/sqrt(2) |Wk(6 Hz)|,
    # less the filters' onset transient (0.5 % over 4 s); evaluated from t = 0 instead of the window
    # start, the 1.5 s of silent run-up would lower it by 15 %.
    awz = json.loads((tmp_path / "run" / "metrics.json").read_text())["awz_mps2"]
    assert awz == pytest.approx(2 / math.sqrt(2) * abs(analog_response("Wk", 6.0)), rel=0.02)


def test_a_vehicle_faster_than_its_target_still_drives_the_whole_window(tmp_path, fake_driver):
    """The duration counts from the CoM at x = 0 (the driver's --clock-from-com-x), not from a distance
    sized by the target speed: Chrono's M113 overshot 18 km/h to 25.6 km/h on flat ground, and a window
    sized by the target ended 0.22 s short."""
    spec = terrain_from_block({"type": "flat", "length_m": 100.0})
    run = ChronoRun(spec, 5.0, duration_s=3.0, run_up_m=15.0, extra_args=["--speed-factor", "1.42"])
    summary = run_chrono(run, tmp_path / "run", fake_driver)
    assert "window_error" not in summary
    assert summary["window_s"] == pytest.approx(3.0, abs=2 / 500)
    assert summary["speed_error_pct"] == pytest.approx(42.0, abs=0.1)
    assert "--max-time-s" in summary["command"]      # a vehicle that never reaches x = 0 cannot run for ever


def test_a_vehicle_that_falls_through_the_mesh_is_a_failed_run(tmp_path, fake_driver):
    """Chrono's M113 fell through the flat OBJ mesh 14 s into driving and the driver ended 'done': the
    glue calls such a run failed, says where, and measures nothing from it."""
    spec = terrain_from_block({"type": "flat", "length_m": 100.0})
    run = ChronoRun(spec, 10.0, duration_s=4.0, run_up_m=15.0, extra_args=["--fall-after-s", "2.0"])
    summary = run_chrono(run, tmp_path / "run", fake_driver)
    assert summary["status"] == "failed" and "fell through the ground" in summary["failure"]
    assert "metrics" not in summary and not (tmp_path / "run" / "metrics.json").exists()


def test_obstacles_on_flat_ground_go_to_chrono_as_primitives_in_the_workbench_fields():
    """The driver's --obstacle takes the workbench's own fields (size, position of the near foot or face,
    depth), so both engines meet the obstacle at the same x; a road or a rounded edge needs the mesh."""
    def ground(block):
        return primitive_ground(terrain_from_block({"length_m": 40.0, **block}))

    assert ground({"type": "flat"}) == ["--terrain", "flat"]
    assert ground({"type": "half_round", "height_m": 0.2, "position_m": 7.0}) == [
        "--terrain", "flat", "--obstacle", "half_round:0.2,7"]
    assert ground({"type": "wall", "height_m": 0.61, "position_m": 7.0})[-1] == "wall:0.61,7"
    assert ground({"type": "trench", "width_m": 1.68, "depth_m": 2.0, "position_m": 7.0})[-1] == "trench:1.68,7,2"
    assert ground({"type": "wall", "height_m": 0.6, "position_m": 7.0, "edge_radius_m": 0.05}) is None
    assert ground({"type": "iso8608", "road_class": "C", "lead_in_m": 5.0}) is None


def test_crossing_needs_the_rear_of_the_track_past_the_obstacle_and_motion():
    x = np.linspace(0.0, 12.0, 61)
    moving = DriverRecord(Path("moving.csv"), {"x_m": x, "speed_mps": np.full_like(x, 1.4)})
    rear_max = x.max() - TRACK_REAR_BEHIND_REFERENCE_M
    assert crossing(moving, rear_max - 0.1)["crossed"]
    assert not crossing(moving, rear_max + 0.1)["crossed"]
    held = DriverRecord(Path("held.csv"), {"x_m": x, "speed_mps": np.where(x < 11.0, 1.4, 0.0)})
    assert not crossing(held, rear_max - 0.1)["crossed"]            # past, but stopped: held on the far side


def test_threshold_speed_is_interpolated_between_the_bracketing_runs():
    from cases import first_crossing

    rows = [(5, 10.0), (10, 20.0), (15, 30.0)]
    assert first_crossing(rows, 24.5) == pytest.approx(12.25)      # linear between 10 and 15 km/h
    assert first_crossing(rows, 5.0) == 5                            # already reached at the lowest speed
    assert first_crossing(rows, 31.0) is None                        # never reached in the range
    assert first_crossing([(5, 10.0), (10, None)], 24.5) is None     # a failed run: no threshold claimed


def test_the_workbench_drive_goes_to_chrono_with_the_m113_files_power_and_torque(tmp_path):
    """``--drive workbench`` puts our drive law on Chrono's sprockets with the limits of our M113 file, so a
    step or a gap compares the two tracks under one drive; without it Chrono's own powertrain drives."""
    drive = load_vehicle(M113_VEHICLE_FILE).drive
    spec = terrain_from_block({"type": "wall", "height_m": 0.5, "position_m": 7.0, "length_m": 40.0})
    ours = driver_command(Path("m113_driver"), ChronoRun(spec, 5 / 3.6, distance_m=17.0,
                                                         drive=WorkbenchDrive.from_vehicle_file()),
                          tmp_path / "g.obj", tmp_path / "c.csv")
    i = ours.index("--drive")
    assert ours[i + 1] == f"workbench:{drive.engine_power_w:.9g},{drive.max_sprocket_torque_nm:.9g}"
    chrono = driver_command(Path("m113_driver"), ChronoRun(spec, 5 / 3.6, distance_m=17.0),
                            tmp_path / "g.obj", tmp_path / "c.csv")
    assert "--drive" not in chrono


def test_the_run_up_is_sized_by_the_drives_acceleration():
    """From rest to the target speed at the drive's run-up acceleration plus 5 m: Chrono's powertrain
    accelerates at about 0.4 m/s^2, the workbench's drive (11 kN m, 156 kW) at 1 m/s^2 or more."""
    spec = terrain_from_block({"type": "flat", "length_m": 100.0})
    v = 30 / 3.6
    assert ChronoRun(spec, v, duration_s=10.0).run_up() == math.ceil(v ** 2 / 0.8 + 5.0)
    assert ChronoRun(spec, v, duration_s=10.0, drive=WorkbenchDrive(1.56e5, 1.1e4)).run_up() == math.ceil(v ** 2 / 2 + 5.0)


def test_road_speeds_are_read_class_by_class_and_bad_items_refused():
    from cases import parse_road_speeds

    assert parse_road_speeds([]) is None
    assert parse_road_speeds(["D=10,15,20", "C=30"]) == {"D": (10.0, 15.0, 20.0), "C": (30.0,)}
    for bad in ("D10,15", "Q=10", "D=", "D=10,-5", "D=ten"):
        with pytest.raises(InputError, match="--road-speeds"):
            parse_road_speeds([bad])
