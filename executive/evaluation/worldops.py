"""Evaluation-only handles on the simulated world: device start states, driving, a miscalibrated
arm. Ground truth is read and written here, never by a skill."""
from __future__ import annotations

from typing import Any, Generator

import numpy as np

from skills.errors import RobotError
from skills.robot import MotionResult, Pose2D

__all__ = ["finish", "drive", "rescue", "start_state", "goal_reached", "MiscalibratedRobot"]

DRAWER_OPENED = 0.20     # metres: where a drawer.close trial starts (a successful pull's reach)


def finish(motion: Generator) -> Any:
    """Run a robot motion or a skill generator to its end; its return value."""
    try:
        while True:
            next(motion)
    except StopIteration as stop:
        return stop.value


def drive(robot, pose) -> None:
    """Drive the base to ``pose`` (a Pose2D or (x, y, θ)); RobotError when it cannot."""
    pose = pose if isinstance(pose, Pose2D) else Pose2D(*map(float, pose))
    result = finish(robot.navigate_to(pose))
    if isinstance(result, MotionResult) and not result.reached:
        raise RobotError(f"evaluation: navigation to ({pose.x:.2f}, {pose.y:.2f}) failed: "
                         f"{result.reason}")


def rescue(session, device: str) -> None:
    """Put a robot that navigation left stuck (no collision-free path out) back at the
    device's parking pose, as a person would push it there (evaluation only)."""
    session.world.place_robot(Pose2D(*session.store.device(device).parking_pose))


def _is_first(pair: tuple[str, str], skill: str) -> bool:
    return skill == pair[0]


def start_state(kind: str, pair: tuple[str, str], skill: str) -> dict[str, Any]:
    """The device state a skill starts from, as the device's kind says: the first skill of the
    pair (on / up / open) starts from the kind's first state (off / closed), its complement
    from the second (on / open)."""
    from worlds.kinds import device_kind
    return device_kind(kind).start_state(_is_first(pair, skill))


def goal_reached(kind: str, pair: tuple[str, str], skill: str, truth: dict) -> bool:
    """Whether the device's true state is the one the skill should produce (its kind's test)."""
    from worlds.kinds import device_kind
    return device_kind(kind).goal_reached(_is_first(pair, skill), truth)


class MiscalibratedRobot:
    """The robot with an arm whose calibration drifted: every tool target lands ``offset``
    (base frame, metres) away from where it is commanded, and the tool position reads as the
    robot believes it to be. Everything else is the wrapped robot's."""

    def __init__(self, robot, offset):
        self._robot = robot
        self.offset = np.asarray(offset, float).reshape(3)

    def move_tool(self, target, *, speed: float = 0.1, stop_on_contact: bool = False):
        return self._robot.move_tool(np.asarray(target, float) + self.offset, speed=speed,
                                     stop_on_contact=stop_on_contact)

    def tool_position(self) -> np.ndarray:
        return np.asarray(self._robot.tool_position(), float) - self.offset

    def reachable(self, point) -> bool:
        return self._robot.reachable(np.asarray(point, float) + self.offset)

    def tool_boxes(self):
        from perception.toolsight import moved_boxes
        return moved_boxes(self._robot.tool_boxes(), -self.offset)

    def __getattr__(self, name: str):
        return getattr(self._robot, name)


def scale_navigation_error(session, factor: float) -> None:
    """Make the simulated base localise ``factor`` times worse (forward, lateral, heading σ):
    a robot whose base is not as good as the paper's."""
    if factor == 1.0:
        return
    model = session.world.navigation_error
    session.world.navigation_error = type(model)(model.forward * factor, model.lateral * factor,
                                                 model.heading * factor)
