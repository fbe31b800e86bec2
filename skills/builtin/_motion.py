"""Motion helpers the built-in skills share: a tick budget and watched motions.

Only ``skills.Robot`` methods are used here, so the helpers work on any robot.
"""
from __future__ import annotations

from typing import Callable, Generator

import numpy as np

from skills.api import Sensed
from skills.robot import Motion, MotionResult, Robot

__all__ = ["TickBudget", "OutOfTicks", "FORWARD", "UP", "watch", "relative_change", "go_to_start"]

FORWARD = np.array([1.0, 0.0, 0.0])   # base frame: away from the robot, towards the device
UP = np.array([0.0, 0.0, 1.0])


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
