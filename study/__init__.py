"""Open tracked-vehicle ride and obstacle study workbench.

Pipeline: scenario YAML -> terrain + vehicle model (Exudyn) -> simulation signals -> ride and
shock indices (y1..y5) -> study table -> surrogates -> threshold speeds -> HTML/Excel report.

One folder per stage of that flow, in its order:

- ``config/``: the scenario files (run, study, vehicle), their schemas and loader;
- ``terrain/``, ``vehicle/``: the road or obstacle and the multibody model (Exudyn);
- ``run/``: one run (the simulation and its phases, stop checks, end rules, its result);
- ``metrics/``: the ride and shock indices of a run's signals;
- ``design/``: where a study's runs go (grid, Latin hypercube, random, adaptive);
- ``execution/``: running a study's runs (cache, processes or Dask, the study folder);
- ``surrogates/``: the models fitted to the responses and the threshold speeds found on them;
- ``answers/``: what a study answers (fit, thresholds, report) and the geometric passability;
- ``report/``: the HTML and Excel reports;
- ``commands/`` and ``cli.py``: the ``run-study`` command line;
- ``shared/``: what every stage uses (responses, study kinds, channels, errors, files, tables).

Each folder's ``__init__`` says what it holds and who may import it (checked by tests/unit/test_layout.py).
"""

__version__ = "0.1.0"

#: Bumped whenever a change in the model or the evaluation changes results; part of every run's
#: cache key, so cached runs from an older model are never reused.
MODEL_VERSION = "0.8.0"
