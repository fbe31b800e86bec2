"""``push_button.on`` / ``push_button.off``: press the ON or the OFF button of a push-button
light switch.

Both halves make the same motion — close the gripper into a finger, come in front of the point,
reach until the finger touches, press ``press_depth`` further, come back — and differ in what
counts as success: the room must get brighter (``on``) or darker (``off``) by more than
``min_change`` (relative change of the camera image's mean brightness). Which button the point
is on is the learner's business; a press that changes nothing, or the wrong way, fails. The ON
button sits above the OFF button, so ``on`` hands its complement the point ``next_offset``
lower, and ``off`` the point as much higher.

Only the ``skills.Robot`` protocol is used: it runs in the simulated homes and on any robot
adapter.
"""
from __future__ import annotations

from typing import ClassVar, Generator

import numpy as np

from skills import MotionResult, Outcome, Param, Sensed, Skill, sense

__all__ = ["PressOn", "PressOff"]

FORWARD = np.array([1.0, 0.0, 0.0])      # base frame: towards the device
UP = np.array([0.0, 0.0, 1.0])


class _Budget:
    """Counts ticks so that a run ends within ``max_ticks`` even when motions never finish."""

    def __init__(self, max_ticks: int):
        self.left = max_ticks

    def run(self, motion) -> Generator[None, None, MotionResult]:
        try:
            while True:
                try:
                    next(motion)
                except StopIteration as done:
                    return done.value
                self.left -= 1
                if self.left <= 0:
                    return MotionResult(False, reason="out of ticks")
                yield
        finally:
            motion.close()


class _Press(Skill):
    """The shared press; ``direction`` is +1 (the light should go on) or −1 (off)."""

    direction: ClassVar[int]
    search_sigma = (0.01, 0.025, 0.025)
    max_ticks = 700
    parameters = (
        Param("approach", float, 0.06, "the reach starts this far in front of the point (m)",
              0.02, 0.2),
        Param("overshoot", float, 0.03, "how far past the point the reach looks for contact (m)",
              0.0, 0.1),
        Param("press_depth", float, 0.008, "how far past first contact the finger presses (m)",
              0.0, 0.03),
        Param("speed", float, 0.05, "speed of the reach and the press (m/s)", 0.01, 0.3),
        Param("transit_speed", float, 0.4, "speed of moves through free space (m/s)", 0.05,
              0.6),
        Param("standoff_x", float, 0.30, "moves to the start come in from no further forward "
              "than this (m, base x)", 0.0, 1.0),
        Param("min_change", float, 0.10, "smallest relative brightness change that counts as "
              "the light switching", 0.005, 2.0),
        Param("next_offset", float, 0.056, "how far below (on) or above (off) the point the "
              "complement's button is (m)", 0.0, 0.2),
    )

    def run(self, robot, point):
        cfg, budget = self.config, _Budget(self.max_ticks)
        point = np.asarray(point, float)
        start = point - cfg["approach"] * FORWARD
        handed = point - self.direction * cfg["next_offset"] * UP
        yield from budget.run(robot.set_gripper(True))
        moved = yield from self._to_start(robot, budget, start)
        if not moved.reached:
            return Outcome(False, handed, f"could not reach the start pose: {moved.reason}")
        before = sense(robot, with_image=True)
        reach = yield from budget.run(robot.move_tool(point + cfg["overshoot"] * FORWARD,
                                                      speed=cfg["speed"], stop_on_contact=True))
        if reach.contact:
            pressed_to = robot.tool_position() + cfg["press_depth"] * FORWARD
            yield from budget.run(robot.move_tool(pressed_to, speed=cfg["speed"]))
        yield from budget.run(robot.move_tool(start, speed=cfg["transit_speed"]))
        after = sense(robot, with_image=True)
        change = _relative_change(before, after)
        if not reach.contact:
            return Outcome(False, handed, f"no contact within {cfg['overshoot']:.2f} m past the "
                                         f"point; brightness {change:+.1%}")
        ok = self.verify(before, after)
        return Outcome(ok, handed, f"brightness changed by {change:+.1%} "
                                  f"({'light switched' if ok else 'no light change'})")

    def _to_start(self, robot, budget, start) -> Generator[None, None, MotionResult]:
        """Back out to ``standoff_x``, cross to the start's height and side, then go in."""
        here, cfg = robot.tool_position(), self.config
        if here[0] > cfg["standoff_x"]:
            yield from budget.run(robot.move_tool(np.array([cfg["standoff_x"], *here[1:]]),
                                                  speed=cfg["transit_speed"]))
        pre = np.array([min(start[0], cfg["standoff_x"]), start[1], start[2]])
        moved = yield from budget.run(robot.move_tool(pre, speed=cfg["transit_speed"]))
        if not moved.reached:
            return moved
        return (yield from budget.run(robot.move_tool(start, speed=cfg["transit_speed"],
                                                      stop_on_contact=True)))

    def verify(self, before: Sensed, after: Sensed) -> bool:
        """The light switched our way: brightness moved by more than ``min_change``."""
        if before.brightness is None or after.brightness is None:
            return False
        return bool(_relative_change(before, after) * self.direction > self.config["min_change"])


def _relative_change(before: Sensed, after: Sensed) -> float:
    if before.brightness is None or after.brightness is None:
        return 0.0
    return (after.brightness - before.brightness) / max(before.brightness, 1e-3)


class PressOn(_Press):
    """Press the ON button (the upper one) to switch the light on."""

    name = "push_button.on"
    complement = "push_button.off"
    description = "press the ON push button; verified by the room getting brighter"
    direction = 1


class PressOff(_Press):
    """Press the OFF button (the lower one) to switch the light off."""

    name = "push_button.off"
    complement = "push_button.on"
    description = "press the OFF push button; verified by the room getting darker"
    direction = -1
