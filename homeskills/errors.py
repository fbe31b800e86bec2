"""The error base every layer derives from, and the one error every layer may raise.

Every error a person can act on derives from :class:`HomeskillsError`; the CLIs print its message
as one line and exit non-zero. Each layer owns its other errors: ``learning.errors.StoreError``,
``perception.errors.PerceptionError``, ``skills.errors`` (``RobotError``, ``NavigationError``,
``PluginError``).
"""
from __future__ import annotations

__all__ = ["HomeskillsError", "ConfigError"]


class HomeskillsError(Exception):
    """Base of every homeskills error whose message is meant for a person."""


class ConfigError(HomeskillsError):
    """A file or setting the user wrote (home, task tree, plugin, option) is wrong; the message
    names ``file:line:column`` when it comes from a file."""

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
