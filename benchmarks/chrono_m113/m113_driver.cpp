// M113 straight-line driver for the workbench's cross-check against Project Chrono.
//
// Our code, written against Chrono::Vehicle's public API. It is compiled against a Chrono::Vehicle
// build (Chrono core, Chrono::Vehicle and the M113 of its vehicle models library) and links nothing
// else. It drives Chrono's own M113 (SMC contact, single-pin track shoes, every model parameter as
// the model has it) on a rigid terrain, flat or a triangle mesh (OBJ), at a constant target speed,
// and writes one CSV per run. --terrain flat with --obstacle puts one obstacle on the flat ground as
// collision primitives (Chrono's mesh ground is several times slower, and its M113 fell through the flat
// OBJ mesh at 8 m/s): half_round:H,X a half cylinder of radius H whose foot is at x = X; wall:H,X a step up
// of height H at x = X; trench:W,X,D a gap of width W and depth D whose near face is at x = X (the
// workbench's terrain fields height_m / width_m, position_m, depth_m) [m].
//
// --terrain boxes:FILE builds any road from collision boxes instead of a mesh (4-6 times faster): all the boxes of FILE as collision shapes of one fixed body (as
// RigidTerrain's tiled box patch puts its tiles on one body), in the terrain's collision family. FILE is
// a CSV with the header x_m,y_m,z_m,length_m,width_m,thickness_m,pitch_rad,roll_rad and one box a row:
// its centre in the world, its edge lengths along its own x, y, z axes and its orientation
// Ry(pitch) Rx(roll) (pitch positive nose down, roll positive right side down, as the CSV's attitude);
// the glue (export_terrain.py) writes it from the workbench's road, each box's top face on the road.
//
// Frames: Chrono's ISO vehicle frame, x forward, y left, z up, the same axes as the workbench's road
// (x along the road, y to the left, z up); metres, seconds, newtons, radians.
//
// A run: the vehicle is placed with its chassis reference point (the sprocket centres' midpoint) at
// (--start-x, 0, --start-z) in the world (the flat apron behind the road is at z = 0), settles with
// the brakes on for --settle-s, then drives from rest with a speed controller (Chrono::Vehicle's
// path follower on a straight line y = 0: a PI on throttle/brake and a proportional steering on the
// look-ahead point). The CSV's time starts when driving starts. The run ends after --distance-m
// driven (chassis reference point along x) or --duration-s of driving, whichever is given, or at
// --max-time-s, or when the model fails. With --clock-from-com-x X the duration counts from the first
// instant the chassis centre of mass reaches x = X (the start of an evaluation window), not from the
// start of driving: a vehicle that is slower or faster than its target still drives the whole window.
//
// The drive: --drive chrono (default) is Chrono's M113 powertrain (its engine, automatic transmission and
// simple driveline). --drive workbench:P,T replaces the torque the driveline puts on each sprocket by the
// workbench's drive law, so that the two engines' tracks can be compared under the same drive: each
// sprocket gets throttle x T [N m], lowered together so that the driving power summed over both sprockets
// stays within P [W], and the steering input lowers one side as Chrono's driveline does (factor 1 - |s| on
// the inner side). Chrono's brakes act as before. P and T are the workbench vehicle file's engine_power_w
// and max_sprocket_torque_nm.
//
// --steer-brake B (default 0: none) also brakes the inner side's track by B x |steering| while driving (the
// brake input of that side the larger of this and the driver's braking). Lowering the inner side's drive
// alone steers with no more than the drive torque: at the low throttle of a constant-speed run (0.13-0.2 on
// the class D road at 20 km/h) it could not hold the M113 on y = 0, which drifted off the 6 m wide road
// sideways with the inner sprocket at zero torque.
//
// CSV columns (one row per sample, --sample-hz):
//   time_s                       driving time [s]
//   ax_mps2, ay_mps2, az_mps2    driver's seat point acceleration in the chassis frame, gravity
//                                excluded (kinematic), sampled at the sample instant [m/s^2]
//   ax_avg_mps2 ...              the same averaged over the integration steps since the last sample
//                                (a box anti-alias filter) [m/s^2]
//   x_m, y_m, z_m                chassis reference point, world [m]
//   com_x_m, com_z_m             chassis centre of mass, world [m]
//   speed_mps                    chassis reference point velocity along the chassis x axis [m/s]
//   pitch_rad, roll_rad          chassis attitude, ZYX Cardan angles; pitch positive nose down,
//                                roll positive right side down (ISO 8855) [rad]
//   throttle, braking            driver inputs [-]
//   sprocket_torque_<side>_nm    driveline torque on each sprocket [N m]
//   sprocket_speed_<side>_radps  each sprocket's angular speed [rad/s] (their product summed: the power
//                                the driveline puts into the tracks, for the speed-hold comparison)
//   load_wheel<i>_<side>_n       vertical (world z) contact force on road wheel i (1 = front) of
//                                each side, from the track shoes, upward positive [N]
//
// Exit codes: 0 the run ended by distance or duration; 3 it ended at --max-time-s (vehicle held);
// 1 runtime failure (the model broke: non-finite state, track off the wheels); 2 bad arguments.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "chrono/physics/ChSystemSMC.h"
#include "chrono/solver/ChIterativeSolverVI.h"
#include "chrono_vehicle/ChVehicleDataPath.h"
#include "chrono_vehicle/driver/ChPathFollowerDriver.h"
#include "chrono_vehicle/terrain/RigidTerrain.h"
#include "chrono_vehicle/utils/ChVehiclePath.h"
#include "chrono_models/vehicle/m113/M113.h"

using namespace chrono;
using namespace chrono::vehicle;

namespace {

constexpr int EXIT_DONE = 0;
constexpr int EXIT_FAILED = 1;
constexpr int EXIT_BAD_INPUT = 2;
constexpr int EXIT_HELD = 3;

const char* USAGE =
    "usage: m113_driver --terrain FILE.obj|flat|boxes:FILE.csv --speed-mps V (--distance-m D | --duration-s T) --out FILE.csv\n"
    "                   [--step-s 5e-4] [--sample-hz 500] [--settle-s 1.0] [--start-x -20] [--start-z 0.6]\n"
    "                   [--max-time-s T] [--chassis-collision none|primitives] [--friction 0.9]\n"
    "                   [--terrain-young-pa 2e7] [--terrain-restitution 0.01] [--mesh-sweep-m 0] [--threads 1]\n"
    "                   [--speed-gains KP,KI,KD] [--clock-from-com-x X] [--obstacle KIND:A,B[,C]]\n"
    "                   [--drive chrono|workbench:P_W,T_NM] [--steer-brake 0] [--quiet]\n";

/// One collision box of the ground (--terrain boxes:FILE): centre, edge lengths, orientation Ry(pitch) Rx(roll).
struct GroundBox {
    ChVector3d centre, lengths;
    double pitch, roll;
};

/// Run options, all in SI units.
struct Options {
    std::string terrain;
    std::vector<GroundBox> ground_boxes;  // --terrain boxes:FILE; empty otherwise
    std::string obstacle_kind;      // --obstacle KIND:... on the flat patch; empty: none
    std::vector<double> obstacle;   // its numbers [m]
    bool workbench_drive = false;   // --drive workbench:P,T
    double steer_brake = 0;         // --steer-brake B: inner-side braking B x |steering|
    double drive_power_w = 0, drive_torque_nm = 0;
    std::string out;
    double speed_mps = -1;
    double distance_m = -1;
    double duration_s = -1;
    double step_s = 5e-4;
    double sample_hz = 500;
    double settle_s = 1.0;
    double start_x_m = -20;
    double start_z_m = 0.6;  // the track built at design: its lowest shoe face 0.58 m below the reference point
    double max_time_s = -1;
    bool clock_from_com = false;  // --clock-from-com-x given: the duration counts from the CoM at x = clock_com_x_m
    double clock_com_x_m = 0;
    std::string chassis_collision = "primitives";
    double friction = 0.9;
    double terrain_young_pa = 2e7;
    double terrain_restitution = 0.01;
    double mesh_sweep_m = 0.0;  // the mesh ground's collision sweep radius (RigidTerrain::AddPatch) [m]
    int threads = 1;
    double kp = 0.6, ki = 0.3, kd = 0.0;
    bool quiet = false;
};

[[noreturn]] void bad_input(const std::string& message) {
    std::cerr << "m113_driver: " << message << "\n" << USAGE;
    std::exit(EXIT_BAD_INPUT);
}

double parse_number(const std::string& name, const std::string& text) {
    char* end = nullptr;
    double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(value))
        bad_input(name + ": not a number: '" + text + "'");
    return value;
}

/// The boxes of a --terrain boxes:FILE CSV (see the header comment); bad_input on a malformed file.
std::vector<GroundBox> read_ground_boxes(const std::string& path) {
    std::ifstream in(path);
    if (!in)
        bad_input("--terrain boxes: cannot read " + path);
    const std::string header = "x_m,y_m,z_m,length_m,width_m,thickness_m,pitch_rad,roll_rad";
    std::string line;
    if (!std::getline(in, line) || line.substr(0, header.size()) != header)
        bad_input("--terrain boxes: " + path + " must start with the header " + header);
    std::vector<GroundBox> boxes;
    for (int row = 2; std::getline(in, line); row++) {
        if (line.empty())
            continue;
        std::stringstream ss(line);
        std::string part;
        std::vector<double> v;
        while (std::getline(ss, part, ','))
            v.push_back(parse_number(path + " row " + std::to_string(row), part));
        if (v.size() != 8 || !(v[3] > 0 && v[4] > 0 && v[5] > 0))
            bad_input("--terrain boxes: " + path + " row " + std::to_string(row) +
                      ": expected 8 numbers with positive lengths");
        boxes.push_back({ChVector3d(v[0], v[1], v[2]), ChVector3d(v[3], v[4], v[5]), v[6], v[7]});
    }
    if (boxes.empty())
        bad_input("--terrain boxes: " + path + " holds no box");
    return boxes;
}

Options parse_options(int argc, char* argv[]) {
    Options o;
    std::map<std::string, std::string> given;
    for (int i = 1; i < argc; i++) {
        std::string key = argv[i];
        if (key == "--quiet") {
            o.quiet = true;
            continue;
        }
        if (key == "--help" || key == "-h") {
            std::cout << USAGE;
            std::exit(EXIT_DONE);
        }
        if (key.rfind("--", 0) != 0 || i + 1 >= argc)
            bad_input("expected --option value, got '" + key + "'");
        given[key] = argv[++i];
    }
    auto take = [&](const std::string& key, double& into, bool positive) {
        auto it = given.find(key);
        if (it == given.end())
            return;
        into = parse_number(key, it->second);
        if (positive && !(into > 0))
            bad_input(key + " must be positive, not " + it->second);
        given.erase(it);
    };
    auto take_text = [&](const std::string& key, std::string& into) {
        auto it = given.find(key);
        if (it == given.end())
            return;
        into = it->second;
        given.erase(it);
    };
    take_text("--terrain", o.terrain);
    take_text("--out", o.out);
    take("--speed-mps", o.speed_mps, true);
    take("--distance-m", o.distance_m, true);
    take("--duration-s", o.duration_s, true);
    take("--step-s", o.step_s, true);
    take("--sample-hz", o.sample_hz, true);
    take("--settle-s", o.settle_s, false);
    take("--start-x", o.start_x_m, false);
    take("--start-z", o.start_z_m, true);
    take("--max-time-s", o.max_time_s, true);
    if (given.count("--clock-from-com-x")) {
        take("--clock-from-com-x", o.clock_com_x_m, false);
        o.clock_from_com = true;
    }
    take_text("--chassis-collision", o.chassis_collision);
    std::string obstacle;
    take_text("--obstacle", obstacle);
    if (!obstacle.empty()) {
        auto colon = obstacle.find(':');
        o.obstacle_kind = obstacle.substr(0, colon);
        std::stringstream ss(colon == std::string::npos ? "" : obstacle.substr(colon + 1));
        std::string part;
        while (std::getline(ss, part, ','))
            o.obstacle.push_back(parse_number("--obstacle", part));
        const size_t need = o.obstacle_kind == "trench" ? 3 : 2;
        if ((o.obstacle_kind != "half_round" && o.obstacle_kind != "wall" && o.obstacle_kind != "trench") ||
            o.obstacle.size() != need)
            bad_input("--obstacle must be half_round:H,X, wall:H,X or trench:W,X,D, not '" + obstacle + "'");
        if (!(o.obstacle[0] > 0) || (need == 3 && !(o.obstacle[2] > 0)))
            bad_input("--obstacle sizes must be positive: '" + obstacle + "'");
    }
    std::string drive = "chrono";
    take_text("--drive", drive);
    if (drive.rfind("workbench:", 0) == 0) {
        std::stringstream parts(drive.substr(10));
        std::string part;
        std::vector<double> values;
        while (std::getline(parts, part, ','))
            values.push_back(parse_number("--drive", part));
        if (values.size() != 2 || values[0] <= 0 || values[1] <= 0)
            bad_input("--drive workbench needs a positive power and torque P_W,T_NM, not '" + drive + "'");
        o.workbench_drive = true;
        o.drive_power_w = values[0];
        o.drive_torque_nm = values[1];
    } else if (drive != "chrono") {
        bad_input("--drive must be chrono or workbench:P_W,T_NM, not '" + drive + "'");
    }
    take("--steer-brake", o.steer_brake, false);
    if (o.steer_brake < 0 || o.steer_brake > 1)
        bad_input("--steer-brake must be between 0 and 1");
    take("--friction", o.friction, true);
    take("--terrain-young-pa", o.terrain_young_pa, true);
    take("--terrain-restitution", o.terrain_restitution, true);
    take("--mesh-sweep-m", o.mesh_sweep_m, false);
    double threads = o.threads;
    take("--threads", threads, true);
    o.threads = static_cast<int>(threads);
    std::string gains;
    take_text("--speed-gains", gains);
    if (!gains.empty()) {
        std::stringstream ss(gains);
        std::string part;
        std::vector<double> k;
        while (std::getline(ss, part, ','))
            k.push_back(parse_number("--speed-gains", part));
        if (k.size() != 3)
            bad_input("--speed-gains needs three numbers KP,KI,KD, not '" + gains + "'");
        o.kp = k[0], o.ki = k[1], o.kd = k[2];
    }
    if (!given.empty())
        bad_input("unknown option " + given.begin()->first);
    if (o.terrain.empty())
        bad_input("--terrain is required (an OBJ file or 'flat')");
    if (o.out.empty())
        bad_input("--out is required");
    if (o.speed_mps <= 0)
        bad_input("--speed-mps is required");
    if ((o.distance_m > 0) == (o.duration_s > 0))
        bad_input("give exactly one of --distance-m and --duration-s");
    if (o.settle_s < 0)
        bad_input("--settle-s must not be negative");
    if (o.clock_from_com && !(o.duration_s > 0))
        bad_input("--clock-from-com-x needs --duration-s");
    if (o.chassis_collision != "none" && o.chassis_collision != "primitives")
        bad_input("--chassis-collision must be none or primitives, not " + o.chassis_collision);
    if (o.terrain_restitution > 1)
        bad_input("--terrain-restitution must be at most 1");
    if (o.mesh_sweep_m < 0)
        bad_input("--mesh-sweep-m must not be negative");
    double ratio = 1.0 / (o.sample_hz * o.step_s);
    if (std::abs(ratio - std::round(ratio)) > 1e-6 || std::round(ratio) < 1)
        bad_input("--sample-hz must divide the step rate 1/--step-s into whole steps");
    if (!o.obstacle_kind.empty() && o.terrain != "flat")
        bad_input("--obstacle needs --terrain flat");
    if (o.terrain.rfind("boxes:", 0) == 0) {
        o.ground_boxes = read_ground_boxes(o.terrain.substr(6));
    } else if (o.terrain != "flat") {
        std::ifstream probe(o.terrain);
        if (!probe)
            bad_input("--terrain: cannot read " + o.terrain);
    }
    return o;
}

/// Pitch (positive nose down) and roll (positive right side down) of a rotation, ZYX Cardan angles [rad].
void pitch_roll(const ChMatrix33<>& R, double& pitch, double& roll) {
    pitch = std::asin(std::max(-1.0, std::min(1.0, -R(2, 0))));
    roll = std::atan2(R(2, 1), R(2, 2));
}

/// True if any track shoe has left its track sideways (more than 0.3 m from its start line in the chassis
/// frame) or any body state is non-finite: the model is no longer valid.
bool model_broken(ChTrackedVehicle& vehicle, const double lateral0[2]) {
    auto chassis = vehicle.GetChassisBody();
    for (int side = 0; side < 2; side++) {
        auto track = vehicle.GetTrackAssembly(static_cast<VehicleSide>(side));
        for (size_t i = 0; i < track->GetNumTrackShoes(); i++) {
            const ChVector3d& p = track->GetTrackShoePos(i);
            if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
                return true;
            ChVector3d local = chassis->GetFrameRefToAbs().TransformPointParentToLocal(p);
            if (std::abs(local.y() - lateral0[side]) > 0.3)
                return true;
        }
    }
    return false;
}

/// The workbench's drive law on the sprockets (see --drive): replaces the driveline's sprocket torques.
void apply_workbench_drive(ChTrackedVehicle& vehicle, const DriverInputs& inputs, const Options& o) {
    auto driveline = vehicle.GetDriveline();
    const double omega[2] = {driveline->GetSprocketSpeed(LEFT), driveline->GetSprocketSpeed(RIGHT)};
    const double s = inputs.m_steering;
    const double factor[2] = {s > 0 ? 1 - s : 1.0, s < 0 ? 1 + s : 1.0};
    double common = inputs.m_throttle * o.drive_torque_nm;
    double power = 0;
    for (int side = 0; side < 2; side++)
        power += std::max(common * factor[side] * omega[side], 0.0);
    if (power > o.drive_power_w)
        common *= o.drive_power_w / power;
    for (int side = 0; side < 2; side++)
        vehicle.GetTrackAssembly(static_cast<VehicleSide>(side))->GetSprocket()->GetAxle()->SetAppliedLoad(
            -common * factor[side]);
}

}  // namespace

int main(int argc, char* argv[]) {
    Options o = parse_options(argc, argv);

    // The vehicle: Chrono's M113 with its own parameters; only the solver-level choices are ours.
    m113::M113 m113;
    m113.SetContactMethod(ChContactMethod::SMC);
    m113.SetCollisionSystemType(ChCollisionSystem::Type::BULLET);
    m113.SetTrackShoeType(TrackShoeType::SINGLE_PIN);
    m113.SetChassisCollisionType(o.chassis_collision == "primitives" ? CollisionType::PRIMITIVES : CollisionType::NONE);
    m113.SetInitPosition(ChCoordsys<>(ChVector3d(o.start_x_m, 0, o.start_z_m), QUNIT));
    m113.Initialize();
    auto& vehicle = m113.GetVehicle();
    ChSystem* sys = m113.GetSystem();
    sys->SetNumThreads(o.threads, o.threads, o.threads);

    // The ground: rigid, flat (a box patch), the road's collision boxes or the exported mesh.
    auto ground_material = chrono_types::make_shared<ChContactMaterialSMC>();
    ground_material->SetFriction(static_cast<float>(o.friction));
    ground_material->SetRestitution(static_cast<float>(o.terrain_restitution));
    ground_material->SetYoungModulus(static_cast<float>(o.terrain_young_pa));
    RigidTerrain terrain(sys);
    const double half_length = 2000.0, road_width = 20.0;
    // a box patch with its top face at height z from x0 to x1 [m]
    auto box = [&](double x0, double x1, double z, double thickness) {
        terrain.AddPatch(ground_material, ChCoordsys<>(ChVector3d(0.5 * (x0 + x1), 0, z), QUNIT), x1 - x0, road_width,
                         thickness, false, 1.0, false);
    };
    std::shared_ptr<ChBody> box_ground;
    if (!o.ground_boxes.empty()) {
        // one fixed body holding every box, in RigidTerrain's collision family (14) with collisions inside it off
        box_ground = chrono_types::make_shared<ChBody>();
        box_ground->SetName("ground_boxes");
        box_ground->SetFixed(true);
        box_ground->EnableCollision(true);
        for (const auto& b : o.ground_boxes)
            box_ground->AddCollisionShape(
                chrono_types::make_shared<ChCollisionShapeBox>(ground_material, b.lengths.x(), b.lengths.y(),
                                                               b.lengths.z()),
                ChFrame<>(b.centre, QuatFromAngleY(b.pitch) * QuatFromAngleX(b.roll)));
        box_ground->GetCollisionModel()->SetFamily(14);
        box_ground->GetCollisionModel()->DisallowCollisionsWith(14);
        sys->AddBody(box_ground);
    } else if (o.terrain != "flat") {
        terrain.AddPatch(ground_material, CSYSNORM, o.terrain, true, o.mesh_sweep_m, false);
    } else if (o.obstacle_kind == "trench") {
        const double w = o.obstacle[0], x = o.obstacle[1], depth = o.obstacle[2];
        // the banks reach down to the floor: 1 m thick banks left a slot between them and the floor of a
        // 2 m deep trench, through which the M113 nosed under the far bank and fell out of the world
        box(-half_length, x, 0.0, depth + 1.0);
        box(x + w, half_length, 0.0, depth + 1.0);
        box(x - 0.5, x + w + 0.5, -depth, 1.0);  // the floor, under both edges
    } else {
        box(-half_length, half_length, 0.0, 1.0);
        if (o.obstacle_kind == "wall")
            box(o.obstacle[1], half_length, o.obstacle[0], o.obstacle[0] + 1.0);
    }
    terrain.Initialize();
    if (o.obstacle_kind == "half_round") {
        // a fixed cylinder across the road, axis along y, centre on the ground (its lower half in the patch)
        const double r = o.obstacle[0], x = o.obstacle[1] + r;
        auto bump = chrono_types::make_shared<ChBody>();
        bump->SetFixed(true);
        bump->SetPos(ChVector3d(x, 0, 0));
        bump->AddCollisionShape(chrono_types::make_shared<ChCollisionShapeCylinder>(ground_material, r, road_width),
                                ChFrame<>(ChVector3d(0, 0, 0), QuatFromAngleX(CH_PI_2)));
        bump->EnableCollision(true);
        sys->AddBody(bump);
    }

    // Implicit Euler (linearised) with Chrono's Barzilai-Borwein solver, as Chrono's M113 demo runs SMC.
    sys->SetSolverType(ChSolver::Type::BARZILAIBORWEIN);
    if (auto vi = std::dynamic_pointer_cast<ChIterativeSolverVI>(sys->GetSolver())) {
        vi->SetMaxIterations(100);
        vi->SetOmega(0.8);
        vi->SetSharpnessLambda(1.0);
    }
    sys->SetTimestepperType(ChTimestepper::Type::EULER_IMPLICIT_LINEARIZED);

    // The speed controller on a straight line y = 0.
    auto path = StraightLinePath(ChVector3d(o.start_x_m - 10, 0, 0), ChVector3d(o.start_x_m + 20000, 0, 0), 1);
    ChPathFollowerDriver driver(vehicle, path, "straight", o.speed_mps);
    driver.GetSteeringController().SetLookAheadDistance(5.0);
    driver.GetSteeringController().SetGains(0.5, 0, 0);
    driver.GetSpeedController().SetGains(o.kp, o.ki, o.kd);
    driver.Initialize();

    std::ofstream csv(o.out);
    if (!csv)
        bad_input("--out: cannot write " + o.out);
    const size_t wheels = vehicle.GetTrackAssembly(LEFT)->GetNumTrackSuspensions();
    csv << "time_s,ax_mps2,ay_mps2,az_mps2,ax_avg_mps2,ay_avg_mps2,az_avg_mps2,x_m,y_m,z_m,com_x_m,com_z_m,"
           "speed_mps,pitch_rad,roll_rad,throttle,braking,sprocket_torque_left_nm,sprocket_torque_right_nm,"
           "sprocket_speed_left_radps,sprocket_speed_right_radps";
    for (const char* side : {"left", "right"})
        for (size_t i = 1; i <= wheels; i++)
            csv << ",load_wheel" << i << "_" << side << "_n";
    csv << "\n" << std::setprecision(9);

    const ChVector3d driver_point = vehicle.GetChassis()->GetLocalDriverCoordsys().pos;
    const int steps_per_sample = static_cast<int>(std::lround(1.0 / (o.sample_hz * o.step_s)));
    double lateral0[2];
    for (int side = 0; side < 2; side++) {
        auto track = vehicle.GetTrackAssembly(static_cast<VehicleSide>(side));
        lateral0[side] = vehicle.GetChassisBody()->GetFrameRefToAbs()
                             .TransformPointParentToLocal(track->GetTrackShoePos(0)).y();
    }

    if (!o.quiet)
        std::cout << "M113 (Chrono " << CHRONO_VERSION << "): mass " << vehicle.GetMass() << " kg, "
                  << vehicle.GetNumTrackShoes(LEFT) << "+" << vehicle.GetNumTrackShoes(RIGHT) << " shoes, step "
                  << o.step_s << " s, driver point (" << driver_point.x() << ", " << driver_point.y() << ", "
                  << driver_point.z() << ") m in the chassis frame; drive "
                  << (o.workbench_drive ? "workbench (" + std::to_string(o.drive_power_w) + " W, " +
                                              std::to_string(o.drive_torque_nm) + " N m a sprocket)"
                                        : std::string("Chrono's powertrain"))
                  << std::endl;
    if (!o.quiet && box_ground)
        std::cout << "ground: " << o.ground_boxes.size() << " collision boxes on one fixed body" << std::endl;

    auto wall_start = std::chrono::steady_clock::now();
    double settle_wall_s = 0;
    bool driving = o.settle_s <= 0;
    double drive_t0 = 0, drive_x0 = o.start_x_m;
    ChVector3d acc_sum(0);
    int acc_count = 0;
    long step = 0;
    int exit_code = EXIT_DONE;
    std::string end_reason = "distance/duration reached";
    double max_x = -1e300;
    double clock_t0 = -1;  // when the duration's clock started (driving time) [s]; -1 not yet

    while (true) {
        double t = sys->GetChTime();
        if (!driving && t >= o.settle_s - 1e-12) {
            driving = true;
            drive_t0 = t;
            drive_x0 = vehicle.GetPos().x();
            settle_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
            if (!o.quiet)
                std::cout << "settled: chassis reference z " << vehicle.GetPos().z() << " m, CoM z "
                          << vehicle.GetChassisBody()->GetPos().z() << " m at x " << drive_x0 << " m" << std::endl;
            step = 0;
        }
        if (driving) {
            double drive_t = t - drive_t0;
            double driven = vehicle.GetPos().x() - drive_x0;
            if (clock_t0 < 0 && (!o.clock_from_com || vehicle.GetChassisBody()->GetPos().x() >= o.clock_com_x_m))
                clock_t0 = drive_t;
            if ((o.distance_m > 0 && driven >= o.distance_m) ||
                (o.duration_s > 0 && clock_t0 >= 0 && drive_t - clock_t0 >= o.duration_s - 1e-9))
                break;
            if (o.max_time_s > 0 && drive_t >= o.max_time_s - 1e-9) {
                exit_code = EXIT_HELD;
                end_reason = "max time reached";
                break;
            }
        }

        DriverInputs inputs = driver.GetInputs();
        if (!driving) {
            inputs.m_throttle = 0;
            inputs.m_braking = 1;
            inputs.m_steering = 0;
        }

        if (driving && step % steps_per_sample == 0) {
            const ChMatrix33<>& R = vehicle.GetChassisBody()->GetFrameRefToAbs().GetRotMat();
            double pitch, roll;
            pitch_roll(R, pitch, roll);
            ChVector3d a = vehicle.GetPointAcceleration(driver_point);
            ChVector3d a_avg = acc_count > 0 ? acc_sum / acc_count : a;
            acc_sum = ChVector3d(0);
            acc_count = 0;
            const ChVector3d& p = vehicle.GetPos();
            const ChVector3d& com = vehicle.GetChassisBody()->GetPos();
            max_x = std::max(max_x, p.x());
            csv << (t - drive_t0) << "," << a.x() << "," << a.y() << "," << a.z() << "," << a_avg.x() << ","
                << a_avg.y() << "," << a_avg.z() << "," << p.x() << "," << p.y() << "," << p.z() << "," << com.x()
                << "," << com.z() << "," << vehicle.GetSpeed() << "," << pitch << "," << roll << ","
                << inputs.m_throttle << "," << inputs.m_braking;
            auto driveline = vehicle.GetDriveline();
            csv << "," << driveline->GetSprocketTorque(LEFT) << "," << driveline->GetSprocketTorque(RIGHT) << ","
                << driveline->GetSprocketSpeed(LEFT) << "," << driveline->GetSprocketSpeed(RIGHT);
            for (int side = 0; side < 2; side++) {
                auto track = vehicle.GetTrackAssembly(static_cast<VehicleSide>(side));
                for (size_t i = 0; i < wheels; i++) {
                    auto body = track->GetTrackSuspension(i)->GetWheelBody();
                    csv << "," << sys->GetContactContainer()->GetContactableForce(body.get()).z();
                }
            }
            csv << "\n";
        }

        if (driving)
            driver.Synchronize(t);  // the controller's integrator starts with driving, not during settling
        terrain.Synchronize(t);
        m113.Synchronize(t, inputs);
        if (o.workbench_drive)
            apply_workbench_drive(vehicle, inputs, o);
        if (driving && o.steer_brake > 0 && inputs.m_steering != 0) {
            // the inner side: left on a left turn (steering positive), right on a right turn
            const VehicleSide inner = inputs.m_steering > 0 ? LEFT : RIGHT;
            vehicle.GetTrackAssembly(inner)->GetBrake()->Synchronize(
                t, std::max(inputs.m_braking, o.steer_brake * std::abs(inputs.m_steering)));
        }
        if (driving)
            driver.Advance(o.step_s);
        terrain.Advance(o.step_s);
        m113.Advance(o.step_s);
        step++;
        if (driving) {
            acc_sum += vehicle.GetPointAcceleration(driver_point);
            acc_count++;
        }

        if (step % 200 == 0 && model_broken(vehicle, lateral0)) {
            exit_code = EXIT_FAILED;
            end_reason = "model broke (non-finite state or a track shoe off its track)";
            break;
        }
    }
    csv.close();

    double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    double sim_s = sys->GetChTime();
    double drive_s = sim_s - drive_t0;
    double drive_wall_s = wall_s - settle_wall_s;
    std::cout << std::setprecision(6) << "end: " << end_reason << "; driving " << drive_s << " s, "
              << vehicle.GetPos().x() - drive_x0 << " m, final x " << vehicle.GetPos().x() << " m, max x " << max_x
              << " m, speed " << vehicle.GetSpeed() << " m/s" << std::endl;
    std::cout << "wall time: " << wall_s << " s for " << sim_s << " s simulated (settling included): "
              << wall_s / sim_s << " s per simulated s; driving alone " << (drive_s > 0 ? drive_wall_s / drive_s : 0)
              << " s per simulated s" << std::endl;
    return exit_code;
}
