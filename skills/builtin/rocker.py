"""Press a rocker switch: ``rocker.on`` / ``rocker.off``.

As in the paper the behaviour is one reach: close the gripper, move to a start pose in front of
the point, reach until contact and press a little further — the contact force tilts the paddle
when the point is far enough from its axis — then move back. Success is the room light changing:
the image after must be brighter (on) or darker (off) than before by more than a threshold
(relative change of the mean brightness, so that it does not depend on how bright the room is).

``next_point`` is the point shifted vertically by ``next_offset``. The paper used ±5 cm for its
rocker; the default here (4 cm) mirrors the middle of the simulated paddle's upper half (about
+2 cm) onto its lower half, which resets more reliably when a success came from the fuzzy middle.
"""
from __future__ import annotations

from typing import ClassVar

import numpy as np

from skills.api import Outcome, Sensed, Skill, SkillRun, sense
from skills.builtin._motion import FORWARD, UP, OutOfTicks, TickBudget, go_to_start, relative_change
from skills.params import Param
from skills.robot import Robot

__all__ = ["RockerOn", "RockerOff"]

_PARAMETERS = (
    Param("approach", float, 0.08, "distance in front of the point where the reach starts (m)",
          0.02, 0.3),
    Param("overshoot", float, 0.03, "how far past the point the reach looks for contact (m)",
          0.0, 0.1),
    Param("press_depth", float, 0.015, "how far past the contact the finger presses (m)",
          0.0, 0.05),
    Param("speed", float, 0.05, "speed of the reach and the press (m/s)", 0.01, 0.3),
    Param("transit_speed", float, 0.5, "speed of moves through free space (m/s)", 0.05, 0.6),
    Param("standoff_x", float, 0.30, "moves to the start pose come in at no more than this "
          "distance in front of the base, clear of open drawers (m)", 0.0, 1.0),
    Param("brightness_threshold", float, 0.10, "smallest relative change of mean image "
          "brightness that counts as the light changing", 0.005, 2.0),
    Param("next_offset", float, 0.04, "vertical offset of the complement's next_point (m)",
          0.0, 0.2),
)


class _Rocker(Skill):
    """Shared body of on and off; ``direction`` is +1 (on: press the top) or −1 (off)."""

    direction: ClassVar[int]
    search_sigma = (0.01, 0.04, 0.04)
    parameters = _PARAMETERS
    max_ticks = 900

    def run(self, robot: Robot, point: np.ndarray) -> SkillRun:
        cfg, budget = self.config, TickBudget(self.max_ticks)
        point = np.asarray(point, float)
        start = point - cfg["approach"] * FORWARD
        # on presses the top: the complement presses below the point, and the other way round
        next_point = point - self.direction * cfg["next_offset"] * UP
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
                here = robot.tool_position()
                yield from budget.run(robot.move_tool(here + cfg["press_depth"] * FORWARD,
                                                      speed=cfg["speed"]))
            yield from budget.run(robot.move_tool(start, speed=cfg["transit_speed"]))
            after = sense(robot, with_image=True)
        except OutOfTicks as exc:
            return Outcome(False, next_point, f"gave up: {exc}")
        ok = self.verify(before, after)
        change = relative_change(before, after)
        note = "" if reach.contact else "no contact on the reach; "
        return Outcome(ok, next_point, f"{note}brightness changed by {change:+.1%} "
                                       f"({'light switched' if ok else 'no light change'})")

    def verify(self, before: Sensed, after: Sensed) -> bool:
        """The light changed: brightness moved by more than the threshold in our direction."""
        if before.brightness is None or after.brightness is None:
            return False
        return bool(relative_change(before, after) * self.direction
                    > self.config["brightness_threshold"])


class RockerOn(_Rocker):
    """Press the upper half of a rocker switch (light on)."""

    name = "rocker.on"
    complement = "rocker.off"
    description = "press the top of a rocker switch; verified by the room getting brighter"
    direction = 1


class RockerOff(_Rocker):
    """Press the lower half of a rocker switch (light off)."""

    name = "rocker.off"
    complement = "rocker.on"
    description = "press the bottom of a rocker switch; verified by the room getting darker"
    direction = -1
