"""Choosing where to act: :class:`SelectPoint`."""
from __future__ import annotations

import numpy as np

from executive.nodes.base import ExecutiveNode, Status
from executive.querying import StrategyChoices
from skills.params import REQUIRED, Param

__all__ = ["SelectPoint", "LEARNING_STRATEGIES", "STRATEGIES", "execution_point",
           "execution_rate", "working_near"]

LEARNING_STRATEGIES = StrategyChoices()
"""Every registered query strategy (the built-ins: active, closest, random, explore)."""
STRATEGIES = StrategyChoices("mode")
"""What a ``strategy`` parameter accepts: a query strategy, or ``mode`` (execution)."""


def _deepest_options(settings, retry: bool) -> tuple[float, str]:
    """(rate tolerance, what to take with no boundary in view) for a first try or, with the
    settings' ``retry_choice="agreed"``, for a retry after a miss."""
    if retry and settings.retry_choice == "agreed":
        return settings.retry_rate_tolerance, "mode"
    return settings.rate_tolerance, settings.deepest_without_boundary


def execution_point(settings, points: np.ndarray, decision: np.ndarray,
                    rate: np.ndarray | None = None, retry: bool = False,
                    preferred: np.ndarray | None = None) -> tuple[int, str]:
    """Where to act during execution, among candidates with these ``decision`` values: the
    deepest point of the predicted success region (``execution_choice="deepest"``; with
    ``rate``, among the candidates whose examples succeeded most often, ``rate_tolerance``) or
    the paper's density mode of the positives (``"kde"``, weighted as ``mode_weighting``
    says). ``retry``: the trial's earlier try missed (``retry_choice``); ``preferred``: the
    candidates where the skill has worked since the world changed (``working_near``)."""
    from learning.choice import choose_point, deepest_point
    if settings.execution_choice == "deepest":
        tolerance, without_boundary = _deepest_options(settings, retry)
        return deepest_point(points, decision, margin=settings.deepest_margin, rate=rate,
                             rate_tolerance=tolerance, without_boundary=without_boundary,
                             preferred=preferred, depth_from=settings.deepest_depth_from)
    weighting = settings.mode_weighting
    return choose_point(points, decision, weights=None if weighting == "none" else weighting)


def working_near(settings, models, device: str, skill: str,
                 geometry: np.ndarray | None) -> np.ndarray | None:
    """With ``follow_working``, once the skill's newest runtime labels hold a failure: which
    candidates (``geometry`` relative to the located device) lie where it has worked since
    (``learning.choice.still_working``); else None."""
    if settings.follow_working <= 0 or geometry is None or not hasattr(models, "runtime_places"):
        return None
    places, labels = models.runtime_places(device, skill, settings.follow_working)
    if not len(labels) or np.all(labels == 1):
        return None
    from learning.choice import still_working
    return still_working(geometry, places, labels, radius=settings.working_radius)


def execution_rate(settings, model, features: np.ndarray,
                   retry: bool = False) -> np.ndarray | None:
    """The success rate of the examples near each candidate, when ``execution_point`` uses it
    (a rate tolerance < 1 and a classifier that gives one), else None."""
    if settings.execution_choice != "deepest" or _deepest_options(settings, retry)[0] >= 1.0 \
            or not hasattr(model, "success_rate"):
        return None
    return model.success_rate(features, prior=(1.0, 0.0))


def boundary_away_from(points: np.ndarray, failed: np.ndarray, decision: np.ndarray,
                       spacing: float, band: float = 0.5) -> tuple[int, str]:
    """Where to look when the classifier keeps being wrong: of the candidates near the
    decision boundary (|decision| < ``band``; the closest ones if none is), the one farthest
    from the points that failed, on the other side of the success region from them."""
    from scipy.spatial import cKDTree
    gaps = cKDTree(np.asarray(failed, float)).query(np.asarray(points, float), k=1)[0]
    near = np.flatnonzero(np.abs(decision) < band)
    if near.size == 0:
        near = np.argsort(np.abs(decision))[:max(1, len(points) // 20)]
    best = int(near[np.argmax(gaps[near])])
    return best, (f"exploring: near the boundary (|d| = {abs(decision[best]):.3f}), "
                  f"{gaps[best] * 100:.1f} cm from the points that failed")


class SelectPoint(ExecutiveNode):
    """Pick the next candidate of the current capture that has not been tried yet.

    A learning ``strategy`` — any registered query strategy (``learning.strategies``):
    ``active`` (Schohn & Cohn, until its stop rule says the learner converged: FAILURE
    "converged", or what ``when_converged`` says), ``closest``, ``random``, ``explore`` or a
    plugin's — picks what to label next; ``mode`` picks where to act during execution
    (``execution_point``: the deepest point of the predicted success region by default).
    Before the skill has one success and one failure there is no classifier: the learning
    strategies then pick at random, ``mode`` picks the candidate nearest the reference.
    A run-wide strategy in the context (the evaluation's baselines) replaces every learning
    strategy, never ``mode``.
    """

    kind = "select_point"
    summary = "Choose the candidate to act at next (into the context)."
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill whose classifier ranks the candidates"),
        Param("strategy", str, "active", "how to choose", choices=STRATEGIES),
        Param("when_converged", str, "fail", "what 'active' does when the learner has converged:"
              " fail, take the candidate closest to the boundary, or act where execution would "
              "(the device just needs resetting)", choices=("fail", "closest", "mode")),
    )

    def step(self) -> Status:
        device, skill = self.config["device"], self.config["skill"]
        state = self.context.state(device, skill)
        capture = state.capture
        if capture is None:
            return self.fault(f"no capture of '{device}' for '{skill}' — perceive first")
        untried = np.array([i for i in range(len(capture.indices)) if i not in state.tried],
                           dtype=int)
        if untried.size == 0:
            return self.fail(f"all {len(capture.indices)} candidates of this view were tried")
        strategy = self.config["strategy"]
        if strategy != "mode" and self.context.strategy:
            strategy = self.context.strategy
        model = self.models.get(device, skill)
        state.decision = (None if model is None or capture.features is None
                          else np.asarray(model.decision_function(capture.features), float))
        if capture.features is None or (model is None and strategy == "mode"):
            choice, reason = self._without_model(strategy, capture, untried)
        elif strategy == "mode":
            choice, reason = self._mode(model, capture, untried, state)
        else:
            choice, reason = self._learning(strategy, model, capture, untried, state)
            if choice is None:
                return self.fail(reason)
        state.selected = int(choice)
        state.point = np.asarray(capture.points[choice], float)
        drift = getattr(self.models, "drifts", {}).get((device, skill))
        if drift is not None and drift.found:
            reason += (f" (the arm drifted: the examples before label {drift.since} moved by "
                       f"{np.round(drift.offset * 100, 1).tolist()} cm)")
        state.choice_reason = reason
        return self.succeed(f"candidate {choice} at {np.round(state.point, 3).tolist()}: {reason}")

    def _without_model(self, strategy, capture, untried):
        if strategy == "mode":
            d = np.linalg.norm(capture.points[untried] - capture.reference, axis=1)
            return untried[int(np.argmin(d))], "no classifier yet: nearest to the reference"
        rng = self.handles["rng"]
        return untried[int(rng.integers(untried.size))], "no classifier yet: random candidate"

    def _mode(self, model, capture, untried, state=None):
        decision = np.asarray(model.decision_function(capture.features[untried]))
        settings = self.handles["settings"]
        attempt = 1 + (state.tries if state is not None else 0)
        every = settings.explore_retry_every
        if every and attempt > 2 and attempt % every == 1 and state.tried:
            # the classifier has been wrong twice here: the world may have changed, look
            # where it is unsure, away from the points that just failed
            i, reason = boundary_away_from(capture.points[untried],
                                           capture.points[sorted(state.tried)], decision,
                                           settings.explore_spacing)
            return untried[int(i)], f"try {attempt}: {reason}"
        # execution only (practice's resets keep the first choice): a miss earlier in this
        # tree run (a trial), from this capture or an earlier one
        retry = self.context.origin == "runtime" and state is not None and (
            state.tries > 0 or (state.last_outcome is not None
                                and not state.last_outcome.success))
        rate = execution_rate(settings, model, capture.features[untried], retry)
        preferred = None
        if self.context.origin == "runtime" and capture.geometry is not None:
            preferred = working_near(settings, self.models, self.config["device"],
                                     self.config["skill"], capture.geometry[untried])
        i, reason = execution_point(settings, capture.points[untried], decision, rate, retry,
                                    preferred)
        if retry and settings.retry_choice == "agreed" and settings.execution_choice == "deepest":
            reason = f"after a miss, where the examples agree: {reason}"
        return untried[int(i)], reason

    def _learning(self, strategy, model, capture, untried, state):
        from executive.querying import borrows, build_query, make_strategy, widens
        device, skill = self.config["device"], self.config["skill"]
        query = build_query(self.handles, device, skill, capture, untried)
        borrowed = borrows(self.handles, device, skill)
        pick = make_strategy(strategy, self.handles["settings"], self.handles, borrowed=borrowed,
                             widen=widens(self.handles, device, skill, borrowed)).select(query)
        if pick.index is None:
            state.converged = bool(pick.converged)
            if self.config["when_converged"] == "closest" and len(untried):
                margins = np.abs(np.asarray(model.decision_function(query.features)))
                from learning.active import closest_to_boundary
                return untried[closest_to_boundary(margins)], "converged; closest to the boundary"
            if self.config["when_converged"] == "mode" and len(untried):
                choice, reason = self._mode(model, capture, untried)
                return choice, f"converged; acting where execution would: {reason}"
            return None, f"converged: {pick.reason}" if pick.converged else pick.reason
        return untried[int(pick.index)], pick.reason
