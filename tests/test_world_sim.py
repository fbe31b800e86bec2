"""SimWorld and SimRobot: the Robot protocol, determinism, ground truth, reachability."""
from __future__ import annotations

import numpy as np
import pytest

import worlds
from skills.robot import Robot
from worlds.bench import finish


def _episode(seed: int):
    """Drive to the rocker, look at it, capture, poke it; return what the robot saw and did."""
    with worlds.SimWorld("hrl_lab", seed=seed, image_size=(64, 48)) as world:
        stop = world.home.tour[0]
        robot = world.robot
        finish(robot.navigate_to(stop.parking_pose))
        hint = (np.linalg.inv(robot.estimated_pose().matrix()) @ np.append(stop.hint, 1))[:3]
        finish(robot.look_at(hint))
        frame = robot.capture()
        finish(robot.set_gripper(True))
        result = finish(robot.move_tool(hint - [0.05, 0, 0], speed=0.1))
        return (frame.rgb.copy(), frame.depth.copy(), world.true_pose(), result,
                robot.tool_position(), robot.time())


def test_simrobot_implements_the_robot_protocol():
    """SimRobot satisfies skills.Robot and reaches every device from its parking pose."""
    with worlds.SimWorld("aware_home", seed=0, image_size=(32, 24)) as world:
        assert isinstance(world.robot, Robot)
        for stop in world.home.tour:
            world.place_robot(stop.parking_pose)
            hint = (np.linalg.inv(stop.parking_pose.matrix()) @ np.append(stop.hint, 1))[:3]
            assert world.robot.reachable(hint), stop.device


def test_same_seed_gives_identical_images_and_outcomes():
    """Two worlds with the same seed see the same pixels and end in the same state."""
    a, b = _episode(11), _episode(11)
    assert np.array_equal(a[0], b[0])
    assert np.array_equal(a[1], b[1], equal_nan=True)
    assert a[2] == b[2] and a[3] == b[3] and a[5] == b[5]
    assert np.array_equal(a[4], b[4])
    c = _episode(12)
    assert c[2] != a[2]


def test_ground_truth_and_set_state():
    """set_device_state changes the ground truth, and the room light follows the switch."""
    with worlds.SimWorld("aware_home", seed=0, image_size=(32, 24)) as world:
        world.set_device_state("rocker_switch", on=True)
        assert world.ground_truth("rocker_switch")["light_on"] is True
        assert world.lights_on()["living_room"] is True
        world.set_device_state("rocker_switch", on=False)
        assert world.lights_on()["living_room"] is False
        world.set_device_state("dark_brown_drawer", open=0.2)
        assert world.ground_truth("dark_brown_drawer")["open"] == pytest.approx(0.2, abs=1e-3)
        with pytest.raises(KeyError, match="no device 'sofa'"):
            world.ground_truth("sofa")
