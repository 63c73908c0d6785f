"""Open tracked-vehicle ride and obstacle study workbench.

Pipeline: scenario YAML -> terrain + vehicle model (Exudyn) -> simulation signals -> ride and
shock indices (y1..y5) -> study table -> surrogates -> threshold speeds -> HTML/Excel report.
"""

__version__ = "0.1.0"

#: Bumped whenever a change in the model or the evaluation changes results; part of every run's
#: cache key, so cached runs from an older model are never reused.
MODEL_VERSION = "0.6.0"
