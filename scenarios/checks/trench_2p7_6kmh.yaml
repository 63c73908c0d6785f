# yaml-language-server: $schema=../../schemas/run.schema.json
kind: run
name: trench_2p7_6kmh
description: Trench 2.7 m wide, 2 m deep, at 6 km/h (the paper's passable case).
vehicle: ../vehicles/reference.yaml
terrain:
  type: trench
  width_m: 2.7
  depth_m: 2.0
  position_m: 12.0
  length_m: 40.0
speed_kmh: 6.0
distance_m: 22.0
settle_s: 1.0
sample_rate_hz: 500.0
