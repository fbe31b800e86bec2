"""The classifiers of a store's skills: fitted from the stored examples, cached until they change.

The store holds the examples (the truth); :class:`SkillModels` turns them into a fitted
:class:`~learning.svm.BalancedSVM` per (device, skill): raw patch features projected with the
skill's stored PCA basis, the stored hyperparameters, refitted only when the store's state for
that skill changed.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from learning.drift import Drift, estimate_drift
from learning.errors import StoreError
from learning.priors import prior_weights
from learning.recency import supersede_weights
from learning.svm import BalancedSVM

__all__ = ["SkillModels", "FeatureSpace", "FEATURE_MODES"]

FEATURE_MODES = ("appearance", "geometry", "both")


def newest_per_class(labels: np.ndarray, count: int) -> np.ndarray:
    """Indices (in order) of the last ``count`` examples of each class of ``labels``."""
    labels = np.asarray(labels)
    keep = np.concatenate([np.flatnonzero(labels == c)[-count:] for c in (0, 1)])
    return np.sort(keep)


@dataclass(frozen=True)
class FeatureSpace:
    """What the classifier sees of a candidate.

    ``"appearance"`` (the paper): the PCA projection of its multi-scale image patches, with the
    SVM's stored γ (``'scale'``). ``"geometry"``: where it lies relative to the device's
    reference point located in the same capture (metres, base frame), divided by
    ``√2·length`` so that the SVM's RBF with γ = 1 is exp(−|Δ|² / 2·length²). ``"both"``: the two
    side by side, the appearance part scaled by √γ_a (γ_a = 1 / (dims · mean variance of the
    basis)), so that γ = 1 gives the product of an appearance and a geometry RBF kernel.
    """

    mode: str = "appearance"
    length: float = 0.006

    def __post_init__(self):
        if self.mode not in FEATURE_MODES:
            raise ValueError(f"The 'mode' parameter of FeatureSpace must be one of "
                             f"{FEATURE_MODES}. Got {self.mode!r} instead.")
        if not self.length > 0:
            raise ValueError(f"The 'length' parameter of FeatureSpace must be > 0. Got "
                             f"{self.length!r} instead.")

    @property
    def uses_geometry(self) -> bool:
        return self.mode != "appearance"

    def transform(self, raw: np.ndarray, geometry: np.ndarray | None, basis) -> np.ndarray:
        """Classifier features (M, d) from raw patch features (M, D) and geometry (M, 3)."""
        parts = []
        if self.mode in ("appearance", "both"):
            a = np.asarray(basis.transform(raw) if basis is not None else raw, np.float64)
            if self.mode == "both":
                a = a * np.sqrt(_appearance_gamma(basis, a))
            parts.append(a)
        if self.uses_geometry:
            if geometry is None:
                raise ValueError(f"feature mode {self.mode!r} needs the candidates' geometry")
            parts.append(np.asarray(geometry, np.float64).reshape(-1, 3)
                         / (np.sqrt(2.0) * self.length))
        return np.hstack(parts) if len(parts) > 1 else parts[0]

    def svm_overrides(self) -> dict[str, Any]:
        """Hyperparameters the space fixes (its features are pre-scaled for γ = 1)."""
        return {} if self.mode == "appearance" else {"gamma": 1.0}


def _appearance_gamma(basis, projected: np.ndarray) -> float:
    var = getattr(basis, "explained_variance_", None)
    if var is not None and len(var):
        return 1.0 / (len(var) * float(np.mean(var)))
    return 1.0 / (projected.shape[1] * max(float(projected.var()), 1e-12))


class SkillModels:
    """Fitted classifiers of ``store``'s skills, by (device, skill).

    ``get`` returns None while the skill lacks a success or a failure (an SVM needs both).
    """

    def __init__(self, store: Any, space: FeatureSpace | None = None, *, priors: Any = None,
                 prior_weight: float = 1.0, prior_half: float = 10.0,
                 supersede_radius: float = 0.0, supersede_factor: float = 0.2,
                 forget_radius: float = 0.0, window: int = 0, prior_kinds=(),
                 drift_radius: float = 0.0):
        self.store = store
        self.prior_kinds = tuple(prior_kinds)
        self.space = space or FeatureSpace()
        self.priors = priors if self.space.mode == "geometry" else None
        self.prior_weight, self.prior_half = float(prior_weight), float(prior_half)
        self.supersede_radius, self.supersede_factor = float(supersede_radius), \
            float(supersede_factor)
        self.forget_radius = float(forget_radius)
        self.window = int(window)
        self.drift_radius = float(drift_radius)
        self.drifts: dict[tuple[str, str], Drift] = {}
        self._drift_memo: dict[tuple[str, str], tuple[tuple, Drift]] = {}
        self._cache: dict[tuple[str, str, int], tuple[tuple, BalancedSVM | None]] = {}

    def get(self, device: str, skill: str) -> BalancedSVM | None:
        """The classifier of (device, skill), refitted if its examples changed."""
        return self._cached(device, skill, 0)

    def earlier(self, device: str, skill: str, k: int) -> BalancedSVM | None:
        """The classifier fitted without the last ``k`` usable examples (what the learner
        believed ``k`` labels ago); None when those lack a success or a failure."""
        return self._cached(device, skill, int(k))

    def _cached(self, device: str, skill: str, drop: int) -> BalancedSVM | None:
        key = self.store.state_key(device, skill)
        cached = self._cache.get((device, skill, drop))
        if cached is not None and cached[0] == key:
            return cached[1]
        count, _, n_pos, _ = key
        svm = None
        if 0 < n_pos < count or self.priors is not None:
            svm = self._fit(device, skill, drop)
        self._cache[(device, skill, drop)] = (key, svm)
        return svm

    def features(self, device: str, skill: str, raw: np.ndarray,
                 geometry: np.ndarray | None = None) -> np.ndarray:
        """Candidates as the classifier of (device, skill) sees them."""
        record = self.store.skill_record(device, skill)
        return self.space.transform(raw, geometry, None if record is None else record.basis)

    def _fit(self, device: str, skill: str, drop: int = 0) -> BalancedSVM | None:
        record = self.store.skill_record(device, skill)
        basis = None if record is None else record.basis
        raw, geometry, y, origins = self._own_examples(device, skill, basis)
        n_own = len(y)              # the borrowed examples' weight follows all own labels, so
        if drop:                    # that the classifier of k labels ago differs by them only
            raw = None if raw is None else raw[:-drop]
            geometry, y, origins = geometry[:-drop], y[:-drop], origins[:-drop]
        every = not drop and not self.window        # the examples success_offset reads
        drift = self._drift(device, skill, geometry, y, origins, record=not drop,
                            memo=every)
        geometry = _moved(geometry, drift)
        weights = supersede_weights(geometry, y, radius=self.supersede_radius,
                                    factor=self.supersede_factor,
                                    forget_radius=self.forget_radius,
                                    superseding=origins == "runtime") \
            if self.space.uses_geometry else np.ones(len(y))
        borrowed = self.borrowed(device, skill)
        if len(borrowed):
            geometry = np.vstack([geometry, borrowed.geometry + drift.offset])
            y = np.concatenate([y, borrowed.labels])
            weights = np.concatenate([weights, prior_weights(
                len(borrowed), n_own, weight=self.prior_weight, half=self.prior_half)])
        if not 0 < int(y.sum()) < len(y):
            return None
        X = self.space.transform(raw, geometry, basis)
        hyperparams = dict(record.hyperparams) if record is not None else {}
        hyperparams.update(self.space.svm_overrides())
        try:
            svm = BalancedSVM(**hyperparams)
        except TypeError as e:
            raise StoreError(f"{self.store.path}: stored hyperparameters of {device}/{skill} "
                             f"{hyperparams} do not fit BalancedSVM: {e}") from e
        return svm.fit(X, y, sample_weight=None if np.all(weights == 1.0) else weights)

    def _own_examples(self, device: str, skill: str, basis
                      ) -> tuple[np.ndarray | None, np.ndarray, np.ndarray, np.ndarray]:
        """The device's own usable examples, in time order — with a ``window``, only the newest
        ``window // 2`` successes and as many failures, so that a store that has grown for years
        still has both sides of the boundary and costs a bounded fit: raw features (None when
        the space does not look at them), geometry (n, 3; only those with a located reference
        when the space needs geometry), labels and origins."""
        per_class = self.window // 2 if self.window else 0
        if self.space.mode == "geometry":      # the features are not needed: a light query
            points, references, y, origins = self.store.example_places(
                device, skill, newest_per_class=per_class, located_only=True)
            raw = None
        else:
            data = self.store.example_arrays(device, skill, usable_only=True)
            raw, y = data["features"], data["labels"]
            points, references, origins = data["points"], data["references"], data["origins"]
            if basis is not None and len(raw) and raw.shape[1] != basis.n_features_in_:
                raise StoreError(f"{self.store.path}: examples of {device}/{skill} have "
                                 f"{raw.shape[1]} features but its PCA basis expects "
                                 f"{basis.n_features_in_}")
        geometry = points - references
        if self.space.uses_geometry:        # examples without a located reference cannot count
            keep = np.all(np.isfinite(geometry), axis=1)
            geometry, y, origins = geometry[keep], y[keep], origins[keep]
            raw = None if raw is None else raw[keep]
        if per_class:
            keep = newest_per_class(y, per_class)
            geometry, y, origins = geometry[keep], y[keep], origins[keep]
            raw = None if raw is None else raw[keep]
        return raw, geometry, y, origins

    def success_offset(self, device: str, skill: str) -> np.ndarray:
        """Where the skill's own successes lie relative to the device's located reference, on
        average (zero before the first) — each weighted as the classifier weighs it, so that
        old successes that runtime failures have since contradicted (an arm that drifted)
        stop pulling the centre of the next search back to where the skill used to work."""
        geometry, y, origins = self._located_places(device, skill)
        wins = y == 1
        if not wins.any():
            return np.zeros(3)
        weights = supersede_weights(geometry, y, radius=self.supersede_radius,
                                    factor=self.supersede_factor,
                                    forget_radius=self.forget_radius,
                                    superseding=origins == "runtime")[wins]
        if np.all(weights == 1.0):
            return geometry[wins].mean(axis=0)
        return np.average(geometry[wins], axis=0, weights=weights)

    def runtime_places(self, device: str, skill: str, newest: int
                       ) -> tuple[np.ndarray, np.ndarray]:
        """The skill's newest ``newest`` runtime labels: their places relative to the device's
        located reference (moved by the arm's drift where the classifier moves them) and their
        outcomes, in time order."""
        geometry, y, origins = self._located_places(device, skill)
        runtime = np.flatnonzero(origins == "runtime")[-int(newest):] if newest > 0 else \
            np.zeros(0, int)
        return geometry[runtime], y[runtime]

    def _located_places(self, device: str, skill: str
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Every usable example of the skill with a located reference: its place relative to
        the reference (moved by the arm's drift where the classifier moves it), label and
        origin, in time order."""
        points, references, y, origins = self.store.example_places(device, skill,
                                                                   located_only=True)
        geometry = points - references
        keep = np.all(np.isfinite(geometry), axis=1)
        geometry, y, origins = geometry[keep], y[keep], origins[keep]
        geometry = _moved(geometry, self._drift(device, skill, geometry, y, origins,
                                                record=False, memo=True))
        return geometry, y, origins

    def _drift(self, device: str, skill: str, geometry: np.ndarray, y: np.ndarray,
               origins: np.ndarray, *, record: bool, memo: bool = False) -> Drift:
        """The arm drift the skill's newest runtime labels show (``drift_radius`` 0: none).
        ``memo``: these are all the skill's usable located examples — the estimate is kept
        until the store's examples of the skill change (the fit and the search centre after
        one label ask for the same one)."""
        if not (self.drift_radius > 0 and self.space.uses_geometry):
            return Drift(len(y), np.zeros(3))
        key = self.store.state_key(device, skill) if memo else None
        kept = self._drift_memo.get((device, skill))
        if key is not None and kept is not None and kept[0] == key and kept[1].since <= len(y):
            drift = kept[1]
        else:
            drift = estimate_drift(geometry, y, origins == "runtime", length=self.space.length,
                                   radius=self.drift_radius)
            if key is not None:
                self._drift_memo[(device, skill)] = (key, drift)
        if record:
            self.drifts[(device, skill)] = drift
        return drift

    def borrowed(self, device: str, skill: str):
        """The examples borrowed from other devices of this device's kind (none without a
        prior source, for a device the store does not know, or for a kind not in
        ``prior_kinds`` when that is given)."""
        from learning.priors import PriorExamples
        if self.priors is None:
            return PriorExamples.empty()
        try:
            record = self.store.device(device)
        except StoreError:
            return PriorExamples.empty()
        if self.prior_kinds and record.kind not in self.prior_kinds:
            return PriorExamples.empty()
        return self.priors.examples(record.kind, skill, home=record.home, device=device)


def _moved(geometry: np.ndarray, drift: Drift) -> np.ndarray:
    """``geometry`` with the examples before the drift moved by its offset."""
    if not drift.found:
        return geometry
    geometry = np.array(geometry, float)
    geometry[:drift.since] += drift.offset
    return geometry
