# yaml-language-server: $schema=../schemas/run.schema.json
kind: run
name: quick_base
description: Base run of the quick study; short road runs.
vehicle: vehicles/reference.yaml
terrain:
  type: iso8608
  gd_n0_m3: 2.56e-4
  seed: 1
  length_m: 120.0
  lead_in_m: 5.0
  coherence: isotropic
speed_kmh: 20.0
duration_s: 1.5
settle_s: 0.5
sample_rate_hz: 500.0
solver:                          # the fast setting: 1.6x faster, seat indices 3-5 % below the default step's
  step_size_s: 0.0005
  arm_tilt_inertia_scale: 4.0
