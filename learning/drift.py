"""An arm whose calibration drifted: the old examples still hold, one vector away.

When the arm's calibration shifts by a few centimetres, every point the robot commands lands
that far from where it used to. What the old examples say about the device is still true — only
displaced: the old successes now lie where the commanded point must go *minus* the drift. The
runtime labels after the drift then disagree with the old examples at their own places and
agree with them one vector away. :func:`estimate_drift` looks for that vector and for the label
where the disagreement began, so the classifier can move the older examples by it instead of
relearning the device from the new labels alone (which :mod:`learning.recency` does, one
contradicted neighbourhood at a time).

Each runtime label is scored by a Parzen vote of the examples before a candidate change point,
moved by a candidate vector: 1 for a vote of its class, 0 for the other, 1/2 where no example
is near. Only labels that the unmoved examples speak clearly about count (a label off the
examples, or on their boundary, says nothing about a drift). A vector is taken only when, from some change point on, it explains at
least ``min_gain`` more of those labels than no vector does, and most of them in all.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Drift", "estimate_drift", "offset_grid"]

NO_EVIDENCE = 0.1
"""Kernel mass (examples' worth) below which a vote says nothing (scored 1/2)."""
CLEAR = 0.6
"""A vote this far from even (|successes − failures| / both, class-balanced) speaks clearly; only
labels that the unmoved examples speak clearly about count for or against a drift — a label on
the boundary, where the localization's millimetres decide, says nothing about one."""


@dataclass(frozen=True)
class Drift:
    """Examples ``[0, since)`` are to be moved by ``offset`` (m); ``gain``: how many more of
    the runtime labels from ``since`` on the move explains."""

    since: int
    offset: np.ndarray
    gain: float = 0.0

    @property
    def found(self) -> bool:
        return bool(np.any(self.offset != 0.0))


def offset_grid(radius: float, step: float) -> np.ndarray:
    """Offsets (k, 3) on a cubic grid of ``step`` within ``radius`` of zero, zero first."""
    n = int(np.floor(radius / step + 1e-9))
    axis = np.arange(-n, n + 1) * step
    grid = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), -1).reshape(-1, 3)
    grid = grid[np.linalg.norm(grid, axis=1) <= radius + 1e-12]
    order = np.argsort(np.linalg.norm(grid, axis=1), kind="stable")
    return grid[order]


def estimate_drift(geometry: np.ndarray, labels: np.ndarray, runtime: np.ndarray, *,
                   length: float, radius: float = 0.03, step: float = 0.005,
                   recent: int = 24, min_gain: float = 2.0, min_share: float = 0.75,
                   min_offset: float = 0.01, most_unmoved: float = 0.5,
                   reference: int = 400) -> Drift:
    """The drift that the newest runtime labels show, if any.

    ``geometry`` (n, 3) are the examples' places relative to the device (time order),
    ``labels`` (n,) their outcomes, ``runtime`` (n,) bool which were learned while operating;
    ``length`` the vote's kernel length (m). Change points are the newest ``recent`` runtime
    labels; offsets the grid of ``step`` within ``radius``, at least ``min_offset`` long. No
    drift (``since`` = n, zero offset) unless the best one explains ``min_gain`` more of the
    runtime labels from its change point on than zero does, and ``min_share`` of them, where
    the unmoved examples explain at most ``most_unmoved`` of them (counting, each time, the
    labels that the unmoved examples speak clearly about), and they hold a success that the
    unmoved examples did not clearly expect. The votes read the ``reference`` examples before
    the oldest change point at most, so a store grown for years costs no more.
    """
    geometry = np.asarray(geometry, float).reshape(-1, 3)
    labels = np.asarray(labels).reshape(-1).astype(bool)
    runtime = np.asarray(runtime, bool).reshape(-1)
    n = len(labels)
    none = Drift(n, np.zeros(3))
    scored = np.flatnonzero(runtime)[-recent:]
    if radius <= 0 or len(scored) < 2 or n - len(scored) < 2:
        return none
    start = max(0, int(scored[0]) - reference)
    if start:
        found = estimate_drift(geometry[start:], labels[start:], runtime[start:], length=length,
                               radius=radius, step=step, recent=recent, min_gain=min_gain,
                               min_share=min_share, min_offset=min_offset,
                               most_unmoved=most_unmoved, reference=reference)
        return Drift(found.since + start, found.offset, found.gain) if found.found else none
    # [c, r]: runtime label r (from change point c on) as the examples before c vote on it;
    # only labels that the examples speak clearly about where they are count
    zero, seen = (a[0] for a in _matches(geometry, labels, scored, np.zeros((1, 3)), length))
    if not np.any(_from_each(seen * (1.0 - zero)) >= min_gain):
        return none                      # the labels agree with the examples where they are
    offsets = offset_grid(radius, step)
    offsets = offsets[np.linalg.norm(offsets, axis=1) >= min_offset - 1e-12]
    if not len(offsets):
        return none
    moved, _ = _matches(geometry, labels, scored, offsets, length)            # (k, m, m)
    right = _from_each(seen[None] * moved)                                     # (k, m)
    gain = right - _from_each(seen * zero)[None, :]
    clear = _from_each(seen)
    gain[right < min_share * clear[None, :]] = -np.inf
    # a drift leaves the unmoved examples wrong about most of the labels after it; a few
    # misses among many labels they explain are the boundary's, not a drift's
    gain[:, _from_each(seen * zero) > most_unmoved * clear] = -np.inf
    # and the robot succeeded somewhere the unmoved examples did not clearly expect it to:
    # failures alone (a device that broke, a safe zone that cut two pushes) say where the skill
    # does not work, not by how much the arm moved
    surprise = labels[scored] & ~((np.diag(seen) > 0) & (np.diag(zero) == 1.0))
    if not surprise.any():
        return none
    gain[:, np.cumsum(surprise[::-1])[::-1] == 0] = -np.inf
    # between equal gains, the offset that explains more of all the labels from c on
    overall = _from_each(moved) - _from_each(zero)[None, :]
    k, c = np.unravel_index(int(np.argmax(gain + 1e-3 * overall)), gain.shape)
    if not gain[k, c] >= min_gain:
        return none
    return Drift(int(scored[c]), offsets[k].copy(), float(gain[k, c]))


def _matches(geometry, labels, scored, offsets, length) -> tuple[np.ndarray, np.ndarray]:
    """Two (k, m, m) arrays: for offset k, change point c (the c-th scored label) and scored
    label r >= c, how the examples before the change point, moved by the offset, vote on r's
    label — 1 for its class, 0 for the other, 1/2 where no example is near — and whether the
    vote is clear (examples near, and ``CLEAR`` of one class); 0 where r < c."""
    m = len(scored)
    ends = np.asarray(scored, int)                       # examples before change point c
    pos_before = np.concatenate([[0], np.cumsum(labels)])
    out = np.zeros((len(offsets), m, m))
    near = np.zeros((len(offsets), m, m))
    for r in range(m):
        end = int(ends[r])
        queries = geometry[end] - offsets                                     # (k, 3)
        d2 = ((queries[:, None, :] - geometry[None, :end, :]) ** 2).sum(-1)   # (k, end)
        kernel = np.exp(-d2 / (2.0 * length ** 2))
        cum_pos = np.concatenate([np.zeros((len(offsets), 1)),
                                  np.cumsum(kernel * labels[:end], axis=1)], axis=1)
        cum_all = np.concatenate([np.zeros((len(offsets), 1)),
                                  np.cumsum(kernel, axis=1)], axis=1)
        upto = ends[:r + 1]                                                    # (c,)
        n_pos = np.maximum(pos_before[upto], 1)
        n_neg = np.maximum(upto - pos_before[upto], 1)
        mass = cum_all[:, upto]                                                # (k, c)
        pos, neg = cum_pos[:, upto] / n_pos, (mass - cum_pos[:, upto]) / n_neg
        purity = (pos - neg) / np.maximum(pos + neg, 1e-300)     # -1 all failures, 1 successes
        said = purity > 0 if labels[end] else purity < 0
        out[:, :r + 1, r] = np.where(mass < NO_EVIDENCE, 0.5, said.astype(float))
        near[:, :r + 1, r] = (mass >= NO_EVIDENCE) & (np.abs(purity) >= CLEAR)
    return out, near


def _from_each(matches: np.ndarray) -> np.ndarray:
    """Sum over r >= c of matches[..., c, r], for each change point c."""
    return np.triu(matches).sum(-1)
