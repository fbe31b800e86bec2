"""The decision data of a finished perceive / select / act step, read from the tree's context.

A trace (and a recording) shows *why* the robot acted where it did: the candidates of each
capture, the SVM decision value of every candidate at each selection and the chosen one, and
the outcome of each execution — per try, what the paper's Fig. 9 shows for one.
"""
from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["decision_of", "state_of", "STEPS"]

STEPS = {"perceive": "perceive", "select_point": "select", "act": "act"}
"""Node kind -> the step name in decision records."""


def state_of(node: Any) -> Any:
    """The context's (device, skill) state a perceive/select/act node worked on, or None."""
    config = getattr(node, "config", None)
    handles = getattr(node, "handles", None) or {}
    context = handles.get("context")
    if not isinstance(config, dict) or context is None or "skill" not in config:
        return None
    return context.state(config.get("device", ""), config["skill"])


def _round(a: Any, digits: int = 4) -> Any:
    if a is None:
        return None
    return np.round(np.asarray(a, float), digits).tolist()


def decision_of(node: Any) -> dict | None:
    """The decision record of a perceive / select / act node that just finished (None for any
    other node, or when the context holds nothing for it)."""
    step = STEPS.get(getattr(type(node), "kind", ""))
    state = state_of(node) if step else None
    if state is None:
        return None
    record = {"step": step, "device": state.device, "skill": state.skill}
    capture = state.capture
    if step == "perceive":
        if capture is None:
            return None
        record.update(frame=capture.frame_id, pose_id=capture.pose_id,
                      reference=_round(capture.reference),
                      candidates=_round(capture.points),
                      pixels=np.asarray(capture.cloud.pixels[capture.indices]).tolist(),
                      cloud_points=int(len(capture.cloud.points)))
    elif step == "select":
        if state.selected is None:
            return None
        decision = state.decision
        record.update(frame=capture.frame_id if capture is not None else "",
                      candidate=int(state.selected), point=_round(state.point),
                      value=None if decision is None else round(float(decision[state.selected]), 4),
                      reason=state.choice_reason,
                      strategy=node.config.get("strategy", ""),
                      tried=sorted(int(i) for i in state.tried),
                      decisions=_round(decision))
    else:
        outcome = state.outcome
        if outcome is None:
            return None
        record.update(candidate=None if state.selected is None else int(state.selected),
                      point=_round(state.point), success=bool(outcome.success),
                      refused=bool(getattr(outcome, "refused", False)), reason=outcome.reason,
                      next_point=_round(outcome.next_point), tries=int(state.tries))
    return record
