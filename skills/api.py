"""The skill plugin API: :class:`Skill`, :class:`Outcome`, :class:`Sensed`, :class:`SafeZone`.

A skill takes one 3D point in the robot's base frame, acts there, and decides from the robot's
own sensors whether it succeeded. Its ``run`` is a generator: every ``yield`` is one control tick,
so the executive can tick a behaviour tree while the arm moves and can close the skill early.
"""
from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, ClassVar, Generator, Mapping, Sequence

import numpy as np

from skills.guard import ZoneGuard
from skills.params import Param, validate_params
from skills.robot import Robot
from skills.zone import SafeZone

__all__ = ["Outcome", "Sensed", "SafeZone", "Skill", "SkillRun", "sense"]


@dataclass(frozen=True)
class Outcome:
    """What a skill returns: success, where its complement should act, and why."""

    success: bool
    next_point: np.ndarray | None = None   # base frame; None when there is nothing to hand on
    reason: str = ""                        # shown in logs and traces
    refused: bool = False                   # True when the skill refused to move at all
    guarded: bool = False                   # True when the safe zone's guard cut or stopped it
    moved: bool = False                     # True when a failed try moved the device: its state
                                            # is no longer what the robot believed


@dataclass(frozen=True)
class Sensed:
    """A snapshot of the robot's sensors that a verification function compares.

    ``brightness`` is the mean image intensity in [0, 1] (None when no image was taken);
    ``values`` holds skill-specific readings gathered while acting (for instance the distance the
    gripper travelled while in contact).
    """

    time: float
    tool_position: np.ndarray
    gripper_opening: float
    contact: bool
    brightness: float | None = None
    image: np.ndarray | None = None
    values: Mapping[str, float] = field(default_factory=dict)


def sense(robot: Robot, *, with_image: bool = False, **values: float) -> Sensed:
    """Take a :class:`Sensed` snapshot now; ``with_image`` also captures a frame."""
    image = brightness = None
    if with_image:
        frame = robot.capture()
        image = frame.rgb
        brightness = float(image.mean()) / 255.0
    return Sensed(time=robot.time(), tool_position=np.asarray(robot.tool_position(), float),
                  gripper_opening=float(robot.gripper_opening()),
                  contact=bool(robot.fingertip_contact()), brightness=brightness, image=image,
                  values=dict(values))


SkillRun = Generator[None, None, Outcome]


class Skill(ABC):
    """Base class of every skill plugin.

    Subclasses set the class attributes and implement :meth:`run` and :meth:`verify`.
    ``__init__`` only stores parameters (validated against ``parameters``), so a skill can be
    constructed and inspected without any robot.
    """

    name: ClassVar[str]                                 # "light_switch.up"
    complement: ClassVar[str]                           # "light_switch.down"
    search_sigma: ClassVar[tuple[float, float, float]]  # candidate prior σ per base axis, metres
    description: ClassVar[str] = ""
    parameters: ClassVar[Sequence[Param]] = ()
    max_ticks: ClassVar[int] = 3000                     # run() must end within this many ticks

    def __init__(self, **params: Any):
        self.config: dict[str, Any] = validate_params(self.parameters, params,
                                                      owner=f"skill '{self.name}'")

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.config.items())
        return f"{type(self).__name__}({args})"

    @abstractmethod
    def run(self, robot: Robot, point: np.ndarray) -> SkillRun:
        """Act at ``point`` (base frame), yielding once per control tick; return an Outcome."""

    @abstractmethod
    def verify(self, before: Sensed, after: Sensed) -> bool:
        """Decide success from two sensor snapshots, taken before and after acting."""

    def execute(self, robot: Robot, point: np.ndarray, *,
                safe_zone: SafeZone | None = None) -> SkillRun:
        """Run the skill with the safety checks every caller needs.

        A point out of reach or outside ``safe_zone`` is refused before any motion: the
        generator returns ``Outcome(success=False, refused=True, reason=...)`` without yielding.
        With a ``safe_zone``, ``run`` gets a :class:`~skills.guard.ZoneGuard` view of the robot
        that keeps every arm motion in the zone (cut at its edge, refused, or stopped when
        something carries the tool out); a run where the guard had to act is a failure
        (``guarded=True``) whose reason is the first thing it did — and, when the skill itself
        reported success, one that moved the device (``moved=True``: a rocker the cut press had
        already flipped). However the run ends —
        returned, raised or closed early — the arm is stopped and the gripper opened.
        """
        point = np.asarray(point, dtype=float).reshape(3)
        if not np.all(np.isfinite(point)):
            return Outcome(False, None, f"refused: target {point} is not a finite point", True)
        if safe_zone is not None and not safe_zone.contains_base(point, robot.estimated_pose()):
            return Outcome(False, None, f"refused: target {np.round(point, 3).tolist()} (base) is "
                           f"outside the device's safe zone", True)
        if not robot.reachable(point):
            return Outcome(False, None, f"refused: target {np.round(point, 3).tolist()} (base) is "
                           f"out of the arm's reach", True)
        guard = ZoneGuard(robot, safe_zone) if safe_zone is not None else None
        try:
            outcome = yield from self.run(robot if guard is None else guard, point)
        finally:
            robot.stop()
        if not isinstance(outcome, Outcome):
            raise TypeError(f"skill '{self.name}' returned {type(outcome).__name__}, "
                            f"expected an Outcome")
        if guard is not None and guard.violations:
            said = f" (the skill reported: {outcome.reason})" if outcome.reason else ""
            # a run the skill's own sensors call a success changed the device, cut or not
            return Outcome(False, outcome.next_point, f"safe zone: {guard.violations[0]}{said}",
                           guarded=True, moved=outcome.moved or outcome.success)
        return outcome
