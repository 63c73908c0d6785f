# yaml-language-server: $schema=../../schemas/study.schema.json
kind: study
name: uneven_road
description: >
  The paper's uneven-road study (Table 6): 40 Latin-hypercube samples over speed x roughness
  and 15 random test points; responses y1-y4. Roughness is ISO 8608 Gd(n0) in m^3 (the paper's
  "pavement roughness coefficient" mapped to Gd(n0), an assumption), from class B to class D.
study_type: road
base: road_base.yaml
variables:
  - name: speed_kmh
    path: speed_kmh
    min: 10.0
    max: 60.0
  - name: gd_n0_m3
    path: terrain.gd_n0_m3
    min: 6.4e-5
    max: 1.024e-3
design:
  method: lhs
  samples: 40
  seed: 1
test_points:
  count: 15
  seed: 2
responses: [y1_driver_av_mps2, y2_driver_awz_mps2, y3_travel_rms_m, y4_gunner_av_mps2]
surrogates: [prsm, kriging, rbfnn]
report:
  evaluation_start_s: 1.0
