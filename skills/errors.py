"""Errors of the skill layer and of the Robot protocol it defines."""
from __future__ import annotations

from homeskills.errors import HomeskillsError
from homeskills.plugins import PluginError

__all__ = ["RobotError", "NavigationError", "PluginError"]


class RobotError(HomeskillsError):
    """The robot could not do what it was asked (a fault, not a skill failure)."""


class NavigationError(RobotError):
    """The base could not reach the goal pose."""
