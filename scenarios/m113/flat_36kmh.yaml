# yaml-language-server: $schema=../../schemas/run.schema.json
kind: run
name: m113_flat_36kmh
description: >-
  The M113 on flat, level ground at 10 m/s (36 km/h): static loads, mean speed against the target, real-time
  factor (issue 29's first case; the same case runs in Project Chrono).
vehicle: ../vehicles/m113.yaml
terrain:
  type: flat
  length_m: 200.0
  friction_static: 0.8           # Chrono's shoe pad (mu 0.8) on its cross-check ground (mu 0.9): the smaller
speed_kmh: 36.0
duration_s: 10.0
settle_s: 4.0                    # the M113 settles slower than the reference vehicle: Chrono's torsion preload lowers
                                 # every wheel 7-16 deg below its design angle against the tensioned track, and the
                                 # hull's bounce decays by about 0.6 a 0.4 s cycle (ground reaction 0.87 of the weight
                                 # at 1 s, 1.021 at 3 s, within 1.5 % from 3.8 s on)
sample_rate_hz: 500.0
solver:
  step_size_s: 8.333333333333333e-5  # 1/12000 s: the M113's pins (Chrono's 3.5e7 N/m track bushings) and its sprocket
                                     # under the track's 120 kN need a quarter of the default step
                                     # (scenarios/vehicles/m113.yaml, track.pin_stiffness_npm)
