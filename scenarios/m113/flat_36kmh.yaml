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
settle_s: 3.0                    # the M113 settles slower than the reference vehicle: Chrono's torsion preload lowers
                                 # every wheel about 10 deg below its design angle against a tensioned track, and the
                                 # hull bounce decays by about 0.6 per 0.4 s cycle (ground reaction within 4 % at 3 s)
sample_rate_hz: 500.0
