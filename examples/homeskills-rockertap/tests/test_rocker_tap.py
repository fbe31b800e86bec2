"""The rocker-tap pair against the scripted stand-in robot from skills.testing."""
from __future__ import annotations

import numpy as np
import pytest

from homeskills_rockertap import RockerTapOff, RockerTapOn
from skills.testing import Latch, ScriptedRobot, check_skill, wall

POINT = np.array([0.6, 0.0, 1.05])


def drive(gen, limit=10_000):
    """Advance a skill generator to its end; return (Outcome, ticks)."""
    for ticks in range(limit):
        try:
            next(gen)
        except StopIteration as done:
            return done.value, ticks
    raise AssertionError("did not end")


@pytest.mark.parametrize("cls, other", [(RockerTapOn, RockerTapOff), (RockerTapOff, RockerTapOn)])
def test_pair_passes_the_skill_contract(cls, other):
    """Both halves meet the homeskills skill contract, pairing included."""
    check_skill(cls, complement_cls=other, point=POINT)


def test_tap_that_flips_the_light_succeeds_and_hands_on_below():
    """A tap that reaches the rocker flips the scripted light; on hands on the point 5 cm lower."""
    robot = ScriptedRobot(contact=wall(0.6), brightness=Latch(wall(0.6), off=0.3, on=0.6))
    outcome, _ = drive(RockerTapOn().execute(robot, POINT))
    assert outcome.success, outcome.reason
    assert np.allclose(outcome.next_point, POINT - [0, 0, 0.05])
    presses = [c for c in robot.calls_to("move_tool") if c.kwargs.get("stop_on_contact")]
    assert len(presses) == 1 and presses[0].kwargs["speed"] == 0.25


def test_tap_on_a_dead_switch_fails():
    """Contact without a brightness change is a failure, with the measured change as reason."""
    robot = ScriptedRobot(contact=wall(0.6), brightness=0.4)
    outcome, _ = drive(RockerTapOff().execute(robot, POINT))
    assert not outcome.success and "+0.000" in outcome.reason


def test_tap_in_the_air_fails_without_pressing():
    """When the surface is beyond reach_beyond, the tap fails and never pushes further."""
    robot = ScriptedRobot(contact=wall(0.8), brightness=Latch(wall(0.8)))
    outcome, _ = drive(RockerTapOn().execute(robot, POINT))
    assert not outcome.success and "no contact" in outcome.reason
    assert robot.tool_position()[0] < 0.8
