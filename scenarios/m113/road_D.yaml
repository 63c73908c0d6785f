# yaml-language-server: $schema=../../schemas/study.schema.json
kind: study
name: m113_road_D
description: >-
  The M113 on an ISO 8608 class D road at 10-50 km/h: the driver's absorbed power and weighted RMS
  against speed, and the speed where the absorbed power reaches 6 W (NRMM's random-terrain ride limit;
  issue #29's random-course case, beside Chrono's M113 on the same road).
study_type: road
base: road_D_base.yaml
variables:
  - name: speed_kmh
    path: speed_kmh
    min: 10.0
    max: 50.0
    levels: 5
design:
  method: grid
responses: [driver_absorbed_power_w, y2_driver_awz_mps2, y1_driver_av_mps2]
surrogates: [prsm, kriging]
