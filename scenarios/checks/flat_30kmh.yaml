# yaml-language-server: $schema=../../schemas/run.schema.json
kind: run
name: flat_30kmh
description: Flat, level ground at 30 km/h; the track's own excitation (baseline for the road runs).
vehicle: ../vehicles/reference.yaml
terrain:
  type: flat
  length_m: 200.0
speed_kmh: 30.0
duration_s: 10.0
settle_s: 1.0
sample_rate_hz: 500.0
