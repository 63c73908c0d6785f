# yaml-language-server: $schema=../../schemas/run.schema.json
kind: run
name: wall_base
description: Base run of the wall study; height and speed are set by the design.
vehicle: ../vehicles/reference.yaml
terrain:
  type: wall
  height_m: 0.4
  position_m: 12.0
  length_m: 40.0
speed_kmh: 3.6
distance_m: 22.0
settle_s: 1.0
sample_rate_hz: 500.0
