"""HTML and Excel reports of study folders (``run-study report``; API: :func:`study.report.build.build_report`).

- :mod:`~study.report.inputs`: read and check a study folder;
- :mod:`~study.report.tables`: the table model (columns, cells, marks) and its CSV form;
- :mod:`~study.report.study_tables`: the paper's result tables (1, 6, 9, 10, 14-17, threshold speeds);
- :mod:`~study.report.annex_tables`: passability (7, 8), verification (11-13), runs, assumptions, provenance;
- :mod:`~study.report.figures`: inline-SVG figures (response surfaces 24-28, thresholds, PSDs);
- :mod:`~study.report.html`, :mod:`~study.report.excel`: the two renderings;
- :mod:`~study.report.build`: lay out the sections and write everything.
"""
