"""Traces: one JSON line per node status change (time, tick, node path, status, message)."""
from __future__ import annotations

import json
import re
import time
from pathlib import Path
from typing import IO, Any

import py_trees

__all__ = ["Tracer", "node_path"]


def node_path(node: py_trees.behaviour.Behaviour) -> str:
    """The node's names from the root down, joined with '/'."""
    names = []
    while node is not None:
        names.append(node.name)
        node = node.parent
    return "/".join(reversed(names))


_FINISHED = (py_trees.common.Status.SUCCESS.value, py_trees.common.Status.FAILURE.value, "reset")


def _shape(node: py_trees.behaviour.Behaviour) -> str:
    """The feedback that makes a new trace line: while RUNNING, a message that only counts on
    ("driving (tick 93)") is not news."""
    if node.status == py_trees.common.Status.RUNNING:
        return re.sub(r"[-+]?\d[\d.]*", "#", node.feedback_message)
    return node.feedback_message


class Tracer:
    """Collects status changes after each tick; writes them as JSON lines when given a file.

    ``clock`` gives the time written on each line (the robot's time when there is a robot).
    """

    def __init__(self, path: str | Path | None = None, clock: Any = None):
        self.path = Path(path) if path else None
        self.clock = clock or time.time
        self.events: list[dict] = []
        self._last: dict[int, tuple[str, str]] = {}
        self._file: IO[str] | None = None
        if self.path is not None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._file = self.path.open("w", encoding="utf-8")

    def after_tick(self, root: py_trees.behaviour.Behaviour, tick: int) -> None:
        """Record every node whose status or (beyond counters) feedback changed in this tick."""
        now = float(self.clock())
        for node in root.iterate():
            seen = (node.status.value, _shape(node))
            if self._last.get(id(node)) == seen:
                continue
            if node.status == py_trees.common.Status.INVALID:
                last = self._last.get(id(node))
                # a finished node being reset is not news (a halted RUNNING one is); forget
                # its last status so that its next run is written again
                if last is None or last[0] in _FINISHED:
                    if last is not None:
                        self._last[id(node)] = ("reset", "")
                    continue
            self._last[id(node)] = seen
            self.emit({"time": round(now, 3), "tick": tick, "node": node_path(node),
                       "status": node.status.value, "message": node.feedback_message})

    def emit(self, event: dict) -> None:
        self.events.append(event)
        if self._file is not None:
            self._file.write(json.dumps(event) + "\n")
            self._file.flush()

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None
