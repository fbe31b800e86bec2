"""drawer.close's push on the scripted robot: when the tool has lost the drawer and when it is
blocked by a shut one whose contact reading flickers off.

The drawer front starts at base x = 0.40; the push carries it until it shuts at x = 0.60 (the
flat wall the scripted camera sees, so the look after the push finds nothing proud).
"""
from dataclasses import dataclass

import numpy as np

from skills.builtin.drawer import DrawerClose
from skills.testing import ScriptedRobot

FRONT, SHUT = 0.40, 0.60
POINT = np.array([FRONT, 0.0, 1.0])


@dataclass(eq=False)
class PushedDrawer(ScriptedRobot):
    """The tool carries the front from FRONT to ``shut`` (None: the drawer never stops it) and is
    held there. Contact reads true from the front on, but only ``held_ticks`` ticks once held
    still (then off, as a sensor at zero penetration reads), and false past ``slips_at``."""

    shut: float | None = SHUT
    held_ticks: int = 1
    slips_at: float = np.inf

    def __post_init__(self) -> None:
        super().__post_init__()
        self.scene_x = self.shut if self.shut is not None else SHUT
        self._held = 0
        self.contact = self._touching

    def tool_position(self) -> np.ndarray:
        here = super().tool_position()
        if self.shut is not None:
            here[0] = min(here[0], self.shut)
        return here

    def _tick(self) -> None:
        super()._tick()
        blocked = self.shut is not None and self._tool[0] > self.shut + 1e-9
        self._held = self._held + 1 if blocked else 0

    def _touching(self, robot: ScriptedRobot) -> bool:
        x = float(self._tool[0])
        return FRONT - 1e-6 <= x < self.slips_at and self._held <= self.held_ticks


def _push(robot: PushedDrawer):
    run = DrawerClose().execute(robot, POINT)
    try:
        while True:
            next(run)
    except StopIteration as done:
        return done.value


def test_a_push_held_still_by_the_shut_drawer_is_blocked_though_contact_reads_off():
    """The sensor stops reading contact a tick after the drawer shuts; the tool stands still
    against it, so the push ended blocked and the look found the drawer flush: success."""
    outcome = _push(PushedDrawer(held_ticks=1))
    assert outcome.success, outcome.reason
    assert "stopped against the cabinet" in outcome.reason
    assert "pushed 20.0 cm" in outcome.reason


def test_a_tool_that_slides_off_and_moves_on_has_lost_the_drawer():
    """Contact ends at x = 0.5 and the tool travels on freely: lost contact, a failure — standing
    still is what tells a blocked push from a lost one."""
    outcome = _push(PushedDrawer(shut=None, slips_at=0.5))
    assert not outcome.success
    assert "without the drawer stopping" in outcome.reason


def test_a_push_that_reads_contact_throughout_is_blocked_as_before():
    outcome = _push(PushedDrawer(held_ticks=10_000))
    assert outcome.success, outcome.reason
