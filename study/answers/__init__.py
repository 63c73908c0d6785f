"""What a study answers after its runs: the surrogates' fit, threshold speeds and report; the geometric passability.
Imported by `study.commands` and `study.execution` (whether a stored passability.json is of the study's vehicle).

:mod:`~study.answers.pipeline` (``after_study``: fit.json, thresholds.json, the report) and
:mod:`~study.answers.passability` (the trench and wall limits of a vehicle's geometry, Tables 7 and 8).
"""
