"""Where a study's runs go: grid, Latin hypercube and random points and test points, and the adaptive threshold design.
Imported by `study.execution` only, which runs the points.

:mod:`~study.design.points` (fixed designs, test points, rounding); :mod:`~study.design.adaptive` (the
adaptive design's method and loop) with its parts :mod:`~study.design.adaptive_model` (the response
model), :mod:`~study.design.adaptive_candidates` (candidates and acquisition) and
:mod:`~study.design.adaptive_result` (the result and its thresholds).
"""
