"""Test trials: each starts at a random practice pose, drives to the device (navigation error
included) and operates it with retry; what a trial learned is discarded before the next one.

A trial's randomness (start pose, navigation error, candidate sampling) comes from its own seed,
so the active learner and every baseline meet the same trials.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from executive.evaluation.config import derive_seed
from executive.evaluation.worldops import drive, goal_reached, rescue, start_state
from executive.looking import map_to_base
from skills.errors import RobotError

__all__ = ["TrialSpec", "TrialResult", "plan_trials", "prepare", "run_trial", "run_open_loop"]


@dataclass(frozen=True)
class TrialSpec:
    """One planned trial: which skill, from which practice pose, with which seed."""

    device: str
    skill: str
    index: int
    pose_index: int
    seed: int

    @property
    def tag(self) -> str:
        return f"trial:{self.device}:{self.skill}:{self.index}"


@dataclass(frozen=True)
class TrialResult:
    """How a trial went: the skill's own verdict, the executions it took, the true state."""

    device: str
    skill: str
    index: int
    method: str
    success: bool
    tries: int
    truly_done: bool
    reason: str

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d) -> "TrialResult":
        """A trial read back from a result file (a missing field reads as empty)."""
        return cls(d.get("device", ""), d.get("skill", ""), d.get("index", 0),
                   d.get("method", ""), d.get("success", False), d.get("tries", 0),
                   d.get("truly_done", False), d.get("reason", ""))


def plan_trials(seed: int, home: str, device: str, skills, count: int, n_poses: int
                ) -> list[TrialSpec]:
    """``count`` trials per skill, start poses drawn from the trial seeds (deterministic)."""
    plan = []
    for skill in skills:
        for i in range(count):
            s = derive_seed(seed, "trial", home, device, skill, i)
            pose = int(np.random.default_rng(s).integers(n_poses))
            plan.append(TrialSpec(device, skill, i, pose, s))
    return plan


def prepare(session, spec: TrialSpec, kind: str, pair) -> None:
    """Seed the trial, put the device in the skill's start state, drive to the start pose."""
    world = session.world
    world.navigation_rng = np.random.default_rng(spec.seed)     # same errors for every method
    session.rng = np.random.default_rng(spec.seed + 1)
    world.set_device_state(spec.device, **start_state(kind, pair, spec.skill))
    info = session.store.device(spec.device)
    drive(session.robot, info.practice_poses[spec.pose_index])


def run_trial(session, spec: TrialSpec, *, kind: str, pair, tries: int, method: str,
              keep: bool = False, trace=None) -> TrialResult:
    """One trial with the learned classifier (``operate``: mode of the positives, retry);
    its data is discarded afterwards unless ``keep``; ``trace``: a file for its trace."""
    from executive.api import operate
    try:
        prepare(session, spec, kind, pair)
        result = operate(session, spec.device, spec.skill, tries=tries, tag=spec.tag,
                         trace=trace)
        success, n, reason = bool(result.success), int(result.tries), result.reason
    except RobotError as exc:           # a fault (e.g. no path) is a failed trial, not the end
        success, n, reason = False, 0, f"fault: {exc}"
        rescue(session, spec.device)
    finally:
        if not keep:
            session.store.discard(spec.tag)
    truth = session.world.ground_truth(spec.device)
    return TrialResult(spec.device, spec.skill, spec.index, method, success, n,
                       goal_reached(kind, pair, spec.skill, truth), reason)


def run_open_loop(session, spec: TrialSpec, *, kind: str, pair, source: str = "hint"
                  ) -> TrialResult:
    """Open loop: drive to the stored parking pose and act at a stored point, no vision.
    ``source`` 'hint' acts at the pointer hint; 'tour' at the skill's first tour success
    (stored in the base frame of the parking pose the robot believed it stood at)."""
    info = session.store.device(spec.device)
    try:
        prepare(session, spec, kind, pair)
        drive(session.robot, info.parking_pose)
    except RobotError as exc:
        rescue(session, spec.device)
        truth = session.world.ground_truth(spec.device)
        return TrialResult(spec.device, spec.skill, spec.index, f"open loop ({source})", False,
                           0, goal_reached(kind, pair, spec.skill, truth), f"fault: {exc}")
    if source == "tour":
        wins = [e for e in session.store.examples(spec.device, spec.skill, origin="tour")
                if e.label]
        point = wins[0].point if wins else map_to_base(info.hint, session.robot.estimated_pose())
    else:
        point = map_to_base(info.hint, session.robot.estimated_pose())
    from executive.evaluation.views import execute_at
    outcome = execute_at(session, spec.device, spec.skill, point)
    truth = session.world.ground_truth(spec.device)
    return TrialResult(spec.device, spec.skill, spec.index, f"open loop ({source})",
                       bool(outcome.success), 1, goal_reached(kind, pair, spec.skill, truth),
                       outcome.reason)
