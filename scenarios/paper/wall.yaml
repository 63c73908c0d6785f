# yaml-language-server: $schema=../../schemas/study.schema.json
kind: study
name: wall
description: The paper's wall study (Table 10), heights 0.4-0.9 m x speeds 3.6-28.8 km/h, 6 x 8, plus 10 test points; response y5.
study_type: wall
base: wall_base.yaml
variables:
  - name: height_m
    path: terrain.height_m
    min: 0.4
    max: 0.9
    levels: 6
  - name: speed_kmh
    path: speed_kmh
    min: 3.6
    max: 28.8
    levels: 8
design:
  method: grid
test_points:
  count: 10
  seed: 4
responses: [y5_shock_peak_mps2]
surrogates: [prsm, kriging, rbfnn]
