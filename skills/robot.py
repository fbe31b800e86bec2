"""What a skill may ask of a robot: the :class:`Robot` protocol.

``worlds.SimRobot`` implements it on pybullet; a ROS adapter could implement it on a real robot.

Motions are generators: every ``yield`` is one control tick (a fixed slice of robot time). The
caller advances them with ``next()``; closing a motion early (``gen.close()``) stops it where it
is — the arm holds its current position, the base stops. A motion's ``return`` value (the
``StopIteration.value``, or the value of ``yield from``) says how it ended.

Frames: the *map* frame is the home's fixed frame; the *base* frame moves with the robot
(x forward, y left, z up, origin on the floor under the base centre). Everything a skill sees or
commands is in the base frame. The robot does not know its true map pose: ``estimated_pose``
is its belief, which after navigation differs from the truth by the navigation error.

Optional: a robot that can say where its tool's solid parts are — ``tool_boxes()``, a list of
``(T_base_box (4, 4), half_extents (3,))`` as its encoders place them — lets the executive check
the arm's calibration with the head camera (``executive.armcheck``); without it no check is made.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Generator, Protocol, runtime_checkable

import numpy as np

from perception.frame import Frame

__all__ = ["Pose2D", "MotionResult", "Motion", "Robot"]


@dataclass(frozen=True)
class Pose2D:
    """A planar pose in the map frame: position in metres, heading in radians."""

    x: float
    y: float
    theta: float

    def as_array(self) -> np.ndarray:
        return np.array([self.x, self.y, self.theta], dtype=float)

    def matrix(self) -> np.ndarray:
        """4×4 transform map ← base for a robot standing at this pose."""
        c, s = np.cos(self.theta), np.sin(self.theta)
        T = np.eye(4)
        T[:2, :2] = [[c, -s], [s, c]]
        T[0, 3], T[1, 3] = self.x, self.y
        return T


@dataclass(frozen=True)
class MotionResult:
    """How one motion ended."""

    reached: bool            # the target was reached (within tolerance)
    contact: bool = False    # it stopped because the fingertip touched something
    travelled: float = 0.0   # metres the tool (or base) moved during the motion
    reason: str = ""         # why it stopped, for people


Motion = Generator[None, None, MotionResult]


@runtime_checkable
class Robot(Protocol):
    """The sensors and motions a skill and the executive use. All points are numpy (3,) arrays."""

    # --- base -------------------------------------------------------------------------------
    def navigate_to(self, pose: Pose2D) -> Motion:
        """Drive to a map pose. Raises ``NavigationError`` when the goal cannot be reached."""
        ...

    def estimated_pose(self) -> Pose2D:
        """Where the robot believes it is in the map (its localisation estimate)."""
        ...

    # --- head camera ------------------------------------------------------------------------
    def look_at(self, point_base: np.ndarray) -> Motion:
        """Point the head camera at a point in the base frame."""
        ...

    def capture(self) -> Frame:
        """One registered RGB-D frame, in the base frame."""
        ...

    # --- arm and tool -----------------------------------------------------------------------
    def reachable(self, point_base: np.ndarray) -> bool:
        """Whether the tool can be placed at this base-frame point."""
        ...

    def move_tool(self, target: np.ndarray, *, speed: float = 0.1,
                  stop_on_contact: bool = False) -> Motion:
        """Move the tool tip in a straight line to ``target`` (base frame) at ``speed`` m/s.

        With ``stop_on_contact`` it stops at the first fingertip contact (``contact=True``).
        A target out of reach is refused before any motion (``reached=False``, no tick).
        """
        ...

    def move_tool_home(self) -> Motion:
        """Move the tool to its stowed pose, clear of the camera and the devices."""
        ...

    def set_gripper(self, closed: bool) -> Motion:
        """Close or open the gripper. A closed gripper is the 2 cm finger used on switches."""
        ...

    def stop(self) -> None:
        """Stop the arm where it is (hold position) and open the gripper, releasing anything it
        holds. Takes no ticks; safe to call at any time, also from a ``finally``."""
        ...

    def tool_position(self) -> np.ndarray:
        """The tool tip in the base frame, as the arm's encoders report it."""
        ...

    def gripper_opening(self) -> float:
        """Distance between the gripper fingers in metres (0 when fully closed on nothing)."""
        ...

    def fingertip_contact(self) -> bool:
        """Whether the fingertip pressure sensors feel contact now."""
        ...

    def tool_acceleration(self) -> float:
        """Magnitude of the tool's acceleration (m/s²), as a wrist accelerometer reads it."""
        ...

    def time(self) -> float:
        """Robot time in seconds."""
        ...
