"""The arm's calibration as the head camera sees it: ArmCalibration, CalibratedRobot.

An arm whose calibration drifted lands every commanded point a few centimetres from where it is
meant to go, and its encoders still report the commanded place. The head camera sees where the
tool really is (``perception.toolsight``); the correction it measures is kept for the session in
an :class:`ArmCalibration`, and :class:`CalibratedRobot` applies it to every arm command and
reading, below the skills: a skill commands the point it means and the tool arrives there.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from skills.robot import Motion

__all__ = ["ArmCalibration", "CalibratedRobot"]


class ArmCalibration:
    """Where the tool really is minus where the arm's encoders say (base frame, metres):
    ``offset``, the sum of the ``corrections`` measured so far."""

    def __init__(self) -> None:
        self.offset = np.zeros(3)
        self.corrections: list[np.ndarray] = []

    def correct(self, seen: np.ndarray) -> None:
        """Add ``seen``: how far from where the corrected arm says the camera saw the tool."""
        seen = np.asarray(seen, float).reshape(3)
        self.corrections.append(seen.copy())
        self.offset = self.offset + seen


class CalibratedRobot:
    """``robot`` with ``calibration`` applied: a tool target ``p`` is commanded as ``p −
    offset`` (the arm lands it ``offset`` away, at ``p``), the tool position and the tool's
    parts read ``offset`` from where the encoders put them. Everything else is ``robot``'s."""

    def __init__(self, robot: Any, calibration: ArmCalibration):
        self._robot = robot
        self.calibration = calibration

    def _commanded(self, point) -> np.ndarray:
        return np.asarray(point, float) - self.calibration.offset

    def move_tool(self, target, *, speed: float = 0.1, stop_on_contact: bool = False) -> Motion:
        return self._robot.move_tool(self._commanded(target), speed=speed,
                                     stop_on_contact=stop_on_contact)

    def reachable(self, point) -> bool:
        return self._robot.reachable(self._commanded(point))

    def tool_position(self) -> np.ndarray:
        return np.asarray(self._robot.tool_position(), float) + self.calibration.offset

    def tool_boxes(self):
        from perception.toolsight import moved_boxes
        return moved_boxes(self._robot.tool_boxes(), self.calibration.offset)

    def __getattr__(self, name: str):
        return getattr(self._robot, name)
