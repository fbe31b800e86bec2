"""The executive's working memory: what the nodes of one tree share while it runs.

py_trees' blackboard is global; we keep per-(device, skill) state in one explicit object instead,
handed to every node in ``setup(context=...)``. It is readable in a debugger and two trees in one
process (tests, evaluation workers) cannot see each other's state.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from skills.api import Outcome
from skills.robot import Pose2D

__all__ = ["Capture", "SkillState", "Context"]


@dataclass
class Capture:
    """One perception of a device for one skill: the frame, its cloud and the candidates."""

    frame: Any                       # perception.Frame
    cloud: Any                       # perception.RegisteredCloud
    reference: np.ndarray            # (3,) base frame: where candidates were sampled around
    indices: np.ndarray              # (M,) cloud indices of the candidates, in draw order
    raw_features: np.ndarray         # (M, D) patch features
    features: np.ndarray | None      # (M, d) as the classifier sees them; None before a basis
    pose_id: int | None = None       # the practice pose this capture was taken from, if any
    located: np.ndarray | None = None    # (3,) the device's reference point in this capture
    located_score: float | None = None   # correlation of the landmark match (None: not found)
    shift: np.ndarray | None = None      # (3,) located − where the pose belief put it
    zone_offset: np.ndarray | None = None    # (3,) map frame: how far the device's safe zone
                                             # moves for this capture (None: it does not)
    stop_error: np.ndarray | None = None     # (3,) map frame: where the located reference lies
                                             # from the average of the skill's captures (None:
                                             # not asked for, not located, too few captures)

    @property
    def points(self) -> np.ndarray:
        """(M, 3) base-frame points of the candidates."""
        return self.cloud.points[self.indices]

    @property
    def pixels(self) -> np.ndarray:
        """(M, 2) image pixels (u, v) of the candidates."""
        return self.cloud.pixels[self.indices]

    @property
    def geometry(self) -> np.ndarray | None:
        """(M, 3) candidates relative to the device's located reference (base frame axes)."""
        return None if self.located is None else self.points - self.located

    @property
    def frame_id(self) -> str:
        return getattr(self.frame, "frame_id", "") or ""


@dataclass
class SkillState:
    """What the tree knows about one (device, skill) during the current visit."""

    device: str
    skill: str
    capture: Capture | None = None
    tried: set[int] = field(default_factory=set)     # candidate indices labelled from `capture`
    selected: int | None = None                      # candidate index chosen by SelectPoint
    point: np.ndarray | None = None                  # base-frame point the skill acts at
    decision: np.ndarray | None = None               # (M,) SVM decision of every candidate at
                                                     # the last selection (None: no classifier)
    choice_reason: str = ""                          # why SelectPoint chose `selected`
    outcome: Outcome | None = None                   # last outcome of Act on `capture`
    last_outcome: Outcome | None = None              # last outcome of Act, on any capture
    handoff: np.ndarray | None = None                # next_point given by the complement's success
    tries: int = 0                                   # Act executions since the last Perceive
    labels: int = 0                                  # examples recorded since the last Perceive
    converged: bool = False                          # the learner said so on this capture

    def new_capture(self, capture: Capture) -> None:
        """Forget the previous view's selection state; keep nothing that belonged to it."""
        self.capture, self.tried, self.selected, self.point = capture, set(), None, None
        self.decision, self.choice_reason = None, ""
        self.outcome, self.tries, self.labels, self.converged = None, 0, 0, False


@dataclass
class Context:
    """Shared state of one running tree.

    ``origin`` is what :class:`Record` stores as the examples' origin ('tour' / 'practice' /
    'runtime') unless a node says otherwise; ``tag`` marks every example recorded (the evaluation
    uses it to discard the data of one trial); ``fault`` holds the first fault a node met — the
    runner stops the tree when it is set.
    """

    origin: str = "runtime"
    tag: str = ""
    strategy: str | None = None                      # overrides SelectPoint's strategy when set
    fault: str | None = None
    states: dict[tuple[str, str], SkillState] = field(default_factory=dict)
    practice_pose: dict[str, tuple[int, Pose2D]] = field(default_factory=dict)  # device -> chosen
    practice_skill: dict[str, str] = field(default_factory=dict)  # device -> skill to practise
    last_success: dict[str, str] = field(default_factory=dict)   # device -> last skill that worked
    log: list[dict] = field(default_factory=list)    # one entry per recorded example
    refusals: dict[str, tuple[int, str]] = field(default_factory=dict)  # device -> (targets
                                                     # refused before any motion, the last reason)
    refused_in_a_row: dict[str, int] = field(default_factory=dict)  # device -> refusals since
                                                     # its last label (or the last re-parking)

    def state(self, device: str, skill: str) -> SkillState:
        """The (device, skill) state, created empty on first use."""
        key = (device, skill)
        if key not in self.states:
            self.states[key] = SkillState(device, skill)
        return self.states[key]

    def report_fault(self, reason: str) -> None:
        """Remember the first fault; later ones are consequences of it."""
        if self.fault is None:
            self.fault = reason
