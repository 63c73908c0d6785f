# yaml-language-server: $schema=../../schemas/vehicle.schema.json
# The M113 armoured personnel carrier, from public data: Project Chrono's M113 model (single-pin track;
# src/chrono_models/vehicle/m113/*.cpp and data/vehicle/M113/*.json, which cite Wallin et al. 2013,
# Nonlinear Dynamics 74(3), and Afonso 1989) and the published specifications (about 12 t, 5 road
# wheels a side, front sprocket, rear idler, no support rollers, 0.154 m shoe pitch, trench about
# 1.68 m, vertical obstacle about 0.61 m). Hull frame: origin at the hull (Chrono: chassis) centre of
# mass, x forward, y left, z up; left side given, right side mirrored. Chrono's positions are in its
# chassis reference frame (origin level with the sprocket axle); its chassis CoM is at (-2.006, 0,
# 0.406) there, so a Chrono point (x, z) is (x + 2.006, z - 0.406) here. Each value says where it comes
# from: [published: ...] (Chrono's model files or the published specifications), [derived] (with the
# derivation), [assumed] (with the reason).
name: m113
description: >-
  M113 APC as modelled in Project Chrono (single-pin track): 7.8 t hull, five dual road wheels a side
  on torsion-bar trailing arms (rotary damping on every arm, shock absorbers on stations 1, 2 and 5
  only), front drive sprocket with 10 teeth, rear idler on a preloaded tensioner, no support rollers,
  63 shoes of 0.154 m pitch a side; 11.3 t in all, 151 bodies.
hull:
  mass_kg: 7819.24               # [published: Chrono M113_Chassis m_body_mass]
  inertia_kgm2: [13983.08, 27287.61, 28805.57]  # [published: Chrono M113_Chassis m_body_inertiaXX]
  length_m: 4.384                # [derived] Chrono's collision belly: from its rear end x = -4.17 to the top
                                 # of the front plate x = 0.214 (chassis frame), 4.384 m
  centre_x_m: 0.028              # [derived] mid-length (-4.17 + 0.214) / 2 = -1.978 in Chrono's frame, + 2.006
  width_m: 1.70                  # [published: Chrono M113_Chassis belly width 1.70 m]
  belly_z_m: -0.549              # [published: Chrono belly bottom z = -0.143 (chassis frame)] -0.143 - 0.406;
                                 # 0.437 m above the ground at the design position (published: 0.43 m clearance)
  nose_top_z_m: -0.063           # [published: Chrono belly front plate top, point C z = 0.343] 0.343 - 0.406
  glacis_bottom_x_m: 2.047       # [published: Chrono belly front plate foot, point B x = 0.041] 0.041 + 2.006
  contact_sphere_radius_m: 0.1   # [assumed] as the reference vehicle (Chrono's hull collides as these two boxes
                                 # only when asked, CollisionType PRIMITIVES; by default not at all)
  contact_sphere_spacing_m: 0.5  # [assumed] as the reference vehicle
  glacis_sphere_spacing_m: 0.1   # [assumed] as the reference vehicle: overlapping spheres, a closed plate
  belly_row_spacing_m: 0.1       # [assumed] as the reference vehicle: overlapping rows along the belly, a closed belly
suspension:
  torsion_bar_stiffness_nmprad: 2.5e4  # [published: Chrono M113_Suspension m_torsion_k]
  arm_length_m: 0.3176           # [derived] Chrono ARM_CHASSIS - ARM_WHEEL = (0.288, 0.134): sqrt(0.288^2 + 0.134^2)
  arm_mass_kg: 75.26             # [published: Chrono M113_Suspension m_arm_mass]
  static_arm_angle_deg: 24.95    # [derived] Chrono's assembly position of the arm: atan(0.134 / 0.288) below the
                                 # horizontal (Chrono builds the vehicle there and lets it settle, as the model does)
  installation_angle_deg: 47.87  # [derived] Chrono's torsion preload m_torsion_t = -1e4 N m at the assembly
                                 # position (free angle 0): 24.95 deg + 1e4 / 2.5e4 rad = 24.95 + 22.92 deg
  damper_nmsprad: [506.3, 506.3, 500.0, 500.0, 506.3]  # [derived] Chrono's rotary damping m_torsion_c = 500 N m s/rad
                                 # on every arm, plus its linear shocks (m_shock_c = 100 N s/m, stations 1, 2, 5
                                 # only: "Has Shock") reduced to the pivot: 100 x (0.2507 m lever)^2 = 6.3 N m s/rad
  design_travel_m: 0.20          # [assumed] Chrono's model has no bump stop; the stop 0.20 m above the design
                                 # position (arm 12 deg above the horizontal) is beyond where the rising wheel meets
                                 # the track's top run (about 0.09 m), so the track limits the travel, as in Chrono
  bump_stop_lever_m: 0.15        # [assumed] reference vehicle's lever scaled with the arm length (0.2 x 0.32 / 0.45)
  bump_stop_radius_m: 0.03       # [assumed] as the reference vehicle
  bump_stop_stiffness_npm: 5.0e7 # [assumed] as the reference vehicle
  bump_stop_restitution: 0.5     # [assumed] as the reference vehicle (elastomer stop)
  arm_crank_m: 0.0295            # [derived] Chrono's arm joins the wheel and the hull 0.12 m inboard of the wheel
                                 # plane: 0.12 - gap / 2 - disc width = 0.12 - 0.0255 - 0.065
road_wheels:
  count: 5                       # [published: five road wheels a side; Chrono m_suspensions.resize(5)]
  radius_m: 0.305                # [published: Chrono M113_RoadWheel m_wheel_radius]
  mass_kg: 35.56                 # [published: Chrono M113_RoadWheel m_wheel_mass]
  disc_width_m: 0.065            # [derived] Chrono's double wheel: total width 0.181 m, gap 0.051 m: (0.181 - 0.051) / 2
  gap_m: 0.051                   # [published: Chrono M113_RoadWheel m_wheel_gap]
  x_m: [1.351, 0.684, 0.017, -0.65, -1.316]  # [published: Chrono m_susp_locs_L x = -0.655, -1.322, -1.989, -2.656,
                                 # -3.322] + 2.006 (left side; Chrono's right side is 0.085 m further back)
  z_m: -0.621                    # [published: Chrono m_susp_locs_L z = -0.215] - 0.406
sprocket:
  x_m: 2.006                     # [published: Chrono m_sprocket_loc (0, 0, 0)] + 2.006: the front sprocket
  z_m: -0.406                    # [published: Chrono m_sprocket_loc] 0 - 0.406; axle 0.58 m above the ground
  teeth: 10                      # [published: Chrono M113_SprocketSinglePin m_num_teeth]; pitch radius 0.249 m
                                 # (Chrono's assembly radius 0.245 m)
  mass_kg: 27.68                 # [published: Chrono M113_SprocketSinglePin m_gear_mass]
  tooth_radius_m: 0.059          # [derived] pin-tooth gap 4 mm at the pitch circle as the reference vehicle:
                                 # 2 x 0.2492 x sin(9 deg) - 0.015 - 0.004 (Chrono's teeth are arc profiles)
  tooth_tip_height_m: 0.05       # [assumed] as the reference vehicle: tall teeth keep the pins from riding over
  hub_clearance_m: 0.003         # [assumed] as the reference vehicle
  tooth_tip_radius_ratio: 0.8    # [assumed] as the reference vehicle
  hub_friction: 0.0              # [derived] the hub rim seats the track where Chrono's gear profile seats the pins
                                 # (M113_SprocketSinglePin: the shoes meet the sprocket by their pin cylinders only,
                                 # nothing bears on their pads); our pin/tooth law has no friction, so neither has
                                 # the seat. With the wheels' 0.4 the shoes' creep on the hub took 67 kW at 7.7 m/s
                                 # (benchmarks/RESULTS.md, "Model 0.8.0")
idler:
  radius_m: 0.255                # [published: Chrono M113_IdlerWheel m_wheel_radius]
  mass_kg: 35.76                 # [derived] Chrono's idler wheel 25.76 kg + its carrier 10 kg (one body here)
  disc_width_m: 0.065            # [derived] as the road wheels: (0.181 - 0.051) / 2
  gap_m: 0.051                   # [published: Chrono M113_IdlerWheel m_wheel_gap]
  x_m: -1.944                    # [published: Chrono m_idler_loc x = -3.95] + 2.006: the rear idler; the loop
                                 # closure of 63 shoes puts it at -1.964 (2 cm further back)
  z_m: -0.526                    # [published: Chrono m_idler_loc z = -0.12] - 0.406
  mount: carrier                 # [published: Chrono M113_Idler is a ChTranslationalIdler: a carrier on a prismatic
                                 # joint along the chassis x, pitch 0]
  tensioner_stiffness_npm: 1.0e6 # [published: Chrono M113_Idler m_tensioner_k]
  tensioner_preload_n: 2.501e5   # [derived] Chrono's tensioner force f + k (l0 - l) with f = 2e4 N, free length
                                 # l0 = 0.75 m, assembled length 0.5 m plus the 0.0199 m the loop closure moves the
                                 # idler back: 2e4 + 1e6 x (0.75 - 0.5199) N (Chrono pushes with 0.27 MN at 0.5 m)
  tensioner_damping_nspm: 1.4e4  # [published: Chrono M113_Idler m_tensioner_c]
track:
  shoes: 63                      # [published: Chrono num_shoes = 63 (left; 64 on its right side)]
  pitch_m: 0.154                 # [published: Chrono M113_TrackShoeSinglePin m_shoe_pitch; published 0.154 m]
  width_m: 0.38                  # [published: Chrono's shoe boxes span +-0.1896 m; published 381 mm (15 in)]
  mass_kg: 18.02                 # [published: Chrono M113_TrackShoeSinglePin m_shoe_mass]
  inertia_kgm2: [0.22, 0.04, 0.25]  # [published: Chrono M113_TrackShoeSinglePin m_shoe_inertia]
  pad_radius_m: 0.03             # [published: Chrono's pad boxes: ground face 0.03 m below, wheel face 0.03 m
                                 # above the pin line]
  pads_per_lane: 2               # [assumed] as the reference vehicle
  horn_radius_m: 0.0057          # [derived] Chrono's guide pin is 0.0114 m wide in the 0.051 m gap: half its
                                 # width, the same 0.0198 m lateral play
  horn_height_m: 0.0525          # [derived] Chrono's guide pin reaches 0.075 m above the pin line: the middle of
                                 # its part above the wheel face (0.03 + 0.075) / 2
  pin_radius_m: 0.015            # [published: Chrono m_cyl_radius, the shoe's sprocket contact cylinders]
  pin_lateral_m: 0.15            # [derived] teeth clear of the pad lanes: lane 0.058 + pad 0.03 + tooth 0.059 =
                                 # 0.147 m (Chrono's gear profiles are 0.225 m apart, its cylinders span 0.048-0.143 m)
  lane_lateral_m: 0.058          # [derived] Chrono's double wheel: discs at +-(0.181 + 0.051) / 4
  gauge_m: 2.159                 # [published: Chrono M113_Vehicle track_offset 1.0795 m a side]
  pin_stiffness_npm: 3.5e7       # [published: Chrono M113_TrackAssemblySinglePin's optional track bushings K_lin; its
                                 # default pins are rigid joints] Runs at 1/12000 s, as scenarios/m113/ set it (shoe
                                 # pitch h omega 2.15 at 1/3000 s, 1.07 at 1/6000 s, where the contact forces on the
                                 # sprocket still swung by 190 kN from one step to the next under the track's tension;
                                 # none at 1/12000 s). At the reference vehicle's 1e7 N/m the
                                 # tensioner's 120 kN stretched each pin 12 mm, and that stretch energy (720 J a pin),
                                 # let go as the sprocket's teeth take the tension, cost 35 kN of track resistance at
                                 # 3 m/s (1.6e8 N/m: 14 kN; Chrono's rigid pins about 11 kN; benchmarks/RESULTS.md)
  pin_damping_nspm: 3386.0       # [derived] the reference vehicle's pin damping ratio 0.067 on an 18.02 kg shoe:
                                 # 0.0674 x 2 sqrt(3.5e7 x 18.02) (1810 N s/m at 1e7 N/m)
  pin_tilt_stiffness_nmprad: 2.0e5  # [assumed] as the reference vehicle
  pin_tilt_damping_nmsprad: 50.0 # [assumed] as the reference vehicle
  pin_bend_stiffness_nmprad: 0.0 # [published: Chrono's shoes turn freely on their pins by default
                                 # (m_use_track_RSDA false); its optional RSDA would add 1000 N m/rad]
  pin_bend_damping_nmsprad: 0.0  # [published: as the stiffness, Chrono's default has no RSDA] (its optional c = 10
                                 # N m s/rad, kept in model 0.6.0, cost 3-4 kN of track resistance at 7.5 m/s: the
                                 # shoes turn 36 deg on and off each wheel and sprocket)
bushings:
  translational_stiffness_npm: 3.5e7  # [published: Chrono's optional M113 suspension bushings K_lin] (the reference
                                      # vehicle's 1e8 N/m rocks the 75 kg arm at h omega 2.5 at 1/3000 s)
  translational_damping_nspm: 3.5e3   # [derived] the reference vehicle's damping over stiffness, 1e-4 s
  tilt_stiffness_nmprad: 5.0e5        # [derived] the arm rocking mode (study/vehicle/stability.py) at the reference
                                      # vehicle's top estimate, h omega 1.36 against 1.39 at 1/3000 s (Chrono's joints
                                      # are rigid by default; its optional bushings' K_rot 300 N m/rad is far softer)
  tilt_damping_nmsprad: 250.0         # [derived] the reference vehicle's damping over stiffness, 5e-4 s
drive:
  engine_power_w: 1.56e5         # [published: Chrono M113_EngineSimple m_max_power 156 kW]
  max_sprocket_torque_nm: 11000.0  # [derived] traction limit per sprocket: mu 0.8 (Chrono's shoe pad) x 11.3 t
                                 # x 9.81 / 2 x 0.249 m (our speed controller stands in for Chrono's driveline)
  speed_gain_nspm: 4.0e4         # [derived] the reference vehicle's gain per vehicle mass (time constant 0.28 s)
  speed_integral_gain_npm: 2.7e4 # [derived] the reference vehicle's integral gain per vehicle mass
  yaw_gain_nmprad: 8.5e4         # [derived] the reference vehicle's gain per hull yaw inertia (x 28806 / 135000)
  yaw_rate_gain_nmsprad: 2.1e4   # [derived] as the yaw gain
  torque_filter_s: 0.02          # [assumed] as the reference vehicle
  bearing_damping_nmsprad: 0.5   # [assumed] Chrono's revolute joints are frictionless; a small viscous damping:
                                 # about 8 kW at 10 m/s over 14 turning parts (the reference's 20 would take 330 kW)
contact:
  wheel_stiffness_npm: 1.4e6     # [derived] the reference vehicle's rubber tyre (3e6 N/m per pad contact on a
                                 # 0.14 m disc) on the 0.065 m disc: stiffness in proportion to the contact width
  wheel_restitution: 0.75        # [published: Chrono road wheel and shoe materials cr = 0.75]
  ground_stiffness_npm: 1.3e7    # [derived] the reference vehicle's pad value (2e7 N/m, 0.58 m shoe) on the
                                 # 0.38 m shoe, in proportion to the width
  ground_restitution: 0.75       # [published: Chrono shoe pad material cr = 0.75] (Chrono's pair takes the smaller
                                 # of the two materials: on a ground of cr 0.01 the pad/ground pair is 0.01)
  tooth_stiffness_npm: 5.0e6     # [assumed] as the reference vehicle
  tooth_restitution: 0.75        # [published: Chrono sprocket and shoe cylinder materials cr = 0.75]
  hull_stiffness_npm: 5.0e7      # [assumed] as the reference vehicle
  hull_restitution: 0.3          # [assumed] as the reference vehicle
  wheel_friction: 0.4            # [published: Chrono road wheel mu 0.4, shoe mu 0.8; its SMC contact takes the smaller]
  horn_friction: 0.4             # [published: as the wheel friction (guide pin mu 0.8 on the wheel's 0.4)]
  hull_friction: 0.5             # [assumed] as the reference vehicle
  ground_friction_decay_spm: 0.0 # [assumed] no slip law (regularised Coulomb, as the reference vehicle)
seats:
  driver_m: [2.006, 0.5, 0.794]  # [published: Chrono M113_Chassis driver position (0, 0.5, 1.2)] + (2.006, 0, -0.406)
  gunner_m: [0.9, 0.0, 0.794]    # [assumed] the commander, who mans the cupola machine gun, on the centreline behind
                                 # the engine, at the driver's height (Chrono has no second seat)
