"""The rocker-tap pair: hit one half of a rocker switch with a quick tap of the closed gripper.

The built-in ``rocker.on``/``rocker.off`` reach slowly and let the contact force press the
rocker. A tap instead comes in fast from a short stand-off, pushes ``press_depth`` past the first
contact and pulls straight back — shorter contact, less force on the wall. Whether the rocker
flipped is decided from the camera alone: the mean image brightness must rise (``on``) or fall
(``off``) by more than ``min_change`` — the room light follows the switch, and a tap that flips
the rocker the wrong way is a failure. Only the :class:`skills.Robot` protocol is used, so the pair runs in
the simulated homes and on any robot that implements it.

Frames: everything is in the robot's base frame. The robot parks facing the device, so the
tap goes along +x (forward); ``next_point`` is the target moved 5 cm down (after ``on``, which
taps the upper half) or up (after ``off``, which taps the lower half).
"""
from __future__ import annotations

from typing import ClassVar

import numpy as np

from skills import Outcome, Param, Robot, Sensed, Skill, sense
from skills.api import SkillRun

__all__ = ["RockerTapOn", "RockerTapOff"]

FORWARD = np.array([1.0, 0.0, 0.0])
UP = np.array([0.0, 0.0, 1.0])


class _RockerTap(Skill):
    """Tap a rocker switch at the point; success when the image brightness moves our way."""

    search_sigma = (0.01, 0.03, 0.03)      # a rocker is a few cm wide and tall, thin in depth
    max_ticks = 1500
    parameters = (
        Param("standoff", float, 0.06, "the tap starts this far in front of the point, metres",
              low=0.02, high=0.20),
        Param("tap_speed", float, 0.25, "tool speed of the tap and the pull-back, m/s",
              low=0.05, high=0.5),
        Param("approach_speed", float, 0.15, "tool speed to the stand-off point, m/s",
              low=0.02, high=0.5),
        Param("reach_beyond", float, 0.04,
              "how far past the point the finger looks for the surface, metres", low=0.0, high=0.1),
        Param("press_depth", float, 0.012, "how far the tap pushes past first contact, metres",
              low=0.0, high=0.04),
        Param("min_change", float, 0.03,
              "mean-brightness change (fraction of full scale) that counts as success",
              low=0.0, high=1.0),
    )
    handoff: ClassVar[float]               # vertical shift from this skill's point to next_point
    direction: ClassVar[int]               # +1: the room must get brighter, -1: darker

    def run(self, robot: Robot, point: np.ndarray) -> SkillRun:
        c = self.config
        start = point - c["standoff"] * FORWARD
        yield from robot.move_tool_home()           # keep the arm out of the "before" image
        yield from robot.set_gripper(True)          # the closed gripper is the finger
        before = sense(robot, with_image=True)
        approach = yield from robot.move_tool(start, speed=c["approach_speed"])
        if not approach.reached:
            yield from robot.move_tool_home()
            return Outcome(False, None, f"could not reach the stand-off point: {approach.reason}")
        tap = yield from robot.move_tool(point + c["reach_beyond"] * FORWARD,
                                         speed=c["tap_speed"], stop_on_contact=True)
        if tap.contact:
            touched = robot.tool_position()
            yield from robot.move_tool(touched + c["press_depth"] * FORWARD, speed=c["tap_speed"])
        yield from robot.move_tool(start, speed=c["tap_speed"])
        yield from robot.move_tool_home()
        if not tap.contact:
            return Outcome(False, None, f"no contact within {c['reach_beyond'] * 100:.0f} cm "
                                        f"past the point")
        after = sense(robot, with_image=True)
        change = self.brightness_change(before, after)
        success = self.verify(before, after)
        wanted = "brighter" if self.direction > 0 else "darker"
        return Outcome(success, point + self.handoff * UP,
                       f"brightness changed by {change:+.3f} (wanted {wanted} by more than "
                       f"{c['min_change']})")

    @staticmethod
    def brightness_change(before: Sensed, after: Sensed) -> float:
        """After minus before mean brightness, in [-1, 1]; 0 when an image is missing."""
        if before.brightness is None or after.brightness is None:
            return 0.0
        return after.brightness - before.brightness

    def verify(self, before: Sensed, after: Sensed) -> bool:
        return self.direction * self.brightness_change(before, after) > self.config["min_change"]


class RockerTapOn(_RockerTap):
    """Tap the upper half of a rocker switch; success when the room gets brighter."""

    name = "rocker_tap.on"
    complement = "rocker_tap.off"
    handoff = -0.05
    direction = +1


class RockerTapOff(_RockerTap):
    """Tap the lower half of a rocker switch; success when the room gets darker."""

    name = "rocker_tap.off"
    complement = "rocker_tap.on"
    handoff = +0.05
    direction = -1
