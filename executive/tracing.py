"""Traces (format ``homeskills.trace/2``): what a run did, as JSON lines a person can read later.

A trace file starts with one ``header`` record (schema, versions, home, seed, command). Each
tree run appends a ``tree`` record (its definition: every node with a unique ``id``, its parent,
name, YAML kind, unique path and parameters), then — from py_trees' post-tick hook — one
``status`` record per node whose status or (beyond counters) feedback changed, and one
``decision`` record whenever a perceive / select / act step finishes (candidates, the chosen
point, its SVM decision value, the outcome). The format is documented in ``docs/traces.md``.

Besides the file, a :class:`Tracer` feeds *sinks*: the live view (:mod:`executive.live`) and the
Rerun recording (:mod:`executive.recording`) see the same tree and the same events.
"""
from __future__ import annotations

import functools
import json
import platform
import re
import time
from pathlib import Path
from typing import IO, Any, Iterable, Protocol

import py_trees

from executive.decisions import decision_of

__all__ = ["Tracer", "TraceSink", "TRACE_SCHEMA", "node_path", "tree_definition", "versions",
           "environment"]

TRACE_SCHEMA = "homeskills.trace/2"


def node_path(node: py_trees.behaviour.Behaviour) -> str:
    """The node's names from the root down, joined with '/' (siblings of the same name are told
    apart by their position: ``force success[2]``)."""
    names = []
    while node is not None:
        parent = node.parent
        name = node.name
        if parent is not None:
            twins = [c for c in parent.children if c.name == node.name]
            if len(twins) > 1:
                name = f"{name}[{next(i for i, c in enumerate(twins, 1) if c is node)}]"
        names.append(name)
        node = parent
    return "/".join(reversed(names))


def _kind(node: py_trees.behaviour.Behaviour) -> str:
    return getattr(type(node), "kind", "") or type(node).__name__


def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, (str, int, float, bool)) or value is None:
        return value
    return str(value)


def tree_definition(root: py_trees.behaviour.Behaviour, first_id: int = 0) -> list[dict]:
    """Every node of the tree, depth first: id, parent id, name, kind, class, path, params."""
    ids: dict[int, int] = {}
    nodes = []
    order = _preorder(root)
    for i, node in enumerate(order):
        ids[id(node)] = first_id + i
    for node in order:
        nodes.append({"id": ids[id(node)],
                      "parent": ids.get(id(node.parent)) if node.parent is not None else None,
                      "name": node.name, "kind": _kind(node),
                      "class": f"{type(node).__module__}.{type(node).__qualname__}",
                      "path": node_path(node),
                      "params": _jsonable(getattr(node, "config", {}) or {})})
    return nodes


def _preorder(root: py_trees.behaviour.Behaviour) -> list:
    out, stack = [], [root]
    while stack:
        node = stack.pop()
        out.append(node)
        stack.extend(reversed(node.children))
    return out


def versions() -> dict[str, str]:
    """The versions a trace was written with."""
    from homeskills import __version__
    env = environment()
    return {"homeskills": __version__, "py_trees": env.get("py_trees", "unknown"),
            "python": env["python"]}


PACKAGES = ("numpy", "scipy", "scikit-learn", "pybullet", "opencv-python-headless",
            "open3d-cpu", "open3d", "py_trees")
"""The packages whose releases can move an evaluation's numbers (:func:`environment`)."""


@functools.lru_cache(maxsize=1)
def _environment() -> tuple[tuple[str, str], ...]:
    from importlib.metadata import PackageNotFoundError, version
    found = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            found[name] = version(name)
        except PackageNotFoundError:
            pass
    found["processor"] = _processor() or platform.machine()
    return tuple(found.items())


def environment() -> dict[str, str]:
    """What numbers were computed with: Python, the installed :data:`PACKAGES` and the
    processor (a report and every trace header record it: another release or processor can
    round differently). Read once per process."""
    return dict(_environment())


def _processor() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


_FINISHED = (py_trees.common.Status.SUCCESS.value, py_trees.common.Status.FAILURE.value, "reset")


def _shape(node: py_trees.behaviour.Behaviour) -> str:
    """The feedback that makes a new trace line: while RUNNING, a message that only counts on
    ("driving (tick 93)") is not news."""
    if node.status == py_trees.common.Status.RUNNING:
        return re.sub(r"[-+]?\d[\d.]*", "#", node.feedback_message)
    return node.feedback_message


class TraceSink(Protocol):
    """What a live view or a recording implements to see a run as it happens."""

    def on_tree(self, root: py_trees.behaviour.Behaviour, record: dict) -> None: ...
    def on_tick(self, root: py_trees.behaviour.Behaviour, tick: int, events: list[dict],
                nodes: dict[int, Any]) -> None: ...
    def close(self) -> None: ...


class Tracer:
    """Collects what changed after each tick; writes it as JSON lines when given a file and
    hands it to the sinks.

    ``clock`` gives the time written on each line (the robot's time when there is a robot);
    ``meta`` goes into the header (home, seed, command, ...); ``sinks`` see every tree and tick.
    """

    def __init__(self, path: str | Path | None = None, clock: Any = None, *,
                 meta: dict | None = None, sinks: Iterable[TraceSink] = ()):
        self.path = Path(path) if path else None
        self.clock = clock or time.time
        self.meta = dict(meta or {})
        self.sinks = list(sinks)
        self.events: list[dict] = []          # status records, in order
        self.decisions: list[dict] = []       # decision records, in order
        self.runs = 0
        self._last: dict[int, tuple[str, str]] = {}
        self._ids: dict[int, int] = {}          # id(node) -> trace id
        self._nodes: dict[int, Any] = {}        # trace id -> node
        self._next_id = 0
        self._file: IO[str] | None = None
        if self.path is not None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._file = self.path.open("w", encoding="utf-8")
        self._write({"type": "header", "schema": TRACE_SCHEMA,
                     "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "versions": versions(),
                     "environment": environment(), **_jsonable(self.meta)})

    def attach(self, tree: py_trees.trees.BehaviourTree) -> None:
        """Trace a tree that is about to run: write its definition, follow its ticks (py_trees'
        post-tick hook)."""
        self.runs += 1
        definition = tree_definition(tree.root, self._next_id)
        for node, entry in zip(_preorder(tree.root), definition):
            self._ids[id(node)] = entry["id"]
            self._nodes[entry["id"]] = node
        self._next_id += len(definition)
        record = {"type": "tree", "run": self.runs, "root": definition[0]["id"],
                  "nodes": definition}
        self._write(record)
        for sink in self.sinks:
            sink.on_tree(tree.root, record)
        # py_trees counts a tick after its post-tick handlers ran: this is tick count + 1
        tree.add_post_tick_handler(lambda t: self.after_tick(t.root, t.count + 1))

    def node_id(self, node: py_trees.behaviour.Behaviour) -> int | None:
        return self._ids.get(id(node))

    def after_tick(self, root: py_trees.behaviour.Behaviour, tick: int) -> None:
        """Record every node whose status or (beyond counters) feedback changed in this tick,
        and the decision of every perceive / select / act step that finished."""
        if id(root) not in self._ids:              # a tree run without attach() (v1 callers)
            self._adopt(root)
        now = round(float(self.clock()), 3)
        events = []
        for node in _preorder(root):
            seen = (node.status.value, _shape(node))
            key = self._ids.get(id(node), -1)
            if self._last.get(key) == seen:
                continue
            if node.status == py_trees.common.Status.INVALID:
                last = self._last.get(key)
                # a finished node being reset is not news (a halted RUNNING one is); forget
                # its last status so that its next run is written again
                if last is None or last[0] in _FINISHED:
                    if last is not None:
                        self._last[key] = ("reset", "")
                    continue
            self._last[key] = seen
            event = {"type": "status", "run": self.runs, "time": now, "tick": tick,
                     "id": key, "node": node_path(node), "status": node.status.value,
                     "message": node.feedback_message}
            events.append(self._record(event))
            if node.status in (py_trees.common.Status.SUCCESS, py_trees.common.Status.FAILURE):
                decision = decision_of(node)
                if decision is not None:
                    events.append(self._record({"type": "decision", "run": self.runs,
                                                "time": now, "tick": tick, "id": key,
                                                "node": event["node"], **decision}))
        for sink in self.sinks:
            sink.on_tick(root, tick, events, self._nodes)

    def _adopt(self, root: py_trees.behaviour.Behaviour) -> None:
        class _Tree:                                # what attach() reads of a BehaviourTree
            def __init__(self, r):
                self.root = r

            def add_post_tick_handler(self, handler):
                pass
        self.attach(_Tree(root))

    def emit(self, event: dict) -> None:
        """Write one record (a ``status`` record unless it says otherwise)."""
        self._record({"type": "status", "run": self.runs, **event})

    def _record(self, event: dict) -> dict:
        (self.decisions if event["type"] == "decision" else self.events).append(event)
        self._write(event)
        return event

    def _write(self, record: dict) -> None:
        if self._file is not None:
            self._file.write(json.dumps(record) + "\n")
            self._file.flush()

    def close(self) -> None:
        """End the trace (an ``end`` record: ``trace --follow`` stops there) and the sinks."""
        for sink in self.sinks:
            sink.close()
        self.sinks = []
        if self._file is not None:
            self._write({"type": "end", "runs": self.runs,
                         "ended": time.strftime("%Y-%m-%dT%H:%M:%S%z")})
            self._file.close()
            self._file = None
