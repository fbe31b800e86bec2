"""A small reference skill pair, :class:`TouchOn` / :class:`TouchOff`, for tests that need real
skills (the registry, executive trees) and as the smallest example of the plugin contract."""
from __future__ import annotations

import numpy as np

from skills.api import Outcome, Sensed, Skill, SkillRun, sense
from skills.params import Param
from skills.robot import Robot

__all__ = ["TouchOn", "TouchOff"]


class _Touch(Skill):
    """Reach to the point until fingertip contact, back off; success = the light changed."""

    search_sigma = (0.02, 0.03, 0.03)
    parameters = (
        Param("speed", float, 0.2, "reach speed in m/s", low=0.01, high=0.5),
        Param("standoff", float, 0.08, "start this far in front of the point, metres",
              low=0.0, high=0.3),
        Param("min_change", float, 0.03, "brightness change (0..1) that counts as success",
              low=0.0, high=1.0),
    )
    max_ticks = 400
    next_offset: float = 0.0              # vertical shift of next_point, metres

    def run(self, robot: Robot, point: np.ndarray) -> SkillRun:
        approach = point - np.array([self.config["standoff"], 0.0, 0.0])
        yield from robot.set_gripper(True)
        before = sense(robot, with_image=True)
        start = yield from robot.move_tool(approach, speed=self.config["speed"])
        if not start.reached:
            yield from robot.move_tool_home()
            return Outcome(False, None, f"could not reach the approach point: {start.reason}")
        beyond = point + np.array([0.03, 0.0, 0.0])
        reach = yield from robot.move_tool(beyond, speed=self.config["speed"], stop_on_contact=True)
        yield from robot.move_tool(approach, speed=self.config["speed"])
        after = sense(robot, with_image=True)
        yield from robot.move_tool_home()
        if not reach.contact:
            return Outcome(False, None, "no contact within 3 cm beyond the point")
        changed = self.verify(before, after)
        change = abs((after.brightness or 0.0) - (before.brightness or 0.0))
        return Outcome(changed, point + np.array([0.0, 0.0, self.next_offset]),
                       f"brightness changed by {change:.3f} "
                       f"({'>' if changed else '<='} {self.config['min_change']})")

    def verify(self, before: Sensed, after: Sensed) -> bool:
        if before.brightness is None or after.brightness is None:
            return False
        return abs(after.brightness - before.brightness) > self.config["min_change"]


class TouchOn(_Touch):
    """Touch the top of a scripted switch; success when the image brightness changes."""

    name = "touch.on"
    complement = "touch.off"
    next_offset = -0.05


class TouchOff(_Touch):
    """Touch the bottom of a scripted switch; success when the image brightness changes."""

    name = "touch.off"
    complement = "touch.on"
    next_offset = 0.05

