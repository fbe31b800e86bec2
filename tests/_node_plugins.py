"""Tree-node plugins for the tests (registered by hand-made entry points, never installed)."""
import py_trees

from skills.params import Param


class WaitTicks(py_trees.behaviour.Behaviour):
    """A user's py_trees behaviour: RUNNING for `ticks` ticks, then SUCCESS."""

    kind = "wait_ticks"
    summary = "RUNNING for `ticks` ticks, then SUCCESS."
    parameters = (Param("ticks", int, 2, "ticks to wait", low=1, high=100),)

    def __init__(self, name=None, ticks=2):
        super().__init__(name=name or self.kind)
        self.ticks = ticks
        self.seen_handles = None

    def setup(self, **kwargs):
        self.seen_handles = sorted(kwargs)

    def initialise(self):
        self.count = 0

    def update(self):
        self.count += 1
        self.feedback_message = f"waited {self.count}/{self.ticks}"
        if self.count >= self.ticks:
            return py_trees.common.Status.SUCCESS
        return py_trees.common.Status.RUNNING


class ReservedName(WaitTicks):
    kind = "reserved_name"
    parameters = (Param("children", int, 1, "clashes with the loader's own key"),)


class NoKind(py_trees.behaviour.Behaviour):
    pass


NOT_A_NODE = 42
