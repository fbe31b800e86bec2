"""The runs table: :class:`LogRun` writes one record per operation of a device, however it ends."""
from __future__ import annotations

import time
from typing import Any

import py_trees
from py_trees.common import Status

from executive.nodes.base import HANDLES
from learning.store import RunRecord

__all__ = ["LogRun", "name_tree", "tree_name"]

_TREE_ATTRIBUTE = "homeskills_tree"


def name_tree(root: py_trees.behaviour.Behaviour, name: str) -> py_trees.behaviour.Behaviour:
    """Say which tree ``root`` is (a file, an API call); run records name it. Returns ``root``."""
    setattr(root, _TREE_ATTRIBUTE, name)
    return root


def tree_name(node: py_trees.behaviour.Behaviour) -> str:
    """The name given to the root of ``node``'s tree with :func:`name_tree`, else its name."""
    while node.parent is not None:
        node = node.parent
    return getattr(node, _TREE_ATTRIBUTE, None) or node.name


class LogRun(py_trees.decorators.Decorator):
    """Pass the child's status through; when the child ends — success, failure, a fault, or
    stopped by Ctrl-C — append a :class:`~learning.store.RunRecord` to the store: tree, device,
    skill, tries (the skill's recorded executions), outcome, reason, start and duration.

    Outcomes: ``success``, ``already_done`` (it succeeded without acting), ``failure``,
    ``fault`` (a node reported one), ``interrupted``.
    """

    def __init__(self, child: py_trees.behaviour.Behaviour, *, device: str, skill: str,
                 name: str | None = None):
        super().__init__(name=name or f"log the run of {skill} on {device}", child=child)
        self.device, self.skill = device, skill
        self.handles: dict[str, Any] = {}
        self._started: float | None = None

    def setup(self, **kwargs: Any) -> None:
        self.handles = {k: kwargs.get(k) for k in HANDLES}

    def initialise(self) -> None:
        context = self.handles["context"]
        self._started = time.time()
        self._first_log = len(context.log) if context is not None else 0

    def update(self) -> Status:
        self.feedback_message = self.decorated.feedback_message
        return self.decorated.status

    def terminate(self, new_status: Status) -> None:
        if self._started is None:
            return
        started, self._started = self._started, None
        store, context = self.handles["store"], self.handles["context"]
        if store is None or context is None:
            return
        tries = sum(1 for entry in context.log[self._first_log:]
                    if entry.get("device") == self.device and entry.get("skill") == self.skill)
        outcome, reason = self._ending(new_status, tries, context)
        store.add_run(RunRecord(self.device, self.skill, started, outcome, tries, reason,
                                tag=context.tag, tree=tree_name(self),
                                duration=time.time() - started))

    def _ending(self, status: Status, tries: int, context) -> tuple[str, str]:
        last = context.state(self.device, self.skill).last_outcome
        said = last.reason if last is not None and last.reason else ""
        if context.fault is not None:
            return "fault", context.fault
        if status == Status.SUCCESS:
            if tries == 0:
                return "already_done", (self.decorated.feedback_message or
                                        "the skill's own last success left it done")
            return "success", said or "verified"
        if status == Status.FAILURE:
            return "failure", said or self.decorated.feedback_message or "failed"
        return "interrupted", "stopped before it ended (Ctrl-C, or the tree stopped it)"
