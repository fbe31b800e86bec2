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

from typing import Generator

import numpy as np

from skills.builtin._motion import (BRIGHTNESS_THRESHOLD, FORWARD, STANDOFF_X, SWITCH_APPROACH,
                                    SWITCH_OVERSHOOT, TRANSIT_SPEED, UP, BrightnessSkill,
                                    TickBudget, next_offset_param)
from skills.params import Param
from skills.robot import Robot

__all__ = ["RockerOn", "RockerOff"]

_PARAMETERS = (
    SWITCH_APPROACH,
    SWITCH_OVERSHOOT,
    Param("press_depth", float, 0.015, "how far past the contact the finger presses (m)",
          0.0, 0.05),
    Param("speed", float, 0.05, "speed of the reach and the press (m/s)", 0.01, 0.3),
    TRANSIT_SPEED,
    STANDOFF_X,
    BRIGHTNESS_THRESHOLD,
    next_offset_param(0.04),
)


class _Rocker(BrightnessSkill):
    """Shared body of on and off; ``direction`` is +1 (on: press the top) or −1 (off)."""

    search_sigma = (0.01, 0.04, 0.04)
    parameters = _PARAMETERS
    max_ticks = 900

    def _next_point(self, point: np.ndarray) -> np.ndarray:
        # on presses the top: the complement presses below the point, and the other way round
        return point - self.direction * self.config["next_offset"] * UP

    def _on_contact(self, robot: Robot, budget: TickBudget) -> Generator[None, None, None]:
        """Press ``press_depth`` further into the paddle."""
        cfg = self.config
        here = robot.tool_position()
        yield from budget.run(robot.move_tool(here + cfg["press_depth"] * FORWARD,
                                              speed=cfg["speed"]))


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
