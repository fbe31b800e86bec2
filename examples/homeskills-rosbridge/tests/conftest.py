"""Fixtures: a stand-in rosbridge server on a free port, and the adapter connected to it."""
from __future__ import annotations

import time

import pytest

from executive.robots import robot_settings
from homeskills_rosbridge.plugin import RosbridgeRobotPlugin
from homeskills_rosbridge.standin import StandInRobot, StandInServer


@pytest.fixture
def standin():
    """A fresh stand-in (wall 0.70 m ahead of the base) for each test."""
    with StandInServer(model=StandInRobot(wall_x=0.70)) as server:
        yield server


@pytest.fixture
def handle(standin):
    """The rosbridge plugin opened against the stand-in, closed after the test."""
    config = robot_settings(RosbridgeRobotPlugin, {"port": standin.port, "rate_hz": 50.0})
    opened = RosbridgeRobotPlugin().open(None, seed=0, image_size=(64, 48), config=config)
    yield opened
    opened.close()


@pytest.fixture
def robot(handle):
    return handle.robot


def drive(motion, period: float = 0.02, max_ticks: int = 2000):
    """Advance a motion one tick per ``period`` (as the executive does) to its end."""
    for _ in range(max_ticks):
        try:
            next(motion)
        except StopIteration as done:
            return done.value
        time.sleep(period)
    motion.close()
    raise AssertionError(f"the motion did not end within {max_ticks} ticks")


def wait_for(condition, timeout: float = 3.0) -> bool:
    """Poll ``condition()`` until true (the stand-in runs in its own thread)."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        if condition():
            return True
        time.sleep(0.01)
    return False
