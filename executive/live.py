"""Watching a tree run: py_trees' own display, live.

On a terminal the tree is redrawn in place with every node's status — py_trees'
``unicode_tree(show_status=True)`` in its standard notation (``[-]`` sequence, ``[o]`` selector,
``-^-`` decorator, ``✓ ✕ *`` status marks) — at most ``fps`` times a second and once more when
the tree ends. Anywhere else (a pipe, a log file, CI) every status change is one plain line,
the same events the trace holds.
"""
from __future__ import annotations

import shutil
import sys
import time
from typing import IO, Any

import py_trees

__all__ = ["LiveView", "event_line", "view_mode"]

_MODES = ("auto", "tree", "lines", "off")


def view_mode(requested: str, stream: IO[str]) -> str:
    """``auto`` becomes ``tree`` on a terminal and ``lines`` elsewhere."""
    if requested not in _MODES:
        raise ValueError(f"view must be one of {', '.join(_MODES)}, got {requested!r}")
    if requested != "auto":
        return requested
    return "tree" if getattr(stream, "isatty", lambda: False)() else "lines"


def event_line(event: dict, depth: int | None = None) -> str:
    """One status event as a line: robot time, tick, status, the node indented by depth, the
    message (the format of ``python -m executive.trace``)."""
    parts = str(event["node"]).split("/")
    depth = len(parts) - 1 if depth is None else depth
    t = event.get("time")
    stamp = f"{t:10.2f}" if isinstance(t, (int, float)) else " " * 10
    message = f"  — {event['message']}" if event.get("message") else ""
    return (f"{stamp}  #{event.get('tick', ''):<5} {event['status']:<11} "
            f"{'  ' * depth}{parts[-1]}{message}")


def _lines(text: str) -> list[str]:
    return text.rstrip("\n").split("\n")


def _cut(line: str, width: int) -> str:
    """``line`` cut to ``width`` visible characters (py_trees marks the tip in bold with ANSI
    codes, which take no room)."""
    out, seen, i = [], 0, 0
    while i < len(line) and seen < width:
        if line[i] == "\x1b":
            end = line.find("m", i)
            end = len(line) - 1 if end < 0 else end
            out.append(line[i:end + 1])
            i = end + 1
            continue
        out.append(line[i])
        seen += 1
        i += 1
    if i < len(line):
        out.append("\x1b[0m")
    return "".join(out)


class LiveView:
    """A trace sink that shows the running tree (``mode`` 'tree' or 'lines')."""

    def __init__(self, stream: IO[str] | None = None, mode: str = "auto", fps: float = 10.0):
        self.stream = stream or sys.stderr
        self.mode = view_mode(mode, self.stream)
        self.period = 1.0 / fps if fps > 0 else 0.0
        self._drawn = 0                  # lines of the frame on screen
        self._last_draw = 0.0
        self._root: Any = None
        self._tick = 0
        self.note = ""                   # a progress line shown above the tree (train)

    # --- sink protocol ------------------------------------------------------------------------
    def on_tree(self, root: py_trees.behaviour.Behaviour, record: dict) -> None:
        self._root = root                # the next tree of a command redraws in the same place

    def on_tick(self, root, tick: int, events: list[dict], nodes: dict[int, Any]) -> None:
        self._tick = tick
        if self.mode == "lines":
            for event in events:
                if event.get("type", "status") == "status":
                    self.stream.write(event_line(event) + "\n")
            self.stream.flush()
        elif self.mode == "tree":
            done = root.status != py_trees.common.Status.RUNNING
            now = time.monotonic()
            if done or now - self._last_draw >= self.period:
                self._draw(root, tick)
                self._last_draw = now

    def close(self) -> None:
        if self.mode == "tree" and self._root is not None:
            self._draw(self._root, self._tick)
            self._drawn = 0              # leave the last frame on screen

    # --- drawing -----------------------------------------------------------------------------
    def frame(self, root: py_trees.behaviour.Behaviour, tick: int) -> list[str]:
        """The lines of one frame: a title and py_trees' tree with every node's status; when
        that is taller than the terminal, only the part that has run (py_trees' visited view),
        cut to the terminal's height."""
        width, height = shutil.get_terminal_size((100, 40))
        head = [self.note] if self.note else []
        head.append(f"tick {tick}  {root.name}: {root.status.value}")
        room = max(3, height - 1 - len(head))
        body = _lines(py_trees.display.unicode_tree(root, show_status=True))
        if len(body) > room:
            visited = {n.id: n.status for n in root.iterate()
                       if n.status != py_trees.common.Status.INVALID}
            body = _lines(py_trees.display.unicode_tree(root, show_only_visited=True,
                                                        visited=visited))
        if len(body) > room:
            hidden = len(body) - room + 1
            body = body[:room - 1] + [f"… {hidden} more lines"]
        return [_cut(line, width - 1) for line in (*head, *body)]

    def _draw(self, root, tick: int) -> None:
        lines = self.frame(root, tick)
        up = f"\x1b[{self._drawn}F" if self._drawn else ""
        self.stream.write(up + "\x1b[J" + "\n".join(lines) + "\n")
        self.stream.flush()
        self._drawn = len(lines)
