# yaml-language-server: $schema=../../schemas/run.schema.json
kind: run
name: wall_0p9_6kmh
description: Vertical wall 0.9 m high at 6 km/h (the paper's passable case).
vehicle: ../vehicles/reference.yaml
terrain:
  type: wall
  height_m: 0.9
  position_m: 7.0                # near edge; the idler front starts 3.9 m before it (runs start at speed)
  length_m: 40.0
speed_kmh: 6.0
distance_m: 17.0                 # 10 m past the near edge: the whole vehicle is beyond the obstacle
settle_s: 1.0
sample_rate_hz: 500.0
