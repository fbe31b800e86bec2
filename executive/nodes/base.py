"""What every executive node shares: declared parameters, runtime handles, fault reporting.

Lifecycle (py_trees): ``__init__`` stores configuration only, so a tree can be built and drawn
with no robot; ``setup(**handles)`` receives the runtime handles; ``initialise()`` starts the
work; ``update()`` polls and returns at once; ``terminate(new_status)`` cancels.
"""
from __future__ import annotations

from typing import Any, ClassVar, Generator, Sequence

import py_trees
from py_trees.common import Status

from executive.context import Context
from homeskills.errors import HomeskillsError
from skills.params import Param, validate_params

__all__ = ["ExecutiveNode", "GeneratorNode", "Status", "HANDLES"]

HANDLES = ("robot", "store", "models", "registry", "home", "rng", "trace", "context", "settings")
"""The keyword arguments ``tree.setup(...)`` passes to every node."""


class ExecutiveNode(py_trees.behaviour.Behaviour):
    """Base of the executive's behaviours.

    Subclasses declare ``kind`` (the YAML name), ``summary`` (one line for the docs) and
    ``parameters``; they implement :meth:`step` instead of ``update`` so that an error a person
    can act on (``HomeskillsError``) becomes FAILURE with the reason, never an exception out of
    the tree.
    """

    kind: ClassVar[str] = ""
    summary: ClassVar[str] = ""
    parameters: ClassVar[Sequence[Param]] = ()

    def __init__(self, name: str | None = None, **params: Any):
        self.config: dict[str, Any] = validate_params(self.parameters, params,
                                                      owner=f"node '{self.kind}'")
        super().__init__(name=name or self.default_name())
        self.handles: dict[str, Any] = {}

    def default_name(self) -> str:
        """The name shown in renders and traces: the kind and its most telling parameters."""
        shown = [str(self.config[k]) for k in ("device", "skill", "strategy")
                 if self.config.get(k) not in (None, "")]
        return f"{self.kind}({', '.join(shown)})" if shown else self.kind

    # --- lifecycle --------------------------------------------------------------------------
    def setup(self, **kwargs: Any) -> None:
        self.handles = {k: kwargs.get(k) for k in HANDLES}
        if self.handles["context"] is None:
            raise HomeskillsError(f"node '{self.name}' was set up without a context")

    @property
    def context(self) -> Context:
        return self.handles["context"]

    @property
    def robot(self):
        return self.handles["robot"]

    @property
    def store(self):
        return self.handles["store"]

    @property
    def models(self):
        """The classifiers fitted from the store's examples (``learning.models.SkillModels``)."""
        models = self.handles.get("models")
        if models is None and self.store is not None:
            from executive.settings import Settings
            settings = self.handles.get("settings") or Settings()
            models = self.handles["models"] = settings.models(self.store)
        return models

    def update(self) -> Status:
        try:
            return self.step()
        except HomeskillsError as exc:
            return self.fault(str(exc))

    def step(self) -> Status:
        raise NotImplementedError

    # --- helpers ----------------------------------------------------------------------------
    def succeed(self, message: str) -> Status:
        self.feedback_message = message
        return Status.SUCCESS

    def fail(self, message: str) -> Status:
        """An ordinary failure (the skill missed, the learner converged): the tree goes on."""
        self.feedback_message = message
        return Status.FAILURE

    def fault(self, message: str) -> Status:
        """A fault (navigation failed, no point cloud, a plugin raised): the runner stops."""
        self.context.report_fault(f"{self.name}: {message}")
        self.feedback_message = f"fault: {message}"
        return Status.FAILURE

    def running(self, message: str) -> Status:
        self.feedback_message = message
        return Status.RUNNING


class GeneratorNode(ExecutiveNode):
    """A node whose work is a generator (a robot motion, a skill): one ``next()`` per tick.

    Subclasses implement :meth:`start` (returns the generator, or raises) and :meth:`finish`
    (turns the generator's return value into a status). Terminating the node early closes the
    generator, which stops the motion.
    """

    progress: ClassVar[str] = "running"

    def initialise(self) -> None:
        self._gen: Generator | None = None
        self._ticks = 0
        self._start_error: str | None = None
        try:
            self._gen = self.start()
        except HomeskillsError as exc:
            self._start_error = str(exc)

    def start(self) -> Generator:
        raise NotImplementedError

    def finish(self, value: Any) -> Status:
        raise NotImplementedError

    def step(self) -> Status:
        if self._start_error is not None:
            return self.fault(self._start_error)
        if self._gen is None:
            return self.fault("nothing to run")
        try:
            next(self._gen)
        except StopIteration as done:
            self._gen = None
            return self.finish(done.value)
        self._ticks += 1
        return self.running(f"{self.progress} (tick {self._ticks})")

    def terminate(self, new_status: Status) -> None:
        if getattr(self, "_gen", None) is not None:
            self._gen.close()
            self._gen = None
            if new_status == Status.INVALID:
                self.feedback_message = f"interrupted after {self._ticks} ticks"
