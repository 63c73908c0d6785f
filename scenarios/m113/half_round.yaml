# yaml-language-server: $schema=../../schemas/study.schema.json
kind: study
name: m113_half_round
description: >-
  The M113 over half-rounds of 0.10-0.25 m (4, 6, 8, 10 in) at 5-20 km/h, 4 x 4 grid: y5 (the 30 Hz
  shock peak at the driver) against speed and the speed where it reaches 2.5 g per height (NRMM's
  obstacle ride limit; issue #29's half-round cases, beside Chrono's M113). 20 km/h is as fast as
  Chrono's M113 gets on a run-up of reasonable length (its driveline: 5.8 m/s after 12 s from rest).
study_type: half_round
base: half_round_base.yaml
variables:
  - name: height_m
    path: terrain.height_m
    min: 0.10
    max: 0.25
    levels: 4
  - name: speed_kmh
    path: speed_kmh
    min: 5.0
    max: 20.0
    levels: 4
design:
  method: grid
responses: [y5_shock_peak_mps2]
surrogates: [prsm, kriging]
