"""Where to act at execution time: the density mode of the candidates predicted to succeed."""
from __future__ import annotations

import numpy as np
from scipy.stats import gaussian_kde

from learning.svm import single_blas_thread

__all__ = ["choose_point", "deepest_point", "still_working", "MIN_POSITIVES", "CHOICES",
           "DEPTH_FROM"]

CHOICES = ("kde", "deepest")
DEPTH_FROM = ("margin", "boundary")

MIN_POSITIVES = 4       # a 3-D density estimate needs more points than dimensions


def choose_point(points: np.ndarray, decision: np.ndarray, bandwidth=None,
                 weights: np.ndarray | str | None = None) -> tuple[int, str]:
    """Index of the candidate to act at, and a human-readable reason.

    Among candidates with ``decision`` > 0, a Gaussian kernel density estimate
    (``scipy.stats.gaussian_kde``, ``bandwidth`` passed as its ``bw_method``) over their 3D
    ``points`` is evaluated at each of them; the densest one is the mode and is returned (it is
    the positive candidate nearest the mode). Positives that span fewer than 3 dimensions (all on
    a plane or a line, as on a flat wall) are handled by estimating the density in the subspace
    they span. With no positive, or too few to estimate a density (no more than the dimensions
    they span, or fewer than MIN_POSITIVES), the candidate with the largest decision value is
    returned and the reason says so.

    ``weights`` weights the positives in the density estimate: None (the paper) counts each
    equally, so the mode follows the candidate sampling density (pulled towards the search
    prior's centre, often onto the edge of the success region); ``"decision"`` weights each by
    its decision value, which moves the mode into the region's interior; an (M,) array gives
    explicit weights.
    """
    with single_blas_thread():
        return _choose_point(points, decision, bandwidth, weights)


def _choose_point(points: np.ndarray, decision: np.ndarray, bandwidth, weights
                  ) -> tuple[int, str]:
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    decision = np.asarray(decision, dtype=np.float64).reshape(-1)
    if len(points) == 0 or len(points) != len(decision):
        raise ValueError(f"choose_point needs as many points as decision values (> 0); got "
                         f"{len(points)} and {len(decision)}")
    positive = np.flatnonzero(decision > 0)
    best = int(np.argmax(decision))
    if positive.size == 0:
        return best, (f"no candidate predicted to succeed: taking the largest decision value "
                      f"{decision[best]:.3f}")
    coords = _spanned_coordinates(points[positive])
    dims = coords.shape[1]
    if dims == 0:
        return int(positive[np.argmax(decision[positive])]), (
            f"{positive.size} positive candidates at one point: taking it")
    if positive.size <= max(dims, MIN_POSITIVES - 1):
        return best, (f"only {positive.size} positive candidates (too few for a density "
                      f"estimate): taking the largest decision value {decision[best]:.3f}")
    try:
        w = _positive_weights(weights, decision, positive)
        kde = gaussian_kde(coords.T, bw_method=bandwidth, weights=w)
        density = kde(coords.T)
    except np.linalg.LinAlgError:
        return best, (f"density estimate over {positive.size} positive candidates failed "
                      f"(singular): taking the largest decision value {decision[best]:.3f}")
    mode = int(positive[np.argmax(density)])
    weighting = "" if weights is None else (
        ", weighted by decision" if isinstance(weights, str) else ", weighted")
    return mode, f"density mode of {positive.size} positive candidates ({dims}-D KDE{weighting})"


def _positive_weights(weights, decision: np.ndarray, positive: np.ndarray) -> np.ndarray | None:
    if weights is None:
        return None
    if isinstance(weights, str):
        if weights != "decision":
            raise ValueError(f"weights must be None, 'decision' or an array; got {weights!r}")
        return decision[positive]
    w = np.asarray(weights, dtype=np.float64).reshape(-1)
    if w.shape != decision.shape or np.any(w[positive] < 0) or not w[positive].sum() > 0:
        raise ValueError("weights must be one non-negative value per candidate, not all zero "
                         "on the positives")
    return w[positive]


def _spanned_coordinates(p: np.ndarray, rel_tol: float = 1e-6) -> np.ndarray:
    """Coordinates of ``p`` in the affine subspace it spans (drops flat directions)."""
    centred = p - p.mean(axis=0)
    if len(p) < 2:
        return centred[:, :0]
    _, s, vt = np.linalg.svd(centred, full_matrices=False)
    scale = max(float(s[0]), 1e-300)
    keep = s > max(rel_tol * scale, 1e-9)
    return centred @ vt[keep].T


def deepest_point(points: np.ndarray, decision: np.ndarray, *, tie: float = 0.001,
                  margin: float = 0.0, rate: np.ndarray | None = None,
                  rate_tolerance: float = 1.0, without_boundary: str = "largest",
                  preferred: np.ndarray | None = None, depth_from: str = "margin"
                  ) -> tuple[int, str]:
    """Index of the candidate predicted to succeed that lies farthest from every candidate
    predicted to fail (the centre of the largest empty circle of the success region), and a
    reason. Execution noise and localisation error move the finger a few millimetres; this
    point has the most room for them. Candidates within ``tie`` metres of the deepest one are
    told apart by their decision value. ``margin`` > 0 takes only candidates with a decision
    above it (the uncertain rim of the region is not acted at); ``depth_from`` says what the
    depth is measured from: ``"margin"``, every candidate below the margin (the rim counts as
    failure too), or ``"boundary"``, every candidate predicted to fail (decision <= 0; where
    none is in view, as ``"margin"``) — the classifier is most confident where its labels
    cluster, on the region's boundary, so with ``"margin"`` the deepest point of a confident
    patch there can still lie at the boundary. With no candidate below the margin (no boundary
    in view) or no predicted success, the largest decision value is taken. ``preferred`` (M,)
    bool: where some of the predicted successes are preferred (:func:`still_working`), the
    deepest of those, still measured from every predicted failure."""
    from scipy.spatial import cKDTree
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    decision = np.asarray(decision, dtype=np.float64).reshape(-1)
    if len(points) == 0 or len(points) != len(decision):
        raise ValueError(f"deepest_point needs as many points as decision values (> 0); got "
                         f"{len(points)} and {len(decision)}")
    positive = decision > margin
    if not positive.any():
        positive = decision > 0
    if without_boundary not in ("mode", "largest"):
        raise ValueError(f"without_boundary must be 'mode' or 'largest'; got {without_boundary!r}")
    if depth_from not in DEPTH_FROM:
        raise ValueError(f"depth_from must be {' or '.join(map(repr, DEPTH_FROM))}; got "
                         f"{depth_from!r}")
    best = int(np.argmax(decision))
    if positive.all() and without_boundary == "mode":
        likely = _likely(rate, rate_tolerance, np.arange(len(points)))
        i, reason = choose_point(points, np.where(likely, 1.0, -1.0))
        return i, f"every candidate predicted to succeed: {reason}"
    if not positive.any() or positive.all():
        what = "no candidate predicted to succeed" if not positive.any() else \
            "every candidate predicted to succeed"
        return best, f"{what}: taking the largest decision value {decision[best]:.3f}"
    candidates = np.flatnonzero(positive)
    failing = ~positive
    if depth_from == "boundary" and np.any(decision <= 0):
        failing = decision <= 0
    depth = cKDTree(points[failing]).query(points[candidates], k=1)[0]
    note = ""
    if preferred is not None:
        keep = np.asarray(preferred, bool).reshape(-1)[candidates]
        if keep.any() and not keep.all():
            note = f", of the {keep.sum()} where it has worked since it last failed"
            candidates, depth = candidates[keep], depth[keep]
    likely = _likely(rate, rate_tolerance, candidates)
    if not likely.all():
        kept = np.asarray(rate, dtype=np.float64).reshape(-1)[candidates[likely]]
        note += (f", of the {likely.sum()} whose neighbours succeeded most often "
                 f"({kept.min():.2f}–{kept.max():.2f})")
        candidates, depth = candidates[likely], depth[likely]
    deep = depth >= depth.max() - tie
    chosen = int(candidates[deep][np.argmax(decision[candidates[deep]])])
    return chosen, (f"deepest of {positive.sum()} positive candidates{note}: "
                    f"{depth.max() * 100:.1f} cm from the nearest predicted failure")


def _likely(rate: np.ndarray | None, tolerance: float, candidates: np.ndarray) -> np.ndarray:
    """Which of ``candidates`` have a ``rate`` within ``tolerance`` of their best (all of them
    without a rate or with tolerance >= 1; a negative tolerance counts as 0, so the best are
    always kept)."""
    if rate is None or tolerance >= 1.0:
        return np.ones(len(candidates), bool)
    r = np.asarray(rate, dtype=np.float64).reshape(-1)[candidates]
    return r >= r.max() - max(float(tolerance), 0.0)


def still_working(candidates: np.ndarray, places: np.ndarray, labels: np.ndarray, *,
                  radius: float) -> np.ndarray:
    """Which ``candidates`` (M, 3) lie within ``radius`` of a place where the skill succeeded
    that no later failure within ``radius`` has contradicted — ``places`` (n, 3) and ``labels``
    (n,) in time order, all in one frame (the device's located reference). After the world
    changes (an arm that drifted), these are where the robot has acted well since: the old
    examples the change made wrong still stand wherever no new label has reached them."""
    from scipy.spatial import cKDTree
    candidates = np.asarray(candidates, np.float64).reshape(-1, 3)
    places = np.asarray(places, np.float64).reshape(-1, 3)
    labels = np.asarray(labels).reshape(-1).astype(bool)
    if len(candidates) == 0 or not labels.any() or radius <= 0:
        return np.zeros(len(candidates), bool)
    standing = []
    for i in np.flatnonzero(labels):
        later = places[i + 1:][~labels[i + 1:]]
        if not len(later) or np.min(np.linalg.norm(later - places[i], axis=1)) > radius:
            standing.append(i)
    if not standing:
        return np.zeros(len(candidates), bool)
    gaps = cKDTree(places[standing]).query(candidates, k=1)[0]
    return gaps <= radius
