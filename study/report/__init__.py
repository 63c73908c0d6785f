"""HTML and Excel reports of a study folder or one run (``run-study report``; :func:`study.report.build.build_report`).
Imported by `study.answers` (after a study) and `study.commands` (``report``).

- :mod:`~study.report.inputs`: read and check a study folder;
- :mod:`~study.report.tables`: the table model (columns, cells, marks, display units) and its CSV form;
- :mod:`~study.report.headline`, :mod:`~study.report.fidelity`: the answer first (threshold speeds per
  ISO 8608 class or obstacle size) and what the study's runs were, with the smoke-test banner;
- :mod:`~study.report.paper_side`: the paper's surviving numbers beside this model's;
- :mod:`~study.report.study_tables`: the paper's result tables (1, 6, 9, 10, 14-17) and accuracy notes;
- :mod:`~study.report.threshold_tables`: threshold speeds, their bands and every surrogate's;
- :mod:`~study.report.annex_tables`: passability (7, 8), verification (11-13), runs, assumptions, provenance;
- :mod:`~study.report.figures`: inline-SVG figures (response surfaces 24-28, predictions, thresholds,
  pass/fail maps, PSDs); :mod:`~study.report.run_figures`: one run's time histories;
- :mod:`~study.report.roughness`: ISO 8608 class labels and axes;
- :mod:`~study.report.html`, :mod:`~study.report.excel`: the two renderings;
- :mod:`~study.report.build`: lay out the sections and write everything.
"""
