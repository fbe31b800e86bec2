"""Which candidate to label next: query strategies behind one protocol, found by registration.

A :class:`QueryStrategy` looks at a :class:`Query` — the untried candidates as the classifier
sees them, the classifier, the labels so far, where the skill was already tried — and returns a
:class:`Pick`: a candidate, or none because the learner has converged (only strategies with
``can_converge``) or there is nothing to pick. The built-ins are registered in the entry-point
group ``homeskills.strategies`` exactly as a third party's would be:

- ``active`` — Schohn & Cohn: the candidate closest to the decision boundary; its stop rule is
  the paper's (``stop="support_margin"``: nothing closer than the support vectors) or
  stabilising predictions (``stop="stable"``: the last labels no longer change what the
  classifier predicts for this view's candidates; Bloodgood & Vijay-Shanker 2009);
- ``closest`` — the closest candidate, never converging (a baseline);
- ``random`` — a uniform candidate (a baseline);
- ``explore`` — a candidate drawn from the search prior, never within ``spacing`` of a point
  already tried (the home tour, where there is no classifier yet).

Where the point is finally *acted* at during execution is not a query strategy: see
:func:`learning.choice.choose_point`.
"""
from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, Callable, ClassVar

import numpy as np

from homeskills.plugins import PluginRegistry
from learning.active import Pick, closest_to_boundary, schohn_cohn

__all__ = ["Query", "Pick", "QueryStrategy", "StrategyRegistry", "Active", "Closest", "Random",
           "Explore", "ENTRY_POINT_GROUP", "STOP_RULES"]

ENTRY_POINT_GROUP = "homeskills.strategies"
STOP_RULES = ("support_margin", "stable")


@dataclass(frozen=True, eq=False)
class Query:
    """What a strategy may look at to pick the next candidate.

    ``features`` (M, d): the untried candidates as the classifier sees them; ``model``: the
    fitted classifier (None before the skill has a success and a failure); ``counts``:
    (failures, successes) labelled so far; ``positions`` (M, 3) and ``tried`` (K, 3): the
    candidates and the points already tried, in the device's frame (metres), when known;
    ``earlier(k)``: the classifier fitted without its last k labels (None when unknown);
    ``tried_labels`` (K,): whether the skill succeeded at each of ``tried``, when known.
    """

    features: np.ndarray
    rng: np.random.Generator
    model: Any = None
    counts: tuple[int, int] = (0, 0)
    positions: np.ndarray | None = None
    tried: np.ndarray | None = None
    earlier: Callable[[int], Any] | None = None
    tried_labels: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.features)


class QueryStrategy(ABC):
    """The protocol of a query strategy; ``__init__`` keyword arguments are its settings."""

    name: ClassVar[str] = ""
    summary: ClassVar[str] = ""
    can_converge: ClassVar[bool] = False

    @abstractmethod
    def select(self, query: Query) -> Pick:
        """The candidate to label next (``Pick.index`` into ``query.features``)."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}({', '.join(f'{k}={v!r}' for k, v in vars(self).items())})"


class Active(QueryStrategy):
    """Schohn & Cohn: closest to the boundary, until the stop rule says the learner converged.

    ``min_per_class``: the stop rule is overridden (``Pick.guarded``) while either class has
    fewer labels (with ``stop="stable"``, a skill with 4 × that many successes needs no more
    failures: it hardly ever fails); ``refuse_one_sided``: nor does it stop while the classifier
    predicts one class for every candidate (with ``"stable"``, only failures everywhere). ``stop``: ``"support_margin"`` (the paper) or ``"stable"`` (the
    classifier without its last ``stable_labels`` labels agrees with the current one on this
    view's candidates with Cohen's κ ≥ ``stable_kappa``). ``widen_depth`` > 0 (the paper: 0):
    where the stop rule would end learning, first a widening probe
    (:func:`learning.widening.widening_probe`, within ``widen_step`` of a success) while the
    predicted success region holds no point that far from every predicted failure.
    """

    name = "active"
    summary = "closest to the decision boundary (Schohn & Cohn), until converged"
    can_converge = True

    def __init__(self, stop: str = "support_margin", min_per_class: int = 5,
                 refuse_one_sided: bool = True, stable_labels: int = 3,
                 stable_kappa: float = 0.9, widen_depth: float = 0.0,
                 widen_step: float = 0.015):
        if stop not in STOP_RULES:
            raise ValueError(f"The 'stop' parameter of Active must be one of {STOP_RULES}. "
                             f"Got {stop!r} instead.")
        self.stop = stop
        self.min_per_class = int(min_per_class)
        self.refuse_one_sided = bool(refuse_one_sided)
        self.stable_labels = int(stable_labels)
        self.stable_kappa = float(stable_kappa)
        self.widen_depth = float(widen_depth)
        self.widen_step = float(widen_step)

    def select(self, query: Query) -> Pick:
        if len(query) == 0:
            return Pick(None, False, "no unlabelled candidates left")
        if query.model is None:
            return Random().select(query)
        if self.stop == "support_margin":
            pick = schohn_cohn(query.model, query.features, labelled_counts=query.counts,
                               min_per_class=self.min_per_class,
                               refuse_one_sided=self.refuse_one_sided)
        else:
            pick = self._stable(query)
        if pick.index is None and pick.converged:
            return self._widened(query, pick)
        return pick

    def _widened(self, query: Query, converged: Pick) -> Pick:
        """A widening probe instead of stopping, where one is due; else ``converged``."""
        if (self.widen_depth <= 0 or query.positions is None or query.tried is None
                or query.tried_labels is None):
            return converged
        from learning.widening import widening_probe
        decision = np.asarray(query.model.decision_function(query.features), float)
        probe = widening_probe(query.positions, decision, query.tried, query.tried_labels,
                               depth=self.widen_depth, step=self.widen_step)
        if probe is None:
            return converged
        index, reason = probe
        return Pick(index, False, f"{reason}; then {converged.reason}",
                    abs(float(decision[index])))

    def _stable(self, query: Query) -> Pick:
        decision = np.asarray(query.model.decision_function(query.features), float)
        best = closest_to_boundary(decision)
        margin = float(abs(decision[best]))
        n_neg, n_pos = query.counts
        # a skill that has succeeded many times and hardly ever failed (a drawer closes wherever
        # it is pushed) has no more failures to find: its few are enough
        rarely_fails = n_pos >= 4 * self.min_per_class
        positive = decision > 0
        kappa = self._kappa(query, positive)
        stable = kappa is not None and kappa >= self.stable_kappa
        if n_pos < self.min_per_class or (n_neg < self.min_per_class and not rarely_fails):
            return Pick(best, False, f"closest to the boundary |d| = {margin:.3f} (only "
                                     f"{n_neg} failures / {n_pos} successes so far)", margin,
                        guarded=stable)
        if self.refuse_one_sided and (not positive.any()
                                      or (positive.all() and not rarely_fails)):
            side = "successes" if positive.all() else "failures"
            return Pick(best, False, f"closest to the boundary |d| = {margin:.3f} (the "
                                     f"classifier predicts only {side} here)", margin,
                        guarded=stable)
        if kappa is None:
            return Pick(best, False, f"closest to the boundary |d| = {margin:.3f}", margin)
        if stable:
            return Pick(None, True, f"converged: the last {self.stable_labels} labels changed "
                                    f"the predictions here by little (κ = {kappa:.3f} ≥ "
                                    f"{self.stable_kappa})", margin)
        return Pick(best, False, f"closest to the boundary |d| = {margin:.3f} (κ = {kappa:.3f}"
                                 f" < {self.stable_kappa})", margin)


    def _kappa(self, query: Query, positive: np.ndarray) -> float | None:
        """Agreement of the classifier of ``stable_labels`` labels ago with the current one
        on this view's candidates (None when there was none)."""
        earlier = query.earlier(self.stable_labels) if query.earlier is not None else None
        if earlier is None:
            return None
        before = np.asarray(earlier.decision_function(query.features), float) > 0
        return cohen_kappa(positive, before)


class Closest(QueryStrategy):
    """Always the candidate closest to the boundary; never converges (a baseline)."""

    name = "closest"
    summary = "closest to the decision boundary, never converging (baseline)"

    def select(self, query: Query) -> Pick:
        if len(query) == 0:
            return Pick(None, False, "no unlabelled candidates left")
        if query.model is None:
            return Random().select(query)
        margins = np.abs(np.asarray(query.model.decision_function(query.features), float))
        best = closest_to_boundary(margins)
        return Pick(best, False, f"closest to the boundary: |d| = {margins[best]:.4f}",
                    float(margins[best]))


class Random(QueryStrategy):
    """A uniformly random candidate; never converges (a baseline)."""

    name = "random"
    summary = "a uniformly random candidate (baseline)"

    def select(self, query: Query) -> Pick:
        n = len(query)
        if n == 0:
            return Pick(None, False, "no unlabelled candidates left")
        why = "random pick" if query.model is not None else \
            "no classifier yet (needs a success and a failure): random pick"
        return Pick(int(query.rng.integers(n)), False, f"{why} among {n} candidates")


class Explore(QueryStrategy):
    """A random candidate at least ``spacing`` metres from every point already tried.

    The candidates were drawn from the search prior, so this still favours the prior's centre,
    but never spends a label next to one it already has; when every candidate is that close, the
    one farthest from the tried points is taken. With a classifier (borrowed examples, or once
    the skill has a success and a failure), the far candidate closest to its boundary is taken
    — unless ``seek_success`` is on, the skill has more failures than successes and every far
    candidate is predicted to fail: then the predicted success farthest from the tried points
    (the tries have covered where the skill succeeded; a boundary borrowed from another device
    can lie where this one always fails). The executive turns ``seek_success`` on for a skill
    that borrows.
    """

    name = "explore"
    summary = "a random candidate away from the points already tried (home tour)"

    def __init__(self, spacing: float = 0.015, seek_success: bool = False):
        if not spacing >= 0:
            raise ValueError(f"The 'spacing' parameter of Explore must be >= 0. Got "
                             f"{spacing!r} instead.")
        self.spacing = float(spacing)
        self.seek_success = bool(seek_success)

    def select(self, query: Query) -> Pick:
        n = len(query)
        if n == 0:
            return Pick(None, False, "no unlabelled candidates left")
        if query.positions is None or query.tried is None or len(query.tried) == 0:
            if query.model is not None:
                margins = np.abs(np.asarray(query.model.decision_function(query.features)))
                best = closest_to_boundary(margins)
                return Pick(best, False, f"closest to the boundary (|d| = {margins[best]:.3f})",
                            float(margins[best]))
            return Pick(int(query.rng.integers(n)), False, f"random among {n} candidates "
                                                           f"(nothing tried yet)")
        gaps = _nearest_distance(query.positions, query.tried)
        far = np.flatnonzero(gaps >= self.spacing)
        if far.size == 0:
            best = int(np.argmax(gaps))
            return Pick(best, False, f"every candidate is within {self.spacing * 100:.1f} cm of "
                                     f"a tried point: the farthest ({gaps[best] * 100:.1f} cm)")
        if query.model is not None:      # a classifier already (borrowed examples): ask it
            failures, successes = query.counts
            if self.seek_success and failures > successes:
                decision = np.asarray(query.model.decision_function(query.features), float)
                hopeful = np.flatnonzero(decision > 0)
                if hopeful.size and not (decision[far] > 0).any():
                    # every candidate away from the tried points is predicted to fail as well:
                    # the success region has been tried all over (or borrowed examples put it
                    # elsewhere) — the lacking class is where to look
                    best = int(hopeful[np.argmax(gaps[hopeful])])
                    return Pick(best, False, f"{failures} failures, {successes} successes, "
                                             f"every candidate away from tried points predicted "
                                             f"to fail: the predicted success farthest from them "
                                             f"({gaps[best] * 100:.1f} cm)",
                                abs(float(decision[best])))
                margins = np.abs(decision[far])
            else:
                margins = np.abs(np.asarray(query.model.decision_function(query.features[far])))
            best = int(far[closest_to_boundary(margins)])
            return Pick(best, False, f"closest to the boundary (|d| = {margins.min():.3f}) "
                                     f"among the {far.size} candidates away from tried points",
                        float(margins.min()))
        return Pick(int(far[query.rng.integers(far.size)]), False,
                    f"random among the {far.size} of {n} candidates ≥ "
                    f"{self.spacing * 100:.1f} cm from the {len(query.tried)} tried points")


def _nearest_distance(points: np.ndarray, others: np.ndarray) -> np.ndarray:
    """Distance from each of ``points`` (M, 3) to the nearest of ``others`` (K, 3)."""
    from scipy.spatial import cKDTree
    return cKDTree(np.asarray(others, float)).query(np.asarray(points, float), k=1)[0]


def cohen_kappa(a: np.ndarray, b: np.ndarray) -> float:
    """Cohen's κ between two boolean labellings (1.0 when both are constant and equal)."""
    a, b = np.asarray(a, bool), np.asarray(b, bool)
    observed = float(np.mean(a == b))
    pa, pb = float(a.mean()), float(b.mean())
    expected = pa * pb + (1 - pa) * (1 - pb)
    if expected >= 1.0:
        return 1.0 if observed >= 1.0 else 0.0
    return (observed - expected) / (1.0 - expected)


class StrategyRegistry(PluginRegistry[type[QueryStrategy]]):
    """The query strategies installed (entry-point group ``homeskills.strategies``)."""

    kind = "query strategy"
    group = ENTRY_POINT_GROUP

    def problems(self, obj: Any) -> list[tuple[str, str]]:
        from homeskills.plugins import describe_object
        if not (isinstance(obj, type) and issubclass(obj, QueryStrategy)):
            return [("a subclass of learning.strategies.QueryStrategy", describe_object(obj))]
        if getattr(obj, "__abstractmethods__", None):
            return [("select() implemented",
                     f"abstract methods {', '.join(sorted(obj.__abstractmethods__))}")]
        if not isinstance(obj.name, str) or not obj.name:
            return [("a non-empty string class attribute 'name'", repr(obj.name))]
        return []

    def create(self, name: str, **settings: Any) -> QueryStrategy:
        """A new instance of strategy ``name`` with its keyword settings."""
        return self.get(name)(**settings)
