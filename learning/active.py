"""The paper's rule for what to label next (Schohn & Cohn), and a shortcut to the built-in
strategies; the strategies themselves live in :mod:`learning.strategies`."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from homeskills.errors import HomeskillsError

__all__ = ["Pick", "select", "schohn_cohn", "closest_to_boundary", "STRATEGIES",
           "UnknownStrategyError"]

STRATEGIES = ("active", "closest", "random")


class UnknownStrategyError(HomeskillsError, ValueError):
    """A selection strategy name that :func:`select` does not know."""


@dataclass(frozen=True)
class Pick:
    """The outcome of one selection.

    ``index`` is the chosen row of the unlabelled set, or None when nothing is chosen: either the
    learner ``converged`` (Schohn–Cohn stop rule) or there was nothing to choose from.
    ``margin`` is the chosen candidate's |decision| (None for random picks or without a model).
    ``guarded`` is True when the stop rule fired but too few labels of a class exist, so the
    closest candidate was taken instead — count these to see how often the rule would have
    stopped prematurely.
    """

    index: int | None
    converged: bool
    reason: str
    margin: float | None = None
    guarded: bool = False


def select(strategy: str, svm, X_unlabelled: np.ndarray, rng: np.random.Generator, *,
           labelled_counts: tuple[int, int] | None = None, min_per_class: int = 5,
           refuse_one_sided: bool = True) -> Pick:
    """Choose the next candidate to label with a built-in ``strategy`` ('active', 'closest' or
    'random') — a shortcut for the query strategies of :mod:`learning.strategies`.

    'active' (Schohn & Cohn 2000, :func:`schohn_cohn`): the candidate with the smallest
    |decision|, only if that is smaller than the smallest |decision| over the SVM's support
    vectors; otherwise converged — unless the guard against a premature stop holds. 'closest'
    always takes the smallest |decision|; 'random' a uniform candidate. Without a fitted model
    (``svm`` None) every strategy picks at random.
    """
    if strategy not in STRATEGIES:
        raise UnknownStrategyError(f"unknown selection strategy {strategy!r}; expected one of "
                                   f"{', '.join(STRATEGIES)}")
    from learning.strategies import Active, Closest, Query, Random
    X = np.asarray(X_unlabelled)
    counts = labelled_counts
    if counts is None:
        counts = svm.class_counts_ if svm is not None else (0, 0)
    query = Query(X, rng, svm, tuple(counts))
    chosen = {"active": Active(min_per_class=min_per_class, refuse_one_sided=refuse_one_sided),
              "closest": Closest(), "random": Random()}[strategy]
    return chosen.select(query)


def closest_to_boundary(decision: np.ndarray) -> int:
    """Index of the smallest |decision|. Values within 1e-9 of each other count as a tie, won
    by the first: far from every example an RBF SVM's decisions underflow to ±1e-60 or so,
    whose order the floating-point summation (BLAS, memory alignment) does not keep from one
    process to the next."""
    return int(np.argmin(np.round(np.abs(np.asarray(decision, float)), 9)))


def schohn_cohn(svm, X: np.ndarray, *, labelled_counts: tuple[int, int] | None = None,
                min_per_class: int = 5, refuse_one_sided: bool = True) -> Pick:
    """The paper's rule: the candidate with the smallest |decision| if that is below the
    smallest |decision| over the support vectors, else converged — unless a guard against the
    premature stop of a class-weighted soft margin holds (fewer than ``min_per_class`` labels of
    either class, or, with ``refuse_one_sided``, a model that predicts the same class for every
    candidate); then the closest candidate is taken and ``Pick.guarded`` says so."""
    X = np.asarray(X)
    n = len(X)
    if n == 0:
        return Pick(None, False, "no unlabelled candidates left")
    decision = svm.decision_function(X)
    margins = np.abs(decision)
    best = closest_to_boundary(decision)
    best_margin = float(margins[best])
    sv_margin = _support_margin(svm)
    if best_margin < sv_margin:
        return Pick(best, False, f"closest to the boundary: |d| = {best_margin:.4f} < support "
                                 f"vector margin {sv_margin:.4f}", best_margin)
    n_neg, n_pos = labelled_counts if labelled_counts is not None else svm.class_counts_
    if min(n_neg, n_pos) < min_per_class:
        return Pick(best, False,
                    f"stop rule met (closest |d| = {best_margin:.4f} >= support vector margin "
                    f"{sv_margin:.4f}) but only {n_neg} failures / {n_pos} successes "
                    f"(< {min_per_class} of a class): taking the closest candidate instead",
                    best_margin, guarded=True)
    n_predicted_positive = int((decision > 0).sum())
    if refuse_one_sided and n_predicted_positive in (0, n):
        side = "successes" if n_predicted_positive else "failures"
        return Pick(best, False,
                    f"stop rule met (closest |d| = {best_margin:.4f} >= support vector margin "
                    f"{sv_margin:.4f}) but the model predicts only {side} for all {n} "
                    f"candidates: taking the closest candidate instead", best_margin, guarded=True)
    return Pick(None, True, f"converged: no candidate closer to the boundary than the support "
                            f"vectors (closest |d| = {best_margin:.4f} >= {sv_margin:.4f})",
                best_margin)


def _support_margin(svm) -> float:
    """Smallest |decision| over the support vectors (BalancedSVM or any fitted sklearn SVC)."""
    if hasattr(svm, "support_margin"):
        return float(svm.support_margin())
    return float(np.min(np.abs(svm.decision_function(svm.support_vectors_))))
