"""One run of the full model: the simulation and its phases, stop checks, obstacle end rules, crossing, its result.
Imported by `study.execution` (a study's runs), `study.commands` (simulate, compare, passability), `study.report`.

:mod:`~study.run.simulate` (build, settle, drive, record; with ``study.vehicle`` the only code that
drives Exudyn), :mod:`~study.run.checks` (the stop checks), :mod:`~study.run.end_rules` (when an
obstacle run ends), :mod:`~study.run.crossing` (where a held vehicle is), :mod:`~study.run.results`
(``RunResult``: outcome, timeseries, summary).
"""
