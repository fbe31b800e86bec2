"""The tick rate in robot time: the runner sleeps for a real robot, never for the simulator;
the timeout decorator counts robot time."""
from __future__ import annotations

import py_trees
import pytest
from py_trees.common import Status

from executive.pacing import Pacer, RobotTimeout, TickRate
from executive.runner import run_tree
from homeskills.errors import ConfigError


class Clock:
    """A robot clock that only sleeping (or a motion) moves."""

    def __init__(self):
        self.now, self.sleeps = 100.0, []

    def __call__(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.sleeps.append(seconds)
        self.now += seconds


def test_a_realtime_pacer_sleeps_the_rest_of_each_period():
    """Ticks that take 0.01 s of a 0.05 s period sleep 0.04 s each."""
    clock = Clock()
    pacer = Pacer(TickRate(0.05, realtime=True), clock, clock.sleep)
    pacer.start()
    for _ in range(4):
        clock.now += 0.01            # the tick's own work
        pacer.wait()
    assert clock.sleeps == pytest.approx([0.04] * 4)
    assert clock.now == pytest.approx(100.2) and pacer.overruns == 0


def test_an_overrun_restarts_the_schedule_instead_of_bursting():
    """A tick that took 3 periods is counted; the next ticks keep the period from there."""
    clock = Clock()
    pacer = Pacer(TickRate(0.05, realtime=True), clock, clock.sleep)
    pacer.start()
    clock.now += 0.15
    pacer.wait()
    clock.now += 0.01
    pacer.wait()
    assert pacer.overruns == 1 and clock.sleeps == pytest.approx([0.04])


def test_a_simulated_robot_is_never_slept_for():
    """realtime=False (the simulator advances its own clock): wait() returns at once."""
    clock = Clock()
    pacer = Pacer(TickRate(1 / 30), clock, clock.sleep)
    pacer.start()
    for _ in range(10):
        pacer.wait()
    assert clock.sleeps == [] and Pacer(None, clock, clock.sleep).paces is False


def test_a_tick_period_outside_reason_is_a_config_error():
    with pytest.raises(ConfigError, match=r"tick period must be a number of seconds in \(0, 10\]"):
        TickRate(0.0)


class _Robot:
    def __init__(self, clock):
        self.time = clock


def test_run_tree_keeps_a_real_robots_tick_rate():
    """Ten ticks at 20 Hz take 0.45 s of robot time (sleeps between ticks, none after the
    last); the same tree on a simulated rate never sleeps."""
    clock = Clock()
    root = py_trees.behaviours.TickCounter(name="ten", duration=9,
                                           completion_status=Status.SUCCESS)
    result = run_tree(root, robot=_Robot(clock), rate=TickRate(0.05, realtime=True),
                      sleep=clock.sleep)
    assert result.ok and result.ticks == 10
    assert len(clock.sleeps) == 9 and clock.now - 100.0 == pytest.approx(0.45)
    clock.sleeps.clear()
    root = py_trees.behaviours.TickCounter(name="ten", duration=9,
                                           completion_status=Status.SUCCESS)
    assert run_tree(root, robot=_Robot(clock), rate=TickRate(0.05), sleep=clock.sleep).ok
    assert clock.sleeps == []


def test_timeout_counts_robot_time_not_wall_time():
    """A child that runs forever fails once 0.98 s of robot time have passed — on the 21st
    tick of 0.05 s — however fast the ticks run on the wall clock; the child is stopped."""
    clock = Clock()
    child = py_trees.behaviours.Running(name="forever")
    root = RobotTimeout("timeout", child, duration=0.98)
    result = run_tree(root, robot=_Robot(clock), rate=TickRate(0.05, realtime=True),
                      sleep=clock.sleep)
    assert result.status == Status.FAILURE and child.status == Status.INVALID
    assert result.ticks == 21 and "timed out after 0.98 s of robot time" in root.feedback_message


def test_the_timeout_node_of_task_trees_is_the_robot_time_one():
    """The YAML `timeout` decorator builds a RobotTimeout."""
    from executive import catalog
    types = catalog.node_catalog() if hasattr(catalog, "node_catalog") else catalog.CATALOG
    node = types["timeout"].build(None, "", {"seconds": 2.0},
                                  [py_trees.behaviours.Success(name="x")])
    assert isinstance(node, RobotTimeout) and node.duration == 2.0
