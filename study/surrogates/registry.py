"""The surrogates a study can fit, one row each: name, how to make one, how the report shows it,
and what it can do.

``band_from_std``: the model's ``predict(X, return_std=True)`` is the band of its threshold
speeds (the mean +- ``study.answers.pipeline.K_SIGMA`` standard deviations). Only Kriging's is: its
posterior std is the model's own uncertainty. The response surface's OLS std treats the lack of
fit as random scatter and the RBF network has none (NaN), so their band is the spread of their
k-fold refits (:func:`study.surrogates.validation.fold_models`).

The estimators are imported when one is made, so reading this table (the study-file schema, the
report) loads no scikit-learn.

Add a surrogate: its module here (an estimator with ``fit``, ``predict(X, return_std=False)``,
``get_params`` and ``diagnostics()``, passing tests/test_estimator_checks.py), and a row below.
"""
from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Callable


@dataclass(frozen=True)
class Surrogate:
    """One surrogate: ``name`` (in study files and fit.json), ``label`` as printed (its
    ``short_label`` is the part before any bracket), ``make(seed, optimizer_restarts)`` -> an
    unfitted estimator, ``band_from_std`` (see the module docstring), and the ``marker`` and
    ``colour`` of its points wherever the surrogates are plotted together."""

    name: str
    label: str
    make: Callable[[int, int], object]
    band_from_std: bool
    marker: str
    colour: str

    @property
    def short_label(self) -> str:
        """``PRSM`` of ``PRSM (quadratic response surface)``."""
        return self.label.split(" (")[0]


def _response_surface(seed: int, optimizer_restarts: int):
    from study.surrogates.prsm import ResponseSurface

    return ResponseSurface(degree=2)


def _kriging(seed: int, optimizer_restarts: int):
    from study.surrogates.kriging import Kriging

    return Kriging(n_restarts_optimizer=optimizer_restarts, random_state=seed)


def _rbf_network(seed: int, optimizer_restarts: int):
    from study.surrogates.rbfnn import RBFNetwork

    return RBFNetwork(random_state=seed)


#: The surrogates, in the order of preference when scores tie (simplest first).
SURROGATES = (
    Surrogate("prsm", "PRSM (quadratic response surface)", _response_surface, False, "s", "tab:blue"),
    Surrogate("kriging", "Kriging", _kriging, True, "D", "tab:orange"),
    Surrogate("rbfnn", "RBF network", _rbf_network, False, "o", "tab:green"),
)
BY_NAME = MappingProxyType({s.name: s for s in SURROGATES})
SURROGATE_NAMES = tuple(BY_NAME)
#: Labels by name, as printed.
LABELS = MappingProxyType({s.name: s.label for s in SURROGATES})


def label(name: str | None) -> str | None:
    """The printed label of a surrogate; an unknown name as it is."""
    return LABELS.get(name, name)


def short_label(name: str | None) -> str | None:
    """The short printed label of a surrogate (``PRSM``); an unknown name as it is."""
    return BY_NAME[name].short_label if name in BY_NAME else name


def band_from_std(name: str) -> bool:
    """Whether the surrogate ``name``'s predictive std is the band of its threshold speeds."""
    return BY_NAME[name].band_from_std
