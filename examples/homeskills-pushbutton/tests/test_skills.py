"""The push_button pair against the scripted stand-in robot (no simulator)."""
from __future__ import annotations

import numpy as np
import pytest

from homeskills_pushbutton.skills import PressOff, PressOn
from skills.testing import Latch, ScriptedRobot, check_skill, wall

POINT = np.array([0.6, 0.0, 1.10])


def drive(gen, limit=10_000):
    for _ in range(limit):
        try:
            next(gen)
        except StopIteration as done:
            return done.value
    raise AssertionError("did not end")


@pytest.mark.parametrize("cls, other", [(PressOn, PressOff), (PressOff, PressOn)])
def test_pair_passes_the_skill_contract(cls, other):
    """Both halves meet the homeskills skill contract, pairing included."""
    check_skill(cls, complement_cls=other, point=POINT)


def test_a_press_that_latches_succeeds_and_hands_on_the_other_button():
    """On: the scripted light latches on at contact → success; next_point is the OFF button,
    next_offset below; off hands on the point as far above."""
    robot = ScriptedRobot(contact=wall(0.6), brightness=Latch(wall(0.6), off=0.3, on=0.6))
    outcome = drive(PressOn().execute(robot, POINT))
    assert outcome.success, outcome.reason
    assert np.allclose(outcome.next_point, POINT - [0, 0, 0.056])
    robot = ScriptedRobot(contact=wall(0.6), brightness=Latch(wall(0.6), off=0.3, on=0.6,
                                                               lit=True))
    outcome = drive(PressOff(next_offset=0.05).execute(robot, POINT))
    assert outcome.success, outcome.reason
    assert np.allclose(outcome.next_point, POINT + [0, 0, 0.05])


def test_pressing_the_wrong_way_fails():
    """Off while the light goes on (it was off) is a failure: the room got brighter."""
    robot = ScriptedRobot(contact=wall(0.6), brightness=Latch(wall(0.6), off=0.3, on=0.6))
    outcome = drive(PressOff().execute(robot, POINT))
    assert not outcome.success and "brightness changed by +" in outcome.reason


def test_no_contact_is_a_failure_that_says_so():
    """A wall beyond the overshoot: no contact, no press, a failure naming it."""
    robot = ScriptedRobot(contact=wall(0.8), brightness=Latch(wall(0.8)))
    outcome = drive(PressOn().execute(robot, POINT))
    assert not outcome.success and "no contact" in outcome.reason
    assert robot.tool_position()[0] < 0.8
