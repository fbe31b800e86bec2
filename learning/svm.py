"""An RBF support vector machine with class-balanced costs (C− = C, C+ = C · n_neg / n_pos)."""
from __future__ import annotations

import contextlib
import functools
import numbers

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.svm import SVC
from sklearn.utils.validation import check_is_fitted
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

    Labels are 0 (failure) and 1 (success). Misclassifying a negative costs ``C``, a positive
    ``C · n_neg / n_pos``, so a rare success class is not ignored. ``gamma`` is a positive float or
    ``'scale'`` (1 / (n_features · X.var()), as scikit-learn). Works from two examples; with only
    one class present ``fit`` raises :class:`OneClassError`. ``decision_function`` > 0 means
    predicted success.
    """

    def __init__(self, C: float = 1.0, gamma: float | str = "scale", tol: float = 1e-3):
        self.C = C
        self.gamma = gamma
        self.tol = tol

    def _validate(self) -> None:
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

    def fit(self, X: np.ndarray, y: np.ndarray, sample_weight: np.ndarray | None = None
            ) -> "BalancedSVM":
        """Fit on features ``X`` (n, d) and labels ``y`` in {0, 1}; returns self."""
        self._validate()
        X = np.asarray(X, dtype=np.float64)
        y = np.asarray(y)
        if X.ndim != 2 or y.shape != (len(X),):
            raise ValueError(f"X must be (n, d) and y (n,); got {X.shape} and {y.shape}")
        if not np.all(np.isin(y, (0, 1))):
            raise ValueError(f"BalancedSVM labels must be 0 (failure) or 1 (success); got "
                             f"{sorted(set(np.unique(y).tolist()))}")
        y = y.astype(np.int64)
        n_pos = int(y.sum())
        n_neg = len(y) - n_pos
        if n_pos == 0 or n_neg == 0:
            raise OneClassError(f"BalancedSVM needs at least one success and one failure; got "
                                f"{n_neg} failures and {n_pos} successes")
        self.n_neg_, self.n_pos_ = n_neg, n_pos
        w = np.ones(len(y)) if sample_weight is None else np.asarray(sample_weight, float)
        w_neg, w_pos = float(w[y == 0].sum()), float(w[y == 1].sum())
        self.class_weight_ = {0: 1.0, 1: w_neg / max(w_pos, 1e-12)}
        self.C_neg_ = float(self.C)
        self.C_pos_ = float(self.C) * self.class_weight_[1]
        with single_blas_thread():
            self.svc_ = SVC(kernel="rbf", C=self.C, gamma=self.gamma, tol=self.tol,
                            class_weight=self.class_weight_).fit(X, y, sample_weight=sample_weight)
        self.classes_ = self.svc_.classes_
        self.n_features_in_ = X.shape[1]
        self.support_ = self.svc_.support_
        self.n_support_ = self.svc_.n_support_
        self.support_vectors_ = self.svc_.support_vectors_
        self.dual_coef_ = self.svc_.dual_coef_
        self.intercept_ = self.svc_.intercept_
        self.gamma_ = float(self.svc_._gamma)
        self._sv_sq_norms = np.einsum("ij,ij->i", self.support_vectors_, self.support_vectors_)
        return self

    @property
    def class_counts_(self) -> tuple[int, int]:
        """(n_neg, n_pos) of the training labels."""
        check_is_fitted(self, "svc_")
        return self.n_neg_, self.n_pos_

    def decision_function(self, X: np.ndarray) -> np.ndarray:
        """Signed distance-like score per row; > 0 predicts success."""
        check_is_fitted(self, "svc_")
        X = np.asarray(X, dtype=np.float64)
        if X.ndim != 2 or X.shape[1] != self.n_features_in_:
            raise ValueError(f"BalancedSVM expects {self.n_features_in_} features; got shape "
                             f"{X.shape}")
        # the RBF expansion in numpy: same values as SVC.decision_function, ~10x faster
        with single_blas_thread():
            sq = np.einsum("ij,ij->i", X, X)[:, None] + self._sv_sq_norms[None, :] \
                - 2.0 * X @ self.support_vectors_.T
            kernel = np.exp(-self.gamma_ * np.maximum(sq, 0.0))
            return kernel @ self.dual_coef_[0] + self.intercept_[0]

    def predict(self, X: np.ndarray) -> np.ndarray:
        """Predicted labels in {0, 1}."""
        return (self.decision_function(X) > 0).astype(np.int64)

    def support_margin(self) -> float:
        """Smallest |decision| over the support vectors (the Schohn–Cohn threshold)."""
        return float(np.min(np.abs(self.decision_function(self.support_vectors_))))
