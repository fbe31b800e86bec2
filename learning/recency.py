"""Newer labels win where the world changed: down-weighting examples that later ones contradict.

A lifelong learner meets a world that drifts — an arm's calibration shifts by 2 cm, a switch is
replaced. Its old examples then say "success" where the skill now fails. When a newer example
lies within ``radius`` of an older one (in the device's frame) and disagrees with it, the older
one is *superseded*: its weight in the classifier is multiplied by ``factor``, once for every
newer example that contradicts it. Examples nothing contradicts keep their weight, so a world
that did not change is learned as before.
"""
from __future__ import annotations

import numpy as np

__all__ = ["supersede_weights"]


def supersede_weights(positions: np.ndarray, labels: np.ndarray, *, radius: float,
                      factor: float, forget_radius: float = 0.0,
                      superseding: np.ndarray | None = None) -> np.ndarray:
    """Weights (n,) for examples in time order. An example that contradicts an older one within
    ``radius`` multiplies by ``factor`` the weight of every older example with the other label
    within ``radius`` — and, with ``forget_radius`` > ``radius``, of every older example of
    either label within ``forget_radius``: the world changed there, so what the robot knew of
    the neighbourhood is doubtful too. ``superseding`` (n,) bool says which examples may do so
    (default all; the executive lets only what it learned while operating the device supersede,
    since labels on the boundary contradict each other while it practises). ``radius`` 0 gives
    all ones."""
    positions = np.asarray(positions, float).reshape(-1, 3)
    labels = np.asarray(labels).reshape(-1)
    n = len(labels)
    weights = np.ones(n)
    if radius <= 0 or n < 2:
        return weights
    from scipy.spatial import cKDTree
    tree = cKDTree(positions)
    wide = max(radius, forget_radius)
    may = np.ones(n, bool) if superseding is None else np.asarray(superseding, bool)
    for j, near in enumerate(tree.query_ball_point(positions, r=wide)):
        if not may[j]:
            continue
        older = [i for i in near if i < j]
        if not older:
            continue
        close = np.linalg.norm(positions[older] - positions[j], axis=1) <= radius
        contradicted = [i for i, c in zip(older, close) if c and labels[i] != labels[j]]
        if not contradicted:
            continue
        doubtful = older if forget_radius > radius else contradicted
        weights[doubtful] *= factor
    return weights
