# yaml-language-server: $schema=../../schemas/run.schema.json
kind: run
name: m113_road_D_base
description: >-
  Base run of the M113's random-road study: ISO 8608 class D (Gd(n0) = 1024e-6 m^3), the road of the
  Chrono cross-check (benchmarks/chrono_m113/cases.py: seed 1, waviness 2, isotropic coherence over the
  M113's gauge); the speed is set by the design.
vehicle: ../vehicles/m113.yaml
terrain:
  type: iso8608
  road_class: D
  waviness: 2.0
  seed: 1
  length_m: 150.0
  lead_in_m: 15.0
  coherence: isotropic
  track_gauge_m: 2.159           # [published: Chrono M113_Vehicle.cpp, track_offset 1.0795 m a side] the M113's gauge
  friction_static: 0.8           # Chrono's shoe pad (mu 0.8), as scenarios/m113/flat_36kmh.yaml
speed_kmh: 20.0
duration_s: 10.0
settle_s: 4.0                    # as scenarios/m113/flat_36kmh.yaml
sample_rate_hz: 500.0
solver:
  step_size_s: 8.333333333333333e-5  # 1/12000 s, as scenarios/m113/flat_36kmh.yaml
