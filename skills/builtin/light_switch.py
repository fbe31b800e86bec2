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

from typing import Generator

import numpy as np

from skills.builtin._motion import (BRIGHTNESS_THRESHOLD, FORWARD, STANDOFF_X, SWITCH_APPROACH,
                                    SWITCH_OVERSHOOT, TRANSIT_SPEED, UP, BrightnessSkill,
                                    TickBudget, next_offset_param, watch)
from skills.params import Param
from skills.robot import MotionResult, Robot

__all__ = ["LightSwitchUp", "LightSwitchDown"]

_PARAMETERS = (
    SWITCH_APPROACH,
    SWITCH_OVERSHOOT,
    Param("press_depth", float, 0.003, "how far into the surface the finger presses while "
          "sliding (m)", 0.0, 0.02),
    Param("slide_distance", float, 0.03, "maximum travel of the slide along the surface (m)",
          0.005, 0.12),
    Param("speed", float, 0.05, "speed of the reach and the slide (m/s)", 0.01, 0.3),
    TRANSIT_SPEED,
    STANDOFF_X,
    Param("spike", float, 1.5, "tool acceleration that ends the slide (m/s²), as when the "
          "flipped lever hits its end stop", 0.1, 100.0),
    BRIGHTNESS_THRESHOLD,
    next_offset_param(0.05),
)


class _LightSwitch(BrightnessSkill):
    """Shared body of the up and down slides; ``direction`` is +1 (up) or −1 (down)."""

    search_sigma = (0.01, 0.04, 0.04)
    parameters = _PARAMETERS
    max_ticks = 900

    def _next_point(self, point: np.ndarray) -> np.ndarray:
        return point + self.direction * self.config["next_offset"] * UP

    def _on_contact(self, robot: Robot, budget: TickBudget) -> Generator[None, None, MotionResult]:
        """Slide along the plate, pressing in a little, until a spike or the maximum travel."""
        cfg = self.config
        here = robot.tool_position()
        target = here + cfg["press_depth"] * FORWARD + self.direction * cfg["slide_distance"] * UP

        def spiked(tick: int) -> str | None:
            # The first ticks accelerate the finger from rest: not a spike of the switch.
            if tick > 3 and robot.tool_acceleration() > cfg["spike"]:
                return "acceleration spike"
            return None

        return (yield from watch(robot.move_tool(target, speed=cfg["speed"]), budget, spiked))

    def _return_to_start(self, robot: Robot, budget: TickBudget,
                         start: np.ndarray) -> Generator[None, None, None]:
        """Back straight off the plate first, then go to the start."""
        here = robot.tool_position()
        yield from budget.run(robot.move_tool(np.array([start[0], here[1], here[2]]),
                                              speed=self.config["transit_speed"]))
        yield from super()._return_to_start(robot, budget, start)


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
