"""The one exceptions module of homeskills.

Every error a person can act on derives from :class:`HomeskillsError`; the CLIs print its message
as one line and exit non-zero. It lives in the bottom layer so that every layer can raise it.
"""
from __future__ import annotations

__all__ = [
    "HomeskillsError",
    "ConfigError",
    "StoreError",
    "PerceptionError",
    "RobotError",
    "NavigationError",
    "PluginError",
]


class HomeskillsError(Exception):
    """Base of every homeskills error whose message is meant for a person."""


class ConfigError(HomeskillsError):
    """A file the user wrote (home, task tree, plugin) is wrong; the message names file:line."""

    def __init__(self, message: str, *, path: str | None = None, line: int | None = None,
                 column: int | None = None, key: str | None = None):
        self.path, self.line, self.column, self.key = path, line, column, key
        where = ""
        if path is not None:
            where = str(path)
            if line is not None:
                where += f":{line}"
                if column is not None:
                    where += f":{column}"
            where += ": "
        super().__init__(where + message)
        self.bare_message = message


class StoreError(HomeskillsError):
    """The device store cannot be opened or written; nothing in it was changed."""


class PerceptionError(HomeskillsError):
    """A capture cannot be used: empty point cloud, device out of view, ..."""


class RobotError(HomeskillsError):
    """The robot could not do what it was asked (a fault, not a skill failure)."""


class NavigationError(RobotError):
    """The base could not reach the goal pose."""


class PluginError(HomeskillsError):
    """A skill plugin is missing, broken or malformed."""
