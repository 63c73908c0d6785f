# yaml-language-server: $schema=../../schemas/run.schema.json
kind: run
name: m113_half_round_base
description: >-
  Base run of the M113 half-round study: the M113 over a half-round (a half cylinder across the road,
  radius = height) at constant speed; height and speed are set by the design. NRMM's obstacle ride
  limit is the 2.5 g peak at the driver (y5); the same cases run in Project Chrono
  (benchmarks/chrono_m113/cases.py, family half_round).
vehicle: ../vehicles/m113.yaml
terrain:
  type: half_round
  height_m: 0.1
  position_m: 7.0                # the near edge, 7 m ahead of the centre of mass at the start (runs start at speed)
  length_m: 40.0
  friction_static: 0.8           # as flat_36kmh.yaml: Chrono's shoe pad (mu 0.8) on its ground (mu 0.9), the smaller
speed_kmh: 5.0
distance_m: 17.0                 # 10 m past the near edge: the whole vehicle (4.9 m of track) is beyond the obstacle
settle_s: 4.0                    # as flat_36kmh.yaml (the M113 settles slower than the reference vehicle)
sample_rate_hz: 500.0
solver:
  step_size_s: 8.333333333333333e-5  # 1/12000 s: the M113's pins (Chrono's 3.5e7 N/m track bushings) and its sprocket
                                     # under the track's 120 kN need a quarter of the default step
                                     # (scenarios/vehicles/m113.yaml, track.pin_stiffness_npm)
