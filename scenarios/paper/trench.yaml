# yaml-language-server: $schema=../../schemas/study.schema.json
kind: study
name: trench
description: The paper's trench study (Table 9), widths 2.0-2.7 m x speeds 7.2-57.6 km/h, 8 x 8, plus 10 test points; response y5.
study_type: trench
base: trench_base.yaml
variables:
  - name: width_m
    path: terrain.width_m
    min: 2.0
    max: 2.7
    levels: 8
  - name: speed_kmh
    path: speed_kmh
    min: 7.2
    max: 57.6
    levels: 8
design:
  method: grid
test_points:
  count: 10
  seed: 3
responses: [y5_shock_peak_mps2]
surrogates: [prsm, kriging, rbfnn]
