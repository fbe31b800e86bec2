"""Candidate 3D points drawn from a cloud with a Gaussian search prior."""
from __future__ import annotations

import numpy as np

from perception.errors import PerceptionError
from perception.cloud import RegisteredCloud

__all__ = ["sample_candidates", "prior_log_weights"]


def prior_log_weights(points: np.ndarray, reference: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """Log of the unnormalised N(reference, diag(sigma²)) density at each point."""
    z = (np.asarray(points, dtype=np.float64) - np.asarray(reference, dtype=np.float64)) \
        / np.asarray(sigma, dtype=np.float64)
    return -0.5 * np.einsum("ij,ij->i", z, z)


def sample_candidates(cloud: RegisteredCloud, reference: np.ndarray, sigma, count: int,
                      rng: np.random.Generator, *, max_sigmas: float = 6.0,
                      allowed: np.ndarray | None = None) -> np.ndarray:
    """Draw up to ``count`` distinct cloud indices, each with probability ∝ N(reference, diag(σ²)).

    Sampling is without replacement, in the sequential sense (draw one, remove it, renormalise),
    implemented exactly with Gumbel top-k keys. Points further than ``max_sigmas`` (Mahalanobis)
    from the reference have no usable weight and are never drawn, so fewer than ``count`` indices
    come back when fewer points are usable. Raises :class:`PerceptionError` when no point is usable
    (the reference is far outside the cloud). ``allowed`` (N,) bool restricts the draw to those
    points (e.g. the device's region). The result is in draw order.
    """
    reference = np.asarray(reference, dtype=np.float64).reshape(3)
    sigma = np.broadcast_to(np.asarray(sigma, dtype=np.float64), (3,))
    if np.any(sigma <= 0) or not np.all(np.isfinite(sigma)):
        raise ValueError(f"sigma must be three positive numbers; got {sigma.tolist()}")
    if count < 0:
        raise ValueError(f"count must be >= 0; got {count}")
    logw = prior_log_weights(cloud.points, reference, sigma)
    usable = logw >= -0.5 * max_sigmas ** 2
    if allowed is not None:
        usable &= np.asarray(allowed, bool)
    usable = np.flatnonzero(usable)
    if usable.size == 0:
        closest = float(np.sqrt(-2.0 * logw.max())) if len(logw) else float("inf")
        raise PerceptionError(
            f"reference {np.round(reference, 3).tolist()} is far outside the point cloud "
            f"{cloud.frame_id or ''}: the nearest point is {closest:.1f} sigma away "
            f"(sigma {sigma.tolist()}, limit {max_sigmas} sigma)")
    count = min(int(count), usable.size)
    if count == 0:
        return np.empty(0, dtype=np.int64)
    keys = logw[usable] + rng.gumbel(size=usable.size)
    if count < usable.size:
        top = np.argpartition(-keys, count - 1)[:count]
    else:
        top = np.arange(usable.size)
    top = top[np.argsort(-keys[top], kind="stable")]
    return usable[top]
