"""Learning curves: balanced accuracy on a held-out labelled set vs the number of labels.

The curve of a learner refits its SVM on the first n examples it labelled (in the order it
labelled them) for growing n; balanced accuracy, because "always fail" scores a high plain
accuracy on devices where most candidates fail.
"""
from __future__ import annotations

import numpy as np
from sklearn.metrics import balanced_accuracy_score

from learning.svm import BalancedSVM

__all__ = ["learning_curve", "labels_to_reach", "label_ratio"]


def _steps(total: int, points: int = 12) -> list[int]:
    grid = np.unique(np.linspace(2, total, min(points, max(1, total - 1))).round().astype(int))
    return [int(n) for n in grid if n >= 2]


def learning_curve(store, device: str, skill: str, heldout, *, space, points: int = 12
                   ) -> list[tuple[int, float]]:
    """(labels, balanced accuracy on ``heldout``) for growing prefixes of the stored examples
    (runtime examples excluded), in the classifier feature ``space``; 0.5 (chance) while a
    prefix lacks one of the classes."""
    data = store.example_arrays(device, skill)
    keep = data["origins"] != "runtime"
    if not keep.any() or len(np.unique(heldout.labels)) < 2:
        return []
    record = store.skill_record(device, skill)
    basis = record.basis if record is not None else None
    hyper = dict(record.hyperparams) if record is not None else {}
    hyper.update(space.svm_overrides())
    geometry = (data["points"] - data["references"])[keep]
    X = data["features"][keep]
    y = data["labels"][keep].astype(int)
    if space.uses_geometry:
        usable = np.all(np.isfinite(geometry), axis=1)
        X, y, geometry = X[usable], y[usable], geometry[usable]
    X = space.transform(X, geometry, basis)
    Xh = heldout.features(space, basis)
    curve = []
    for n in _steps(len(y), points):
        if len(np.unique(y[:n])) < 2:
            curve.append((n, 0.5))
            continue
        svm = BalancedSVM(**hyper).fit(X[:n], y[:n])
        curve.append((n, float(balanced_accuracy_score(heldout.labels.astype(int),
                                                       svm.predict(Xh)))))
    return curve


def labels_to_reach(curve, target: float) -> int | None:
    """Fewest labels at which ``curve`` reaches ``target`` accuracy (None: never)."""
    for n, acc in curve:
        if acc >= target - 1e-9:
            return n
    return None


def label_ratio(active, random, shared: int = 0, chance: float = 0.55) -> dict:
    """Practice labels the random learner needs for the active learner's accuracy, over the
    practice labels the active learner needed. The target is the lower of the two final
    accuracies, so both curves reach it; ``shared`` labels (the common home tour) are not
    counted. No ratio when the target is about chance (one learner never learned). A ratio > 1
    means active learning needs fewer labels."""
    if not active or not random:
        return {"target": None, "active": None, "random": None, "ratio": None}
    target = min(active[-1][1], random[-1][1])
    n_active, n_random = labels_to_reach(active, target), labels_to_reach(random, target)
    n_active = None if n_active is None else max(1, n_active - shared)
    n_random = None if n_random is None else max(1, n_random - shared)
    ratio = (n_random / n_active) if n_active and n_random and target > chance else None
    return {"target": target, "active": n_active, "random": n_random, "ratio": ratio}
