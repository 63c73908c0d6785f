# yaml-language-server: $schema=../../schemas/run.schema.json
kind: run
name: road_C_30kmh
description: ISO 8608 class C random road (Gd(n0) = 256e-6 m^3) at 30 km/h.
vehicle: ../vehicles/reference.yaml
terrain:
  type: iso8608
  road_class: C
  waviness: 2.0
  seed: 1
  length_m: 200.0
  lead_in_m: 15.0
  coherence: isotropic
speed_kmh: 30.0
duration_s: 10.0
settle_s: 1.0
sample_rate_hz: 500.0
