"""Where the success region may reach further than its labels: a probe before learning stops.

Active learning labels the candidates closest to the decision boundary, so a skill's successes
cluster along the edge of the success region where it meets the failures (the middle of a
rocker's paddle), and little is labelled inside. An RBF classifier predicts its bias far from
its labels — usually failure — so it predicts success only in a patch around the labelled
successes: execution then acts about a centimetre from where the patch ends, often where the
skill stops working too, and a base that stops a little differently misses. Before the stop
rule may end learning, :func:`widening_probe` asks for one more label where the region may go
on: next to a labelled success, farther from every labelled failure than any success so far.
A success there grows the region; a failure bounds it. It asks nothing once the predicted
success region holds a point ``depth`` from every predicted failure — room for the base's and
the arm's errors — or once no such place is left: each probe lies half a ``step`` or more from
every labelled success, so a run of successful probes covers new ground and ends.
"""
from __future__ import annotations

import numpy as np

__all__ = ["widening_probe", "predicted_depth"]


def predicted_depth(positions: np.ndarray, decision: np.ndarray) -> float:
    """How far the deepest candidate predicted to succeed (decision > 0) lies from every
    candidate predicted to fail (0 with no predicted success, infinite with no predicted
    failure)."""
    from scipy.spatial import cKDTree
    positive = np.asarray(decision, float).reshape(-1) > 0
    if not positive.any():
        return 0.0
    if positive.all():
        return float("inf")
    positions = np.asarray(positions, np.float64).reshape(-1, 3)
    return float(cKDTree(positions[~positive]).query(positions[positive], k=1)[0].max())


def widening_probe(positions: np.ndarray, decision: np.ndarray, tried: np.ndarray,
                   labels: np.ndarray, *, depth: float, step: float, gain: float = 0.005
                   ) -> tuple[int, str] | None:
    """The candidate to probe (an index into ``positions``) and why, or None.

    ``positions`` (M, 3) and ``decision`` (M,): the candidates and the classifier's decision
    values; ``tried`` (n, 3) and ``labels`` (n,): where the skill was tried and whether it
    succeeded — all in one frame (the device's located reference, metres). None when there is
    not yet a success and a failure, when the predicted success region already reaches
    ``depth`` from every predicted failure (:func:`predicted_depth`), or when no candidate is
    left that is predicted to fail although it lies between ``step`` / 2 and ``step`` from a
    labelled success and far from every labelled failure: ``depth``, or ``gain`` farther than
    the deepest labelled success, whichever is nearer. Otherwise the farthest such candidate
    from every labelled failure.
    """
    positions = np.asarray(positions, np.float64).reshape(-1, 3)
    decision = np.asarray(decision, np.float64).reshape(-1)
    tried = np.asarray(tried, np.float64).reshape(-1, 3)
    labels = np.asarray(labels).reshape(-1).astype(bool)
    if len(tried) != len(labels) or len(positions) != len(decision):
        raise ValueError(f"widening_probe needs one label per tried point and one decision "
                         f"per candidate; got {len(tried)} points, {len(labels)} labels, "
                         f"{len(positions)} candidates, {len(decision)} decisions")
    if depth <= 0 or len(positions) == 0 or labels.all() or not labels.any():
        return None
    reached = predicted_depth(positions, decision)
    if reached >= depth:
        return None
    from scipy.spatial import cKDTree
    failures = cKDTree(tried[~labels])
    deepest = float(failures.query(tried[labels], k=1)[0].max())
    to_failure = failures.query(positions, k=1)[0]
    to_success = cKDTree(tried[labels]).query(positions, k=1)[0]
    far = min(depth, deepest + gain)
    eligible = np.flatnonzero((decision <= 0) & (to_success >= step / 2)
                              & (to_success <= step) & (to_failure >= far))
    if eligible.size == 0:
        return None
    best = int(eligible[np.argmax(to_failure[eligible])])
    return best, (f"widening: {to_failure[best] * 100:.1f} cm from every failure, "
                  f"{to_success[best] * 100:.1f} cm from a success (the predicted success "
                  f"region reaches {reached * 100:.1f} cm from its predicted failures)")
