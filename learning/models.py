"""The classifiers of a store's skills: fitted from the stored examples, cached until they change.

The store holds the examples (the truth); :class:`SkillModels` turns them into a fitted
:class:`~learning.svm.BalancedSVM` per (device, skill): raw patch features projected with the
skill's stored PCA basis, the stored hyperparameters, refitted only when the store's state for
that skill changed.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from learning.errors import StoreError
from learning.svm import BalancedSVM

__all__ = ["SkillModels"]


class SkillModels:
    """Fitted classifiers of ``store``'s skills, by (device, skill).

    ``get`` returns None while the skill lacks a success or a failure (an SVM needs both).
    """

    def __init__(self, store: Any):
        self.store = store
        self._cache: dict[tuple[str, str], tuple[tuple, BalancedSVM | None]] = {}

    def get(self, device: str, skill: str) -> BalancedSVM | None:
        """The classifier of (device, skill), refitted if its examples changed."""
        key = self.store.state_key(device, skill)
        cached = self._cache.get((device, skill))
        if cached is not None and cached[0] == key:
            return cached[1]
        count, _, n_pos, _ = key
        svm = None
        if 0 < n_pos < count:
            svm = self._fit(device, skill)
        self._cache[(device, skill)] = (key, svm)
        return svm

    def features(self, device: str, skill: str, raw: np.ndarray) -> np.ndarray:
        """Raw patch features projected as the classifier of (device, skill) expects them."""
        record = self.store.skill_record(device, skill)
        if record is None or record.basis is None:
            return np.asarray(raw, np.float64)
        return record.basis.transform(raw)

    def _fit(self, device: str, skill: str) -> BalancedSVM:
        record = self.store.skill_record(device, skill)
        X, y = self.store.example_arrays(device, skill, usable_only=True)
        if record is not None and record.basis is not None:
            if X.shape[1] != record.basis.n_features_in_:
                raise StoreError(f"{self.store.path}: examples of {device}/{skill} have "
                                 f"{X.shape[1]} features but its PCA basis expects "
                                 f"{record.basis.n_features_in_}")
            X = record.basis.transform(X)
        hyperparams = dict(record.hyperparams) if record is not None else {}
        try:
            svm = BalancedSVM(**hyperparams)
        except TypeError as e:
            raise StoreError(f"{self.store.path}: stored hyperparameters of {device}/{skill} "
                             f"{hyperparams} do not fit BalancedSVM: {e}") from e
        return svm.fit(X, y)
