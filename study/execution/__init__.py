"""Running a study's runs: the run cache, the executors (processes or Dask), the adaptive runs and the study folder.
Imported by `study.commands` (``run``) and `study.answers` (the folder's check of a stored passability.json).
"""
