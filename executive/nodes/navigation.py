"""Driving the base: :class:`NavToPose` and :class:`NavToDevice`."""
from __future__ import annotations

from typing import Any, Generator

from executive.nodes.base import GeneratorNode, Status
from skills.params import REQUIRED, Param
from skills.robot import MotionResult, Pose2D

__all__ = ["NavToPose", "NavToDevice"]


def _pose_text(pose: Pose2D) -> str:
    return f"({pose.x:.2f}, {pose.y:.2f}, {pose.theta:.2f})"


class _Drive(GeneratorNode):
    progress = "driving"

    def goal(self) -> Pose2D:
        raise NotImplementedError

    def start(self) -> Generator:
        self._goal = self.goal()
        return self.robot.navigate_to(self._goal)

    def finish(self, value: Any) -> Status:
        where = _pose_text(self._goal)
        if isinstance(value, MotionResult) and not value.reached:
            return self.fault(f"navigation to {where} failed: {value.reason or 'not reached'}")
        return self.succeed(f"arrived at {where}")


class NavToPose(_Drive):
    """Drive to a map pose: an explicit one, or the practice pose chosen for a device."""

    kind = "nav_to_pose"
    summary = "Drive the base to a map pose, or to the practice pose chosen for a device."
    parameters = (
        Param("pose", list, None, "[x, y, theta] in the map frame (metres, radians)"),
        Param("device", str, "", "drive to the practice pose that choose_practice_pose picked "
                                 "for this device (when no pose is given)"),
    )

    def goal(self) -> Pose2D:
        pose = self.config["pose"]
        if pose is not None:
            return Pose2D(*map(float, pose))
        chosen = self.context.practice_pose.get(self.config["device"])
        if chosen is None:
            from homeskills.errors import HomeskillsError
            raise HomeskillsError(f"no practice pose was chosen for device "
                                  f"'{self.config['device']}'")
        return chosen[1]


class NavToDevice(_Drive):
    """Drive to the parking pose the home tour stored for a device."""

    kind = "nav_to_device"
    summary = "Drive the base to the device's parking pose (from the store)."
    parameters = (Param("device", str, REQUIRED, "device name, as in the home file"),)

    def goal(self) -> Pose2D:
        return Pose2D(*self.store.device(self.config["device"]).parking_pose)
