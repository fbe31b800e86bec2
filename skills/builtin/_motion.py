"""What the built-in skills share: a tick budget, watched motions, common parameters, and the
body of the two light-switch skills (:class:`BrightnessSkill`).

Only ``skills.Robot`` methods are used here, so the helpers work on any robot.
"""
from __future__ import annotations

from abc import abstractmethod
from typing import Any, Callable, ClassVar, Generator

import numpy as np

from skills.api import Outcome, Sensed, Skill, SkillRun, sense
from skills.params import Param
from skills.robot import Motion, MotionResult, Robot

__all__ = ["TickBudget", "OutOfTicks", "FORWARD", "UP", "watch", "relative_change", "go_to_start",
           "TRANSIT_SPEED", "STANDOFF_X", "SWITCH_APPROACH", "SWITCH_OVERSHOOT",
           "BRIGHTNESS_THRESHOLD", "next_offset_param", "BrightnessSkill"]

FORWARD = np.array([1.0, 0.0, 0.0])   # base frame: away from the robot, towards the device
UP = np.array([0.0, 0.0, 1.0])

TRANSIT_SPEED = Param("transit_speed", float, 0.5, "speed of moves through free space (m/s)",
                      0.05, 0.6)
STANDOFF_X = Param("standoff_x", float, 0.30, "moves to the start pose come in at no more than "
                   "this distance in front of the base, clear of open drawers (m)", 0.0, 1.0)
SWITCH_APPROACH = Param("approach", float, 0.08, "distance in front of the point where the reach "
                        "starts (m)", 0.02, 0.3)
SWITCH_OVERSHOOT = Param("overshoot", float, 0.03, "how far past the point the reach looks for "
                         "contact (m)", 0.0, 0.1)
BRIGHTNESS_THRESHOLD = Param("brightness_threshold", float, 0.10, "smallest relative change of "
                             "mean image brightness that counts as the light changing",
                             0.005, 2.0)


def next_offset_param(default: float) -> Param:
    """The ``next_offset`` parameter of a light-switch skill, with that skill's default (m)."""
    return Param("next_offset", float, default,
                 "vertical offset of the complement's next_point (m)", 0.0, 0.2)


class OutOfTicks(Exception):
    """The skill used up its tick budget."""


class TickBudget:
    """Counts a skill's ticks so that ``run`` ends within ``max_ticks`` even when it misses."""

    def __init__(self, max_ticks: int):
        self.max_ticks = max_ticks
        self.used = 0

    def run(self, motion: Motion) -> Generator[None, None, MotionResult]:
        """``yield from`` a motion, closing it (the arm holds) once the budget is spent."""
        return (yield from watch(motion, self))

    def spend(self) -> None:
        self.used += 1
        if self.used > self.max_ticks:
            raise OutOfTicks(f"used all {self.max_ticks} ticks")


def watch(motion: Motion, budget: TickBudget,
          stop_when: Callable[[int], str | None] | None = None
          ) -> Generator[None, None, MotionResult]:
    """Advance ``motion`` tick by tick; after each tick ``stop_when(tick)`` may return a reason to
    close the motion early (the arm then holds where it is)."""
    tick = 0
    try:
        while True:
            try:
                next(motion)
            except StopIteration as done:
                return done.value
            tick += 1
            reason = stop_when(tick) if stop_when is not None else None
            if reason:
                motion.close()
                return MotionResult(False, reason=reason)
            budget.spend()
            yield
    finally:
        motion.close()


def relative_change(before: Sensed, after: Sensed) -> float:
    """(after − before) / before of the mean image brightness; 0 when an image is missing."""
    if before.brightness is None or after.brightness is None:
        return 0.0
    return (after.brightness - before.brightness) / max(before.brightness, 1e-3)


def go_to_start(robot: Robot, budget: TickBudget, start: np.ndarray, *, speed: float,
                standoff_x: float) -> Generator[None, None, MotionResult]:
    """Move the tool to ``start`` without sweeping through the device.

    Like a gantry: the tool backs straight out to ``standoff_x`` in front of the base (clear of
    anything that sticks out, such as an open drawer), crosses over to the start's height and
    side there, then goes straight forward to the start, stopping at contact
    (``contact=True``: something is in the way).
    """
    here = robot.tool_position()
    if here[0] > standoff_x:
        yield from budget.run(robot.move_tool(np.array([standoff_x, here[1], here[2]]),
                                              speed=speed))
    pre = np.array([min(start[0], standoff_x), start[1], start[2]])
    moved = yield from budget.run(robot.move_tool(pre, speed=speed))
    if not moved.reached:
        return moved
    return (yield from budget.run(robot.move_tool(start, speed=speed, stop_on_contact=True)))


class BrightnessSkill(Skill):
    """A finger acting on a light switch, verified by the room light changing.

    ``run`` closes the gripper, moves to a start pose ``approach`` in front of the point, senses,
    reaches until contact (at most ``overshoot`` past the point), acts on the switch when it
    touched (:meth:`_on_contact`), returns to the start (:meth:`_return_to_start`) and senses
    again. Subclasses set ``direction`` (+1: the light goes on, −1: off), declare the parameters
    ``run`` reads (approach, overshoot, speed, transit_speed, standoff_x, brightness_threshold)
    and say where the complement should act (:meth:`_next_point`).
    """

    direction: ClassVar[int]

    def run(self, robot: Robot, point: np.ndarray) -> SkillRun:
        cfg, budget = self.config, TickBudget(self.max_ticks)
        point = np.asarray(point, float)
        start = point - cfg["approach"] * FORWARD
        next_point = self._next_point(point)
        try:
            yield from budget.run(robot.set_gripper(True))
            moved = yield from go_to_start(robot, budget, start, speed=cfg["transit_speed"],
                                           standoff_x=cfg["standoff_x"])
            if not moved.reached:
                why = "something is in the way" if moved.contact else moved.reason
                return Outcome(False, next_point, f"could not reach the start pose: {why}")
            before = sense(robot, with_image=True)
            reach = yield from budget.run(robot.move_tool(
                point + cfg["overshoot"] * FORWARD, speed=cfg["speed"], stop_on_contact=True))
            if reach.contact:
                yield from self._on_contact(robot, budget)
            yield from self._return_to_start(robot, budget, start)
            after = sense(robot, with_image=True)
        except OutOfTicks as exc:
            return Outcome(False, next_point, f"gave up: {exc}")
        ok = self.verify(before, after)
        change = relative_change(before, after)
        note = "" if reach.contact else "no contact on the reach; "
        return Outcome(ok, next_point, f"{note}brightness changed by {change:+.1%} "
                                       f"({'light switched' if ok else 'no light change'})")

    @abstractmethod
    def _next_point(self, point: np.ndarray) -> np.ndarray:
        """Where the complement should act after a run at ``point``."""

    @abstractmethod
    def _on_contact(self, robot: Robot, budget: TickBudget) -> Generator[None, None, Any]:
        """Act on the switch once the reach has touched it (the tool is at the contact)."""

    def _return_to_start(self, robot: Robot, budget: TickBudget,
                         start: np.ndarray) -> Generator[None, None, None]:
        """Move the tool back to the start pose."""
        yield from budget.run(robot.move_tool(start, speed=self.config["transit_speed"]))

    def verify(self, before: Sensed, after: Sensed) -> bool:
        """The light changed: brightness moved by more than the threshold in our direction."""
        if before.brightness is None or after.brightness is None:
            return False
        return bool(relative_change(before, after) * self.direction
                    > self.config["brightness_threshold"])
