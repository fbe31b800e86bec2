"""After a missed try, is the arm where it says? :class:`CheckArm`."""
from __future__ import annotations

from typing import Any, Generator

import numpy as np

from executive.looking import device_zone, map_to_base
from executive.nodes.base import GeneratorNode, Status
from skills.guard import ZoneGuard
from skills.params import REQUIRED, Param

__all__ = ["CheckArm", "check_points"]

FORWARD = np.array([1.0, 0.0, 0.0])
"""Base frame: from the robot towards the device, the direction the built-in skills reach in."""
STANDOFF_X = 0.30
"""The tool comes in at no more than this far in front of the base, then straight forward (as
the built-in skills' ``standoff_x``: clear of an open drawer)."""


def check_points(located: np.ndarray, standoff: float) -> list[np.ndarray]:
    """Where the tool may be held (base frame), in order: ``standoff`` in front of the device's
    ``located`` reference, towards the robot, then ⅔ and ½ of that."""
    located = np.asarray(located, float)
    return [located - FORWARD * standoff * f for f in (1.0, 2 / 3, 1 / 2)]


class CheckArm(GeneratorNode):
    """Hold the tool in free space in front of the device and see where it is.

    Stows the tool, captures, moves the tool (guarded by the device's safe zone; as the
    built-in skills do, in at ``STANDOFF_X`` in front of the base, then straight forward,
    stopping at any contact) to the first reachable of :func:`check_points`, captures again
    and stows it; ``perception.toolsight.locate_tool`` compares where the camera saw the tool
    with where the arm says it is. A difference of at least the settings' ``arm_check_min`` is
    added to the robot's arm calibration (:class:`executive.armcheck.CalibratedRobot`), which
    every later command of the session goes through, and the failed try just recorded is
    marked ``wrong_state`` (kept, never trained on: it failed because the arm was off, not
    because of where it was aimed). Always SUCCESS (what it found is the message); it does
    nothing with the settings' ``arm_check`` off or a robot that does not report its tool's
    parts (``tool_boxes``).
    """

    kind = "check_arm"
    summary = "See where the tool really is; correct the arm's calibration when it is off."
    progress = "checking the arm"
    parameters = (
        Param("device", str, REQUIRED, "device in front of which the tool is held"),
        Param("skill", str, REQUIRED, "skill whose capture located the device"),
    )

    def start(self) -> Generator:
        robot, settings = self.robot, self.handles["settings"]
        calibration = getattr(robot, "calibration", None)
        if not settings.arm_check:
            return _done("arm check off")
        if calibration is None:
            return _done("no arm check: this run's robot has no calibration to correct "
                         "(a session's handles wrap it in one)")
        try:
            robot.tool_boxes()
        except AttributeError:
            return _done("the robot does not report its tool's parts: no arm check")
        return self._check(robot, calibration)

    def _check(self, robot, calibration) -> Generator[None, None, Any]:
        from perception.toolsight import locate_tool
        device, skill = self.config["device"], self.config["skill"]
        settings = self.handles["settings"]
        capture = self.context.state(device, skill).capture
        pose = robot.estimated_pose()
        if capture is not None and capture.located is not None:
            located = np.asarray(capture.located, float)
        else:
            located = map_to_base(self.handles["store"].device(device).hint, pose)
        zone = device_zone(self.handles, device,
                           None if capture is None else capture.zone_offset)
        points = check_points(located, settings.arm_check_standoff)
        target = next((p for p in points if robot.reachable(p)), None)
        if target is None:
            return (f"arm check not made: no point {settings.arm_check_standoff * 100:.0f} cm "
                    f"or less in front of {device} is within reach")
        arm = robot if zone is None else ZoneGuard(robot, zone)
        yield from robot.move_tool_home()
        yield from robot.look_at(target)
        before = robot.capture()
        moved = yield from arm.move_tool(np.array([min(target[0], STANDOFF_X), *target[1:]]),
                                         speed=0.2)
        if moved.reached:
            moved = yield from arm.move_tool(target, speed=0.2, stop_on_contact=True)
        if not moved.reached:
            yield from arm.move_tool_home()
            return f"arm check not made: {moved.reason}"
        after = robot.capture()
        boxes = robot.tool_boxes()
        yield from arm.move_tool_home()
        sighting = locate_tool(before, after, boxes)
        if not sighting.found:
            return f"arm check: {sighting.reason}"
        off = float(np.linalg.norm(sighting.offset))
        shown = np.round(sighting.offset * 100, 1).tolist()
        if off < settings.arm_check_min:
            return f"arm check: the tool is where the arm says ({shown} cm)"
        calibration.correct(sighting.offset)
        store = self.handles["store"]
        newest = store.newest_id(device, skill)
        marked = store.mark_wrong_state(device, skill, after_id=newest - 1,
                                        before_id=newest + 1) if newest else 0
        kept_out = "; the failed try marked wrong_state (kept, never trained on)"
        return (f"arm check: the tool is {off * 100:.1f} cm off ({shown} cm; "
                f"{sighting.reason}); the arm's commands are corrected by "
                f"{np.round(calibration.offset * 100, 1).tolist()} cm{kept_out if marked else ''}")

    def finish(self, value: Any) -> Status:
        return self.succeed(str(value))


def _done(message: str) -> Generator[None, None, str]:
    return message
    yield  # pragma: no cover - makes this a generator that ends at once
