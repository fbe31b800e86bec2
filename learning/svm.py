"""An RBF support vector machine with class-balanced costs (C− = C, C+ = C · W_neg / W_pos).

:class:`BalancedSVM` is a binary scikit-learn classifier: it passes scikit-learn's own
estimator checks (``tests/test_learning_svm_contract.py`` runs ``parametrize_with_checks``).
"""
from __future__ import annotations

import contextlib
import functools
import numbers

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.svm import SVC
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, validate_data
from threadpoolctl import ThreadpoolController

from homeskills.errors import HomeskillsError

__all__ = ["BalancedSVM", "OneClassError", "single_blas_thread"]


@functools.lru_cache(maxsize=1)
def _blas_controller() -> ThreadpoolController:
    return ThreadpoolController()


@contextlib.contextmanager
def single_blas_thread():
    """Run small linear algebra on one BLAS thread.

    Multi-threaded BLAS on tiny matrices waits for its helper threads; on a busy 2-core machine
    that turns a 0.4 ms product into 8 ms. Large products (the PCA projection) should not use this.
    """
    with _blas_controller().limit(limits=1, user_api="blas"):
        yield


class OneClassError(HomeskillsError, ValueError):
    """The training labels hold only one class; an SVM needs a success and a failure."""


class BalancedSVM(ClassifierMixin, BaseEstimator):
    """RBF SVM whose positive-class cost is scaled by the class ratio (Chang & Lin's C+/C−).

    Binary only. Any two labels work: ``classes_`` holds them sorted, the smaller one is failure
    and the larger one success (for the store's labels, 0 = failure and 1 = success).
    Misclassifying a failure costs ``C``, a success ``C · W_neg / W_pos``, where W are the
    summed sample weights of each class (the example counts without weights), so a rare success
    class is not ignored. ``sample_weight`` scales each example's cost; a weight of k is the
    same as k copies of the example, a weight of 0 the same as leaving it out. ``gamma`` is a
    positive float, ``'scale'`` (1 / (n_features · X.var()), the variance weighted like the
    examples) or ``'auto'`` (1 / n_features). Works from two examples; with only one class
    present (after dropping zero weights) ``fit`` raises :class:`OneClassError`.
    ``decision_function`` > 0 means predicted success.
    """

    def __init__(self, C: float = 1.0, gamma: float | str = "scale", tol: float = 1e-3):
        self.C = C
        self.gamma = gamma
        self.tol = tol

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.classifier_tags.multi_class = False      # success against failure, nothing else
        tags.input_tags.sparse = False
        return tags

    def _check_params(self) -> None:
        if not isinstance(self.C, numbers.Real) or not self.C > 0:
            raise ValueError(f"The 'C' parameter of BalancedSVM must be > 0. Got {self.C!r} "
                             f"instead.")
        if isinstance(self.gamma, str):
            if self.gamma not in ("scale", "auto"):
                raise ValueError(f"The 'gamma' parameter of BalancedSVM must be > 0, 'scale' or "
                                 f"'auto'. Got {self.gamma!r} instead.")
        elif not isinstance(self.gamma, numbers.Real) or not self.gamma > 0:
            raise ValueError(f"The 'gamma' parameter of BalancedSVM must be > 0. Got "
                             f"{self.gamma!r} instead.")
        if not isinstance(self.tol, numbers.Real) or not self.tol > 0:
            raise ValueError(f"The 'tol' parameter of BalancedSVM must be > 0. Got "
                             f"{self.tol!r} instead.")

    def fit(self, X, y, sample_weight=None) -> "BalancedSVM":
        """Fit on features ``X`` (n, d), two-class labels ``y`` (n,) and optional per-example
        ``sample_weight`` (n,) >= 0; returns self."""
        self._check_params()
        X, y = validate_data(self, X, y, accept_sparse=False, dtype=np.float64)
        check_classification_targets(y)
        weight = _sample_weight(sample_weight, len(X))
        self.classes_ = np.unique(y)
        if len(self.classes_) > 2:
            raise ValueError(f"Only binary classification is supported: BalancedSVM learns "
                             f"failure against success; got {len(self.classes_)} classes "
                             f"{self.classes_.tolist()}")
        kept = weight > 0
        if not kept.any():
            raise ValueError("sample_weight is zero for every example: nothing to fit")
        present = np.unique(y[kept])
        if len(present) < 2:
            raise OneClassError(f"BalancedSVM needs examples of both classes (a failure and a "
                                f"success) to fit; got one class: every example with weight "
                                f"> 0 has label {present[0].item()!r}")
        positive = y == self.classes_[1]
        X_u, pos_u, w_u, first = _merge_duplicates(X[kept], positive[kept], weight[kept])
        w_neg, w_pos = float(w_u[~pos_u].sum()), float(w_u[pos_u].sum())
        self.n_neg_, self.n_pos_ = int(np.sum(~positive[kept])), int(np.sum(positive[kept]))
        self.weighted_counts_ = (w_neg, w_pos)
        self.class_weight_ = {self.classes_[0]: 1.0, self.classes_[1]: w_neg / w_pos}
        self.C_neg_ = float(self.C)
        self.C_pos_ = float(self.C) * w_neg / w_pos
        self.gamma_ = self._gamma_for(X_u, w_u)
        with single_blas_thread():
            svc = SVC(kernel="rbf", C=self.C, gamma=self.gamma_, tol=self.tol,
                      class_weight={0: 1.0, 1: w_neg / w_pos})
            self.svc_ = svc.fit(X_u, pos_u.astype(np.int64), sample_weight=w_u)
        self.support_ = np.flatnonzero(kept)[first[svc.support_]]
        self.n_support_ = svc.n_support_
        self.support_vectors_ = svc.support_vectors_
        self.dual_coef_ = svc.dual_coef_
        self.intercept_ = svc.intercept_
        self._sv_sq_norms = np.einsum("ij,ij->i", self.support_vectors_, self.support_vectors_)
        self.fit_X_, self.fit_positive_, self.fit_weight_ = X_u, pos_u, w_u
        self._fit_sq_norms = np.einsum("ij,ij->i", X_u, X_u)
        return self

    def _kernel(self, X: np.ndarray, Y: np.ndarray, y_sq_norms: np.ndarray) -> np.ndarray:
        """The fitted RBF kernel between the rows of ``X`` and of ``Y`` (``y_sq_norms``: the
        rows' squared norms, kept from the fit); callers hold ``single_blas_thread``."""
        sq = np.einsum("ij,ij->i", X, X)[:, None] + y_sq_norms[None, :] - 2.0 * X @ Y.T
        return np.exp(-self.gamma_ * np.maximum(sq, 0.0))

    def _gamma_for(self, X: np.ndarray, weight: np.ndarray) -> float:
        if not isinstance(self.gamma, str):
            return float(self.gamma)
        if self.gamma == "auto":
            return 1.0 / X.shape[1]
        mean = np.average(X, axis=0, weights=weight)
        var = float(np.average((X - mean) ** 2, axis=0, weights=weight).mean())
        return 1.0 / (X.shape[1] * var) if var > 0 else 1.0

    @property
    def class_counts_(self) -> tuple[int, int]:
        """(n_neg, n_pos): examples of each class with a weight > 0."""
        check_is_fitted(self, "support_vectors_")
        return self.n_neg_, self.n_pos_

    def decision_function(self, X) -> np.ndarray:
        """Signed distance-like score per row; > 0 predicts success (``classes_[1]``)."""
        check_is_fitted(self, "support_vectors_")
        X = validate_data(self, X, accept_sparse=False, dtype=np.float64, reset=False)
        # the RBF expansion in numpy: same values as SVC.decision_function, ~10x faster
        with single_blas_thread():
            kernel = self._kernel(X, self.support_vectors_, self._sv_sq_norms)
            return kernel @ self.dual_coef_[0] + self.intercept_[0]

    def success_rate(self, X, prior: tuple[float, float] = (1.0, 1.0)) -> np.ndarray:
        """How often the training examples near each row of ``X`` succeeded: their success
        frequency weighted by the fit's RBF kernel and their sample weights, with ``prior``
        pseudo-examples (successes, failures) — a Beta prior. Unlike the decision value it
        stays near ½ where the examples disagree (an outcome that is partly chance); with
        ``prior=(1, 0)`` a place no example is near counts as a success."""
        check_is_fitted(self, "fit_X_")
        X = validate_data(self, X, accept_sparse=False, dtype=np.float64, reset=False)
        wins0, fails0 = (float(v) for v in prior)
        if wins0 < 0 or fails0 < 0 or not wins0 + fails0 > 0:
            raise ValueError(f"prior must be two pseudo-counts >= 0, not both 0; got {prior!r}")
        with single_blas_thread():
            kernel = self._kernel(X, self.fit_X_, self._fit_sq_norms) * self.fit_weight_[None, :]
            wins = kernel @ self.fit_positive_.astype(np.float64)
        return (wins + wins0) / (kernel.sum(axis=1) + wins0 + fails0)

    def predict(self, X) -> np.ndarray:
        """Predicted labels, from ``classes_``: the success label where the decision is > 0."""
        success = self.decision_function(X) > 0
        return self.classes_[success.astype(np.intp)]

    def support_margin(self) -> float:
        """Smallest |decision| over the support vectors (the Schohn–Cohn threshold)."""
        return float(np.min(np.abs(self.decision_function(self.support_vectors_))))


def _sample_weight(sample_weight, n: int) -> np.ndarray:
    """``sample_weight`` as n finite weights >= 0 (all ones when None)."""
    if sample_weight is None:
        return np.ones(n)
    weight = np.asarray(sample_weight, dtype=np.float64)
    if weight.ndim == 0:
        weight = np.full(n, float(weight))
    if weight.shape != (n,):
        raise ValueError(f"sample_weight must have shape ({n},), one weight per example; got "
                         f"shape {weight.shape}")
    if not np.all(np.isfinite(weight)) or np.any(weight < 0):
        raise ValueError("sample_weight must hold finite weights >= 0")
    return weight


def _merge_duplicates(X: np.ndarray, positive: np.ndarray, weight: np.ndarray):
    """Identical examples (same features, same label) as one example with their summed weight,
    in a canonical order, so that a weight of k fits exactly like k copies. Returns the unique
    rows, their labels, their weights and, per unique row, the index of its first occurrence."""
    keyed = np.column_stack([X, positive.astype(np.float64)])
    unique, first, inverse = np.unique(keyed, axis=0, return_index=True, return_inverse=True)
    merged = np.bincount(inverse.ravel(), weights=weight, minlength=len(unique))
    return unique[:, :-1], unique[:, -1] > 0.5, merged, first
