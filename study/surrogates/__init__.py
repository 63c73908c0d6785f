"""Approximate models of a study's responses (the paper's section 7) and the threshold speeds found on them.
Imported by `study.design`, `study.answers`, `study.report`, `study.commands` and `study.config` (the surrogate names).

One module per surrogate, each a scikit-learn estimator for one response (``fit(X, y)``,
``predict(X, return_std=False)``): :mod:`~study.surrogates.prsm` (second-order polynomial response
surface), :mod:`~study.surrogates.kriging` (Gaussian process), :mod:`~study.surrogates.rbfnn`
(Gaussian RBF network). :mod:`~study.surrogates.validation` measures them (R^2, RMSE, named
relative RMSE, Q^2), :mod:`~study.surrogates.registry` lists them (name, constructor, label, whether
its predictive std is a threshold band), :mod:`~study.surrogates.selection` fits all and picks one,
:mod:`~study.surrogates.surface` and :mod:`~study.surrogates.document` shape them for the report.
:mod:`~study.surrogates.thresholds` finds the threshold speeds on the fitted models.
"""
