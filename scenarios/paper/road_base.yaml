# yaml-language-server: $schema=../../schemas/run.schema.json
kind: run
name: uneven_road_base
description: Base run of the uneven-road study; speed and Gd(n0) are set by the design.
vehicle: ../vehicles/reference.yaml
terrain:
  type: iso8608
  gd_n0_m3: 2.56e-4
  waviness: 2.0
  seed: 1
  length_m: 200.0
  lead_in_m: 15.0
  coherence: isotropic
speed_kmh: 30.0
duration_s: 8.0
settle_s: 1.0
sample_rate_hz: 500.0
