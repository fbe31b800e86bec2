"""The simulated home's device states on disk, as durable as the store.

A real home keeps its state when the robot's computer crashes: a light left on stays on. The
simulated home does the same through a small JSON file (``{"home": NAME, "devices": {device:
state}}``) that :class:`worlds.SimWorld` rewrites whenever a device's state changes
(:meth:`SimWorld.keep_states_in`). Every write goes to a temporary file in the same folder,
is synced to disk and then renamed over the old one, so the file is always a whole, valid
state — a ``kill -9`` at any moment leaves the states of the last control tick.
"""
from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Mapping

from homeskills.errors import ConfigError

__all__ = ["WorldStateFile"]


class WorldStateFile:
    """One home's device-state file: :meth:`read` what it holds, :meth:`write` atomically."""

    def __init__(self, path: str | Path, home: str):
        self.path, self.home = Path(path), home

    def read(self) -> dict[str, dict[str, Any]]:
        """The saved states by device, or ``{}`` when there is no file or it is another
        home's. A file that is not a state file is an error (it is left alone)."""
        try:
            text = self.path.read_text(encoding="utf-8")
        except FileNotFoundError:
            return {}
        except OSError as exc:
            raise ConfigError(f"cannot read the simulated home's state: {exc}",
                              path=str(self.path)) from None
        try:
            saved = json.loads(text)
        except ValueError as exc:
            raise ConfigError(f"not a world-state file ({exc}); delete it to start from the "
                              f"home file's states", path=str(self.path)) from None
        if not isinstance(saved, dict) or not isinstance(saved.get("devices", {}), dict):
            raise ConfigError("not a world-state file (expected {\"home\": ..., \"devices\": "
                              "{...}}); delete it to start from the home file's states",
                              path=str(self.path))
        if saved.get("home") != self.home:
            return {}
        return {name: dict(state) for name, state in saved.get("devices", {}).items()
                if isinstance(state, dict)}

    def write(self, states: Mapping[str, Mapping[str, Any]]) -> None:
        """Replace the file with ``states``: written to a temporary file, synced, renamed."""
        text = json.dumps({"home": self.home, "devices": states}, indent=1, sort_keys=True)
        tmp = self.path.with_name(f".{self.path.name}.{os.getpid()}.tmp")
        with open(tmp, "w", encoding="utf-8") as out:
            out.write(text)
            out.flush()
            os.fsync(out.fileno())
        os.replace(tmp, self.path)

    def __repr__(self) -> str:
        return f"WorldStateFile({str(self.path)!r}, home={self.home!r})"
