"""Ticking a tree to the end: faults stop it, Ctrl-C interrupts it cleanly."""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any, Callable

import py_trees
from py_trees.common import Status

from executive.context import Context
from executive.pacing import Pacer, TickRate, robot_clock
from executive.settings import Settings
from executive.tracing import Tracer

__all__ = ["RunResult", "run_tree", "TickRate"]


@dataclass
class RunResult:
    """How a tree run ended."""

    status: Status
    ticks: int
    fault: str | None = None
    interrupted: bool = False
    message: str = ""
    overruns: int = 0        # ticks that took longer than the tick period (a real robot)

    @property
    def ok(self) -> bool:
        return self.status == Status.SUCCESS and not self.fault and not self.interrupted


def run_tree(root: py_trees.behaviour.Behaviour, *, robot: Any = None, store: Any = None,
             models: Any = None, registry: Any = None, home: Any = None, rng: Any = None,
             context: Context | None = None, settings: Settings | None = None,
             tracer: Tracer | None = None, max_ticks: int = 1_000_000,
             rate: TickRate | None = None,
             sleep: Callable[[float], None] = time.sleep) -> RunResult:
    """Set the tree up with the handles and tick it until it ends, a node reports a fault,
    ``max_ticks`` pass, or Ctrl-C. Every path out stops the running nodes (which stops the
    arm); examples recorded so far are already committed.

    ``rate`` is the robot's tick period in robot time: with a real-time robot the loop sleeps
    (``sleep``, default ``time.sleep``) to keep it; a simulator's clock advances by itself."""
    context = context if context is not None else Context()
    tree = py_trees.trees.BehaviourTree(root)
    if models is None and store is not None:
        models = (settings or Settings()).models(store)
    tree.setup(robot=robot, store=store, models=models, registry=registry, home=home, rng=rng, trace=tracer,
               context=context, settings=settings or Settings())
    if tracer is not None:
        tracer.attach(tree)          # its definition, then every tick from the post-tick hook
    ticks = 0
    pacer = Pacer(rate, robot_clock(robot), sleep)
    pacer.start()
    try:
        while ticks < max_ticks:
            tree.tick()
            ticks += 1
            if context.fault is not None or root.status != Status.RUNNING:
                break
            pacer.wait()
    except KeyboardInterrupt:
        root.stop(Status.INVALID)
        if tracer is not None:
            tracer.after_tick(root, ticks)
            tracer.emit({"time": None, "tick": ticks, "node": root.name, "status": "INTERRUPTED",
                         "message": "Ctrl-C: running nodes stopped, the arm is stopped"})
        return RunResult(Status.INVALID, ticks, context.fault, True, "interrupted by Ctrl-C",
                         pacer.overruns)
    status = root.status
    if status == Status.RUNNING:
        root.stop(Status.INVALID)
        if tracer is not None:
            tracer.after_tick(root, ticks)
        if context.fault is None:
            return RunResult(Status.INVALID, ticks, None, False, f"stopped after {ticks} ticks",
                             pacer.overruns)
    return RunResult(status, ticks, context.fault, False, root.feedback_message, pacer.overruns)
