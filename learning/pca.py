"""PCA basis for patch features: fitted once per skill, stored as plain arrays."""
from __future__ import annotations

import numpy as np
from sklearn.utils.extmath import randomized_svd, svd_flip

from learning.errors import StoreError

__all__ = ["PCABasis"]


class PCABasis:
    """Linear projection of feature vectors onto their top principal components.

    ``standardize=True`` divides each feature by its standard deviation before PCA (the released
    code normalises intensities); ``scale_output=True`` divides each projected component by its
    largest absolute value on the fitting set, so fitted data lies in [-1, 1] (the released code's
    scaling). The SVD is randomised with a fixed ``seed``, so the same data give the same basis.
    With fewer samples or features than ``n_components``, ``n_components_`` is smaller.
    :meth:`transform` is one float32 matrix product (X @ W − offset); its results agree with an
    exact float64 projection to about 1e-5 relative, far below what changes an SVM decision.
    """

    def __init__(self, n_components: int = 50, *, standardize: bool = False,
                 scale_output: bool = False, seed: int = 0):
        if int(n_components) < 1:
            raise ValueError(f"The 'n_components' parameter of PCABasis must be >= 1. "
                             f"Got {n_components} instead.")
        self.n_components = int(n_components)
        self.standardize = bool(standardize)
        self.scale_output = bool(scale_output)
        self.seed = int(seed)

    def fit(self, X: np.ndarray) -> "PCABasis":
        """Fit the basis on rows of ``X`` (n_samples, n_features); returns self."""
        X = np.asarray(X)
        if X.ndim != 2 or len(X) < 2:
            raise ValueError(f"PCABasis.fit needs a 2-D array with >= 2 rows; got shape {X.shape}")
        self.mean_ = X.mean(axis=0, dtype=np.float64)
        self.scale_ = X.std(axis=0, dtype=np.float64) if self.standardize else np.ones(X.shape[1])
        self.scale_[self.scale_ < 1e-12] = 1.0
        # float32 halves memory and time; the basis does not need more precision
        Z = (X - self.mean_.astype(np.float32)) / self.scale_.astype(np.float32)
        Z = Z.astype(np.float32, copy=False)
        k = max(1, min(self.n_components, X.shape[0] - 1, X.shape[1]))
        if min(Z.shape) <= k + 10:
            U, S, Vt = np.linalg.svd(Z.astype(np.float64), full_matrices=False)
        else:
            U, S, Vt = randomized_svd(Z, k, n_oversamples=10, n_iter=2, random_state=self.seed)
            U, S, Vt = U.astype(np.float64), S.astype(np.float64), Vt.astype(np.float64)
        U, Vt = svd_flip(U[:, :k], Vt[:k])
        self.components_ = Vt
        self.explained_variance_ = (S[:k] ** 2) / (len(X) - 1)
        projected = U * S[:k]
        if self.scale_output:
            self.output_scale_ = np.abs(projected).max(axis=0)
            self.output_scale_[self.output_scale_ < 1e-12] = 1.0
        else:
            self.output_scale_ = np.ones(k)
        self._prepare()
        return self

    @property
    def n_components_(self) -> int:
        return int(self.components_.shape[0])

    @property
    def n_features_in_(self) -> int:
        return int(self.components_.shape[1])

    def _prepare(self) -> None:
        # transform(X) = X @ W - offset: one float32 matmul, no centred copy of X
        W = (self.components_ / self.scale_[None, :]).T / self.output_scale_[None, :]
        self._W = np.ascontiguousarray(W, dtype=np.float32)
        self._offset = (self.mean_ / self.scale_) @ self.components_.T / self.output_scale_

    def transform(self, X: np.ndarray) -> np.ndarray:
        """Project rows of ``X`` (M, n_features) to (M, n_components_) float64."""
        if not hasattr(self, "components_"):
            raise ValueError("This PCABasis is not fitted yet; call fit(X) first.")
        X = np.asarray(X)
        if X.ndim != 2 or X.shape[1] != self.n_features_in_:
            raise ValueError(f"PCABasis expects {self.n_features_in_} features; got shape "
                             f"{X.shape}")
        if X.dtype != np.float32:
            X = X.astype(np.float32)
        return (X @ self._W).astype(np.float64) - self._offset

    def fit_transform(self, X: np.ndarray) -> np.ndarray:
        return self.fit(X).transform(X)

    def to_arrays(self) -> dict[str, np.ndarray]:
        """The fitted basis as named arrays (no pickle needed to store it)."""
        return {"mean": self.mean_, "scale": self.scale_, "components": self.components_,
                "explained_variance": self.explained_variance_,
                "output_scale": self.output_scale_,
                "options": np.array([self.n_components, int(self.standardize),
                                     int(self.scale_output), self.seed], dtype=np.int64)}

    @classmethod
    def from_arrays(cls, d: dict[str, np.ndarray]) -> "PCABasis":
        """Rebuild a fitted basis from :meth:`to_arrays` output."""
        try:
            n, standardize, scale_output, seed = (int(v) for v in d["options"])
            basis = cls(n, standardize=bool(standardize), scale_output=bool(scale_output),
                        seed=seed)
            basis.mean_ = np.asarray(d["mean"], dtype=np.float64)
            basis.scale_ = np.asarray(d["scale"], dtype=np.float64)
            basis.components_ = np.asarray(d["components"], dtype=np.float64)
            basis.explained_variance_ = np.asarray(d["explained_variance"], dtype=np.float64)
            basis.output_scale_ = np.asarray(d["output_scale"], dtype=np.float64)
        except (KeyError, ValueError, TypeError) as e:
            raise StoreError(f"stored PCA basis is incomplete or malformed: {e}") from e
        if basis.components_.ndim != 2 or basis.mean_.shape != (basis.components_.shape[1],):
            raise StoreError(f"stored PCA basis has inconsistent shapes: components "
                             f"{basis.components_.shape}, mean {basis.mean_.shape}")
        basis._prepare()
        return basis
