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


# -- the box ground (export_terrain.ground_boxes, the driver's --terrain boxes:FILE) ----------------------------

def _read_boxes(path: Path) -> np.ndarray:
    from export_terrain import BOX_COLUMNS

    assert path.read_text().splitlines()[0] == ",".join(BOX_COLUMNS)
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def _box_tops(boxes: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The ground the boxes make at (x, y): the highest top face over each point, NaN where none covers it.
    Written from the driver's convention (centre, lengths along the box's axes, rotation Ry(pitch) Rx(roll)),
    not from the writer's formulas."""
    centre, length, width, thick = boxes[:, :3], boxes[:, 3], boxes[:, 4], boxes[:, 5]
    p, r = boxes[:, 6], boxes[:, 7]
    zeros, ones = np.zeros_like(p), np.ones_like(p)
    ry = np.array([[np.cos(p), zeros, np.sin(p)], [zeros, ones, zeros], [-np.sin(p), zeros, np.cos(p)]])
    rx = np.array([[ones, zeros, zeros], [zeros, np.cos(r), -np.sin(r)], [zeros, np.sin(r), np.cos(r)]])
    rot = np.einsum("ijb,jkb->bik", ry, rx)                    # (B, 3, 3): columns the box's axes in the world
    ex, ey, n = rot[:, :, 0], rot[:, :, 1], rot[:, :, 2]
    top = centre + 0.5 * thick[:, None] * n
    dx, dy = x[:, None] - top[None, :, 0], y[:, None] - top[None, :, 1]
    z = top[None, :, 2] - (n[None, :, 0] * dx + n[None, :, 1] * dy) / n[None, :, 2]
    dz = z - top[None, :, 2]
    u = dx * ex[None, :, 0] + dy * ex[None, :, 1] + dz * ex[None, :, 2]
    v = dx * ey[None, :, 0] + dy * ey[None, :, 1] + dz * ey[None, :, 2]
    inside = (np.abs(u) <= 0.5 * length[None, :] + 1e-9) & (np.abs(v) <= 0.5 * width[None, :] + 1e-9)
    return np.where(inside.any(axis=1), np.where(inside, z, -np.inf).max(axis=1), np.nan)


def _class_d_road(length_m: float = 30.0):
    return terrain_from_block({"type": "iso8608", "road_class": "D", "waviness": 2.0, "seed": 1, "length_m": length_m,
                               "lead_in_m": 5.0, "coherence": "isotropic", "track_gauge_m": 2.159})


def test_the_box_ground_holds_the_workbench_roads_height(tmp_path):
    """Each box's top is the plane through the road's heights on its row's centre line at two stations
    0.077 m apart (half the shoe pitch), tilted to the row's mean cross slope. Where the road is the same
    across a row (outside the tracks) that is the road exactly, linear between stations as the mesh is;
    where it varies across (between the tracks), the plane leaves the quad's twist, at most |change of
    the cross slope between stations| x row width / 4; and at a crest a box's 1 mm end overlap stands
    above its neighbour by 1 mm x the change of slope. So on the track centre lines (y = +-gauge/2, an
    edge of an exact row) the ground is the road to within those, and anywhere across the road too."""
    from export_terrain import BOX_OVERLAP_M, box_rows, write_boxes

    terrain = build_for_m113(_class_d_road(), apron_m=5.0)
    write_boxes(terrain, tmp_path / "boxes.csv")
    boxes = _read_boxes(tmp_path / "boxes.csv")
    rows = box_rows(terrain)
    gauge = 2.159
    assert rows[0][0] == -3.0 and rows[-1][1] == 3.0                        # the mesh's whole width
    assert max(b - a for a, b in rows if -gauge / 2 < 0.5 * (a + b) < gauge / 2) <= 0.6 + 1e-12
    profile_slope = np.diff(terrain.z_left_m) / np.diff(terrain.x_m)
    cross = (terrain.z_left_m - terrain.z_right_m) / gauge
    twist = np.abs(np.diff(cross)).max() * 0.6 / 4
    crest = BOX_OVERLAP_M * np.abs(np.diff(profile_slope)).max()
    tolerance = twist + crest + 1e-7
    assert tolerance < 1.5e-3                                               # the road varies by +-7 cm

    rng = np.random.default_rng(3)
    x = np.concatenate([rng.uniform(0.0, terrain.length_m, 400), terrain.x_m[::5]])
    for y_track in (-gauge / 2, gauge / 2):
        ground = _box_tops(boxes, x, np.full_like(x, y_track))
        road = terrain.height(x, y_track)
        assert np.all(ground - road >= -(crest + 1e-7))       # the outer, exact row is there
        assert np.all(ground - road <= tolerance)
    y = rng.uniform(-3.0, 3.0, len(x))                        # anywhere across: the path follower wanders 1 m
    assert np.nanmax(np.abs(_box_tops(boxes, x, y) - terrain.height(x, y))) <= tolerance
    assert np.all(boxes[:, 5] == 0.5)                         # thick boxes: a shoe pad is 0.03 m


def test_the_box_ground_covers_the_apron_and_past_the_roads_end(tmp_path):
    """No gap anywhere from the back of the apron (where the vehicle settles) to 20 m past the road's end,
    across the mesh's 6 m; the apron is level at the road's start height and is one box per row."""
    from export_terrain import BOX_BEYOND_M, box_rows, write_boxes

    terrain = build_for_m113(_class_d_road(20.0), apron_m=12.0)
    write_boxes(terrain, tmp_path / "boxes.csv")
    boxes = _read_boxes(tmp_path / "boxes.csv")
    x, y = np.meshgrid(np.linspace(-12.0, terrain.length_m + BOX_BEYOND_M, 700), np.linspace(-3.0, 3.0, 13))
    ground = _box_tops(boxes, x.ravel(), y.ravel())
    assert not np.any(np.isnan(ground))
    apron = x.ravel() < 0
    np.testing.assert_allclose(ground[apron], terrain.height(0.0, y.ravel()[apron]), atol=1e-9)
    past = x.ravel() > terrain.length_m
    np.testing.assert_allclose(ground[past], terrain.height(terrain.length_m, y.ravel()[past]), atol=1e-6)
    assert np.sum(boxes[:, 3] > 10.0) == 2 * len(box_rows(terrain))   # the apron and past the end: one box a row
    outside = _box_tops(boxes, np.array([-12.5, terrain.length_m + BOX_BEYOND_M + 0.5]), np.zeros(2))
    assert np.all(np.isnan(outside))                                  # and no further: the boxes end there


def test_a_road_goes_to_the_driver_as_boxes_and_an_obstacle_stays_primitive(tmp_path, fake_driver):
    """Ground "boxes": any road the primitives cannot stand for is the box file beside ground.obj (the driver's
    --terrain boxes:FILE); flat ground and sharp obstacles stay primitives; "mesh" is the mesh always; a road
    with vertical faces has no box ground."""
    from export_terrain import ground_boxes

    road = _class_d_road(20.0)
    obj = tmp_path / "ground.obj"
    args = driver_command(Path("m113_driver"), ChronoRun(road, 3.0, duration_s=5.0, ground="boxes"), obj,
                          tmp_path / "c.csv")
    assert args[args.index("--terrain") + 1] == f"boxes:{tmp_path / 'ground_boxes.csv'}"
    mesh = driver_command(Path("m113_driver"), ChronoRun(road, 3.0, duration_s=5.0, ground="mesh"), obj, tmp_path / "c.csv")
    assert mesh[mesh.index("--terrain") + 1] == str(obj)
    flat = terrain_from_block({"type": "flat", "length_m": 40.0})
    args = driver_command(Path("m113_driver"), ChronoRun(flat, 3.0, duration_s=5.0, ground="boxes"), obj, tmp_path / "c.csv")
    assert args[args.index("--terrain") + 1] == "flat"
    wall = terrain_from_block({"type": "wall", "height_m": 0.6, "position_m": 7.0, "edge_radius_m": 0.05,
                               "length_m": 20.0})
    with pytest.raises(InputError, match="vertical faces"):
        ground_boxes(build_for_m113(wall, apron_m=5.0))

    summary = run_chrono(ChronoRun(road, 3.0, duration_s=2.0, run_up_m=10.0, ground="boxes"), tmp_path / "run",
                         fake_driver)
    assert summary["status"] == "completed"
    assert f"boxes:{tmp_path / 'run' / 'ground_boxes.csv'}" in summary["command"]
    assert len(_read_boxes(tmp_path / "run" / "ground_boxes.csv")) > 0


def test_the_steer_brake_goes_to_the_driver_only_when_asked(tmp_path):
    """--steer-brake B brakes the inner track by B x |steering|: off by default (the earlier runs' steering by
    the drive alone), given to the driver when set."""
    road = _class_d_road(20.0)
    plain = driver_command(Path("m113_driver"), ChronoRun(road, 5.0, duration_s=5.0, ground="boxes"), tmp_path / "g.obj",
                           tmp_path / "c.csv")
    assert "--steer-brake" not in plain
    braked = driver_command(Path("m113_driver"), ChronoRun(road, 5.0, duration_s=5.0, ground="boxes", steer_brake=1.0),
                            tmp_path / "g.obj", tmp_path / "c.csv")
    assert braked[braked.index("--steer-brake") + 1] == "1"
