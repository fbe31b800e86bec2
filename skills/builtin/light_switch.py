"""Flip a toggle light switch by sliding the finger along the plate: ``light_switch.up/down``.

As in the paper: close the gripper, move to a start pose in front of the point, reach until the
fingertip touches, slide along the surface (up or down) until an acceleration spike or the
maximum travel, move back, return to the start. Success is the room light changing: the mean
image brightness after must differ from before by more than a threshold (relative change), in
the right direction.

``next_point`` is the point shifted vertically by ``next_offset``. The paper used ±8 cm for its
switches and slide; the default here (5 cm) carries a point from the middle of the slide-up band
(1–4 cm below the pivot) to the middle of the slide-down band above it.
"""
from __future__ import annotations

from typing import ClassVar, Generator

import numpy as np

from skills.api import Outcome, Sensed, Skill, SkillRun, sense
from skills.builtin._motion import (FORWARD, UP, OutOfTicks, TickBudget, go_to_start,
                                    relative_change, watch)
from skills.params import Param
from skills.robot import MotionResult, Robot

__all__ = ["LightSwitchUp", "LightSwitchDown"]

_PARAMETERS = (
    Param("approach", float, 0.08, "distance in front of the point where the reach starts (m)",
          0.02, 0.3),
    Param("overshoot", float, 0.03, "how far past the point the reach looks for contact (m)",
          0.0, 0.1),
    Param("press_depth", float, 0.003, "how far into the surface the finger presses while "
          "sliding (m)", 0.0, 0.02),
    Param("slide_distance", float, 0.03, "maximum travel of the slide along the surface (m)",
          0.005, 0.12),
    Param("speed", float, 0.05, "speed of the reach and the slide (m/s)", 0.01, 0.3),
    Param("transit_speed", float, 0.5, "speed of moves through free space (m/s)", 0.05, 0.6),
    Param("standoff_x", float, 0.30, "moves to the start pose come in at no more than this "
          "distance in front of the base, clear of open drawers (m)", 0.0, 1.0),
    Param("spike", float, 1.5, "tool acceleration that ends the slide (m/s²), as when the "
          "flipped lever hits its end stop", 0.1, 100.0),
    Param("brightness_threshold", float, 0.10, "smallest relative change of mean image "
          "brightness that counts as the light changing", 0.005, 2.0),
    Param("next_offset", float, 0.05, "vertical offset of the complement's next_point (m)",
          0.0, 0.2),
)


class _LightSwitch(Skill):
    """Shared body of the up and down slides; ``direction`` is +1 (up) or −1 (down)."""

    direction: ClassVar[int]
    search_sigma = (0.01, 0.04, 0.04)
    parameters = _PARAMETERS
    max_ticks = 900

    def run(self, robot: Robot, point: np.ndarray) -> SkillRun:
        cfg, budget = self.config, TickBudget(self.max_ticks)
        point = np.asarray(point, float)
        start = point - cfg["approach"] * FORWARD
        next_point = point + self.direction * cfg["next_offset"] * UP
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
                yield from self._slide(robot, budget)
            contact_note = "" if reach.contact else "no contact on the reach; "
            here = robot.tool_position()
            yield from budget.run(robot.move_tool(np.array([start[0], here[1], here[2]]),
                                                  speed=cfg["transit_speed"]))
            yield from budget.run(robot.move_tool(start, speed=cfg["transit_speed"]))
            after = sense(robot, with_image=True)
        except OutOfTicks as exc:
            return Outcome(False, next_point, f"gave up: {exc}")
        ok = self.verify(before, after)
        change = relative_change(before, after)
        return Outcome(ok, next_point, f"{contact_note}brightness changed by {change:+.1%} "
                                       f"({'light switched' if ok else 'no light change'})")

    def _slide(self, robot: Robot, budget: TickBudget) -> Generator[None, None, MotionResult]:
        cfg = self.config
        here = robot.tool_position()
        target = here + cfg["press_depth"] * FORWARD + self.direction * cfg["slide_distance"] * UP

        def spiked(tick: int) -> str | None:
            # The first ticks accelerate the finger from rest: not a spike of the switch.
            if tick > 3 and robot.tool_acceleration() > cfg["spike"]:
                return "acceleration spike"
            return None

        return (yield from watch(robot.move_tool(target, speed=cfg["speed"]), budget, spiked))

    def verify(self, before: Sensed, after: Sensed) -> bool:
        """The light changed: brightness moved by more than the threshold in our direction."""
        if before.brightness is None or after.brightness is None:
            return False
        return bool(relative_change(before, after) * self.direction
                    > self.config["brightness_threshold"])


class LightSwitchUp(_LightSwitch):
    """Slide the finger up along the plate to push a toggle switch up (light on)."""

    name = "light_switch.up"
    complement = "light_switch.down"
    description = "slide a finger up a toggle switch plate; verified by the room getting brighter"
    direction = 1


class LightSwitchDown(_LightSwitch):
    """Slide the finger down along the plate to push a toggle switch down (light off)."""

    name = "light_switch.down"
    complement = "light_switch.up"
    description = "slide a finger down a toggle switch plate; verified by the room getting darker"
    direction = -1
