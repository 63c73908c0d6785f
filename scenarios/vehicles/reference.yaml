# yaml-language-server: $schema=../../schemas/vehicle.schema.json
# Reference 40-45 t high-speed tracked vehicle of the paper (a "certain type"; most values are not
# published). Hull frame: origin at the hull centre of mass, x forward, y left, z up; left side
# given, right side mirrored. Each value says where it comes from: [paper], [derived], [assumed].
name: reference
description: >-
  Paper's 40-45 t high-speed tracked vehicle reconstructed from its surviving numbers: idler axle
  0.74 m above ground, design dynamic travel 0.36 m, static trench width 2.68 m set by the idler
  (the paper's 2.75 m trench fails at the front), six dual road wheels a side on torsion bars, rear
  sprocket, front idler, three support rollers; 231 bodies.
hull:
  mass_kg: 32000.0               # [assumed] sprung mass so that the vehicle weighs about 42 t
  inertia_kgm2: [32000.0, 118000.0, 135000.0]  # [assumed] ~ m (b^2+h^2)/12 etc. for a 6.8 x 3.4 x 1.5 m box
  length_m: 6.8                  # [assumed]
  width_m: 2.0                   # [assumed] belly width between the tracks' inner edges
  belly_z_m: -0.58               # [derived] 0.46 m ground clearance at the design CoM height 1.04 m
  nose_top_z_m: 0.25             # [assumed] upper edge of the front plate
  glacis_bottom_x_m: 2.3         # [assumed] lower glacis rises from here (behind the idler axle) to the nose top
  contact_sphere_radius_m: 0.1   # [assumed]
  contact_sphere_spacing_m: 0.5  # [assumed]
  glacis_sphere_spacing_m: 0.1   # [assumed] overlapping spheres up the glacis: a wall edge meets a closed plate
                                 # (at 0.5 m it caught between two rows, 0.62 m apart: y5 moved 40 % with a
                                 # half-pitch shift of a 0.8 m wall)
  belly_row_spacing_m: 0.1       # [assumed] rows of belly spheres overlapping along the hull, a closed
                                 # belly: at 0.5 m a wall's edge met a row or passed between two by where the
                                 # wall stood (0.8 m wall, 14.4 km/h: the belly on the wall's top at one position,
                                 # not at half a shoe pitch further)
suspension:
  torsion_bar_diameter_m: 0.058  # [assumed] paper's d (value lost)
  torsion_bar_length_m: 2.1      # [assumed] paper's L, about the hull width
  shear_modulus_pa: 8.0e10       # [assumed] spring steel
  arm_length_m: 0.45             # [assumed]
  arm_mass_kg: 110.0             # [assumed]
  static_arm_angle_deg: 30.0     # [assumed] below horizontal at static load
  installation_angle_deg: 46.4   # [derived] static angle + static torque / k (see tests/unit/test_vehicle_spec.py)
  damper_nmsprad: [3000.0, 2500.0, 1500.0, 1500.0, 2500.0, 3000.0]  # [assumed] bounce damping ratio ~0.25
  design_travel_m: 0.36          # [paper] design dynamic travel of the road wheel
  bump_stop_stiffness_npm: 5.0e7 # [assumed] stiff one-sided stop contact
  bump_stop_lever_m: 0.2         # [assumed]
  bump_stop_radius_m: 0.03       # [assumed]
  arm_crank_m: 0.15              # [assumed] arm crank between the inner disc and the pivot
  bump_stop_restitution: 0.5     # [assumed] elastomer stop, made to dissipate: about half its stroke energy returned
                                 # (e^2 = 0.25); damping from the wheel and arm reduced to the lever (contact.py)
road_wheels:
  count: 6                       # [paper] six road wheels a side
  radius_m: 0.33                 # [assumed]
  mass_kg: 240.0                 # [assumed] dual wheel pair with hub
  disc_width_m: 0.14             # [assumed]
  gap_m: 0.08                    # [assumed] horn channel between the discs
  x_m: [1.98, 1.2, 0.42, -0.36, -1.14, -1.92]  # [assumed] 0.78 m spacing, centred on the CoM
  z_m: -0.65                     # [assumed] static axle height (0.40 m above ground)
sprocket:
  x_m: -2.8411                   # [assumed] moved back with the idler (track loop kept): CoM -> sprocket axle 2.83 m
  z_m: -0.42                     # [assumed] axle 0.62 m above ground
  teeth: 14                      # [assumed] gives pitch radius 0.300 m with the 0.1335 m pitch
  mass_kg: 420.0                 # [assumed]
  tooth_radius_m: 0.036          # [derived] pin-tooth gap ~4 mm at the pitch circle
  tooth_tip_height_m: 0.05       # [assumed] tall teeth (tip well outside the pitch circle)
  hub_clearance_m: 0.003         # [assumed]
  tooth_tip_radius_ratio: 0.8    # [assumed] tip sphere radius over the pitch-circle tooth sphere's
idler:
  radius_m: 0.28                 # [assumed]
  mass_kg: 300.0                 # [assumed]
  disc_width_m: 0.14             # [assumed]
  gap_m: 0.08                    # [assumed]
  x_m: 2.782                     # [derived] nominal; after loop closure vehicle CoM -> idler axle = 2.68 m (static
                                 # trench method, paper; the front limits: the paper's 2.75 m trench fails at the front)
  z_m: -0.30                     # [paper] axle 0.74 m above ground (design CoM height 1.04 m)
  crank_length_m: 0.4            # [assumed] idler arm, pivot to axle
  crank_angle_deg: 45.0          # [assumed] pivot behind and below the axle (0.46 m above ground): the track's
                                 # pull and an upward load on the idler both stroke the tensioner
  crank_mass_kg: 100.0           # [assumed] arm with its axle spindle
  # Tensioner: a hydraulic cylinder of 100 mm bore (A = 7.85e-3 m^2) on a gas accumulator of 0.1 L charged to
  # p = 3.1 MPa [assumed; tensioning cylinders run at 3-6 MPa, e.g. 6.2 MPa in US Army TM 5-3895-373-20],
  # with a 9.5 mm orifice between them [assumed]:
  tensioner_stiffness_npm: 2.68e6  # [derived] gas spring n p A^2 / V, n = 1.4 (adiabatic over a stroke of
                                 # a fraction of a second): 5.4e6 N/m vertically at the axle through the 45 deg crank
  tensioner_preload_n: 24400.0   # [derived] p A; holds a static track tension of 30 kN (study/vehicle/geometry.py),
                                 # above the centrifugal tension m' v^2 of 11.4 kN at 30 km/h (165 kg/m of track)
  tensioner_damping_nspm: 56400.0  # [derived] turbulent orifice, F = rho A^3 v^2 / (2 Cd^2 a^2) (oil 870 kg/m^3,
                                 # Cd 0.61), as the secant at a stroke speed of 0.5 m/s; 0.34 of critical for the
                                 # 5 t of hull an idler stops in a nose landing
support_rollers:
  radius_m: 0.12                 # [assumed]
  mass_kg: 40.0                  # [assumed]
  disc_width_m: 0.14             # [assumed]
  gap_m: 0.08                    # [assumed]
  x_m: [1.5, 0.1, -1.3]          # [assumed]
  z_m: -0.26                     # [assumed] just under the sagging top run (lower rollers: less track excitation)
track:
  shoes: 98                      # [derived] 231 bodies in total as in the paper
  pitch_m: 0.1335                # [assumed]
  width_m: 0.58                  # [assumed]
  mass_kg: 22.0                  # [assumed]
  inertia_kgm2: [0.62, 0.05, 0.65]  # [assumed] ~ m (w^2)/12, m (p^2+t^2)/12, m (w^2+p^2)/12
  pad_radius_m: 0.03             # [assumed] pad surface 30 mm from the pin line
  pads_per_lane: 2               # [assumed]
  horn_radius_m: 0.033           # [derived] 7 mm lateral clearance in the 0.08 m gap
  horn_height_m: 0.07            # [assumed] horn centre above the pin line
  pin_radius_m: 0.025            # [assumed]
  pin_lateral_m: 0.24            # [assumed] outside the wheel discs (0.04..0.18 m)
  lane_lateral_m: 0.11           # [derived] gap/2 + disc width/2
  gauge_m: 2.8                   # [assumed] track centreline distance
  pin_stiffness_npm: 1.0e7       # [assumed] rubber-bushed pin (explicit step limit: study/vehicle/stability.py)
  pin_damping_nspm: 2000.0       # [assumed]
  pin_tilt_stiffness_nmprad: 2.0e5  # [assumed]
  pin_tilt_damping_nmsprad: 50.0 # [assumed]
  pin_bend_stiffness_nmprad: 300.0  # [assumed] rubber bushing about the pin
  pin_bend_damping_nmsprad: 5.0  # [assumed]
bushings:
  translational_stiffness_npm: 1.0e8  # [assumed] penalty revolute joints
  translational_damping_nspm: 1.0e4   # [assumed]
  tilt_stiffness_nmprad: 2.0e6        # [assumed]
  tilt_damping_nmsprad: 1000.0        # [assumed]
drive:
  engine_power_w: 1.1e6          # [assumed] ~1500 hp class
  max_sprocket_torque_nm: 45000.0  # [assumed] per sprocket
  speed_gain_nspm: 1.5e5         # [assumed] total force per speed error
  speed_integral_gain_npm: 1.0e5 # [assumed]
  yaw_gain_nmprad: 4.0e5         # [assumed]
  yaw_rate_gain_nmsprad: 1.0e5   # [assumed]
  torque_filter_s: 0.02          # [assumed]
  bearing_damping_nmsprad: 20.0  # [assumed]
contact:
  wheel_stiffness_npm: 3.0e6     # [assumed] rubber tyre per pad contact: tangent stiffness at a pad's static load
  wheel_contact_exponent: 1.5    # [derived] Hertz point contact of the pad sphere on the tyre (Johnson 1985, 4.2)
  wheel_restitution: 0.8         # [derived] filled rubber, loss factor eta ~ 0.15 [assumed]: zeta = eta / 2, e = 0.79
  ground_stiffness_npm: 2.0e7    # [assumed] above the wheel value (shared pad spheres)
  ground_contact_exponent: 1.0   # [paper] linear track/pavement law
  ground_restitution: 0.8        # [derived] rubber pad on concrete, the same rubber loss factor as the tyre
  tooth_stiffness_npm: 5.0e6     # [assumed]
  tooth_restitution: 0.6         # [assumed] steel on steel at 1-5 m/s, lubricated and soiled: 0.5-0.8 (impact handbooks)
  hull_stiffness_npm: 5.0e7      # [assumed]
  hull_restitution: 0.3          # [assumed] steel hull on concrete with local crushing; whole-vehicle barrier
                                 # rebounds are 0.1-0.2 for cars (crush zones), a stiffer hull rebounds more
  wheel_friction: 0.3            # [assumed] keeps shoes centred (feasibility notes)
  horn_friction: 0.3             # [assumed]
  hull_friction: 0.5             # [assumed]
  restitution_impact_speed_mps: 1.0  # [assumed] the restitutions above hold at this impact speed (Hunt-Crossley:
                                 # whatever the mass stopped); hull-scale landings are 1-2.5 m/s
  ground_friction_decay_spm: 0.02 # [paper] law mu(v) = mu_s exp(-c v); c [assumed]: rubber sliding on dry
                                 # pavement keeps about 0.7 of its peak friction at 20 m/s (locked-wheel tyre
                                 # data, Burckhardt's dry-asphalt curve; Kiencke and Nielsen 2005): exp(-20 c) = 0.67
seats:
  driver_m: [2.3, 0.55, 0.05]    # [assumed] front left
  gunner_m: [0.1, -0.5, 0.5]     # [assumed] turret right
