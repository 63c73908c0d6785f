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
