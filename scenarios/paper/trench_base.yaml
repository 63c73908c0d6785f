# yaml-language-server: $schema=../../schemas/run.schema.json
kind: run
name: trench_base
description: Base run of the trench study; width and speed are set by the design.
vehicle: ../vehicles/reference.yaml
terrain:
  type: trench
  width_m: 2.0
  depth_m: 2.0
  position_m: 7.0                # near edge; the idler front starts 3.9 m before it (runs start at speed)
  length_m: 40.0
speed_kmh: 7.2
distance_m: 17.0                 # 10 m past the near edge: the whole vehicle is beyond the obstacle
settle_s: 1.0
sample_rate_hz: 500.0
