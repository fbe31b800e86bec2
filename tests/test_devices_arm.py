"""The simulated arm: straight-line motions, contact, holding, grasping only what it encloses."""
from __future__ import annotations

import numpy as np
import pytest

from _bench_scene import BenchWorld
from worlds.bench import run_to_end


@pytest.fixture(scope="module")
def toggle_bench():
    world = BenchWorld("toggle", execution_noise=0.0)
    yield world
    world.close()


@pytest.fixture(scope="module")
def drawer_bench():
    world = BenchWorld("drawer", execution_noise=0.0)
    yield world
    world.close()


def test_move_tool_reaches_a_free_target(toggle_bench):
    """A free-space target is reached within the tolerance, one yield per tick."""
    world = toggle_bench
    world.reset(on=False)
    target = np.array([0.40, -0.05, 1.0])
    result, ticks = run_to_end(world.arm.move_tool(target, speed=0.2))
    assert result.reached and not result.contact
    assert np.linalg.norm(world.arm.tool_position() - target) < world.arm.config.tolerance
    assert ticks >= np.linalg.norm(target - world.arm.config.home) / (0.2 / 30) - 1


def test_unreachable_target_is_refused_without_ticks(toggle_bench):
    """A target beyond the reach limit is refused before any tick."""
    world = toggle_bench
    world.reset(on=False)
    result, ticks = run_to_end(world.arm.move_tool(np.array([1.5, 0.0, 1.0])))
    assert not result.reached and ticks == 0 and "reach" in result.reason
    assert not world.arm.reachable(np.array([0.02, 0.0, 0.9]))


def test_closing_a_motion_holds_the_tool(toggle_bench):
    """Closing a motion mid-way leaves the tool where it was."""
    world = toggle_bench
    world.reset(on=False)
    motion = world.arm.move_tool(np.array([0.45, 0.0, 1.0]), speed=0.2)
    for _ in range(10):
        next(motion)
    motion.close()
    here = world.arm.tool_position()
    world.step(120)
    assert np.linalg.norm(world.arm.tool_position() - here) < 0.003


def test_stop_on_contact_stops_at_the_wall(toggle_bench):
    """A guarded reach at the wall beside the plate stops with contact at the wall's surface."""
    world = toggle_bench
    world.reset(on=False)
    run_to_end(world.arm.set_gripper(True))
    wall = world.device_point(0.15, 0.0, x=-0.006)
    run_to_end(world.arm.move_tool(wall - [0.08, 0, 0], speed=0.3))
    result, _ = run_to_end(world.arm.move_tool(wall + [0.03, 0, 0], speed=0.05,
                                                 stop_on_contact=True))
    assert result.contact
    assert world.arm.fingertip_contact()
    assert abs(world.arm.tool_position()[0] - wall[0]) < 0.004


def test_gripper_closes_empty_to_zero(drawer_bench):
    """Closing on nothing shuts the gripper fully and grasps nothing; stop() reopens it."""
    world = drawer_bench
    world.reset(open=0.0)
    run_to_end(world.arm.set_gripper(True))
    assert world.arm.gripper_opening() < 0.002
    assert world.arm.holding() is None
    world.arm.stop()
    world.step(60)
    assert world.arm.gripper_opening() > 0.03


def test_grasp_only_around_the_handle(drawer_bench):
    """Closed around the handle bar it holds the handle and pulls the drawer; beside it not."""
    world = drawer_bench
    arm = world.arm
    bar = world.device_point(0.0, 0.0, x=0.035)
    for dy, should_hold in ((0.0, True), (0.12, False)):
        world.reset(open=0.0)
        run_to_end(arm.set_gripper(False))
        run_to_end(arm.move_tool(bar + [-0.12, dy, 0], speed=0.3))
        run_to_end(arm.move_tool(bar + [0.02, dy, 0], speed=0.05, stop_on_contact=True))
        run_to_end(arm.set_gripper(True))
        assert (arm.holding() is not None) is should_hold
        assert (arm.gripper_opening() > 0.008) is should_hold
        run_to_end(arm.move_tool(arm.tool_position() - [0.15, 0, 0], speed=0.1))
        opened = world.ground_truth()["open"]
        assert (opened > 0.12) is should_hold
        arm.stop()
        assert arm.holding() is None


def test_on_base_moved_parks_the_tool_at_home(toggle_bench):
    """After the base moves, the tool is back at its home pose in the base frame."""
    world = toggle_bench
    world.reset(on=False)
    run_to_end(world.arm.move_tool(np.array([0.45, 0.0, 1.0]), speed=0.3))
    world.T_map_base = np.array([[0, -1, 0, 0.2], [1, 0, 0, -0.1], [0, 0, 1, 0], [0, 0, 0, 1.0]])
    world.arm.on_base_moved()
    world.step(30)
    assert np.allclose(world.arm.tool_position(), world.arm.config.home, atol=0.004)
    world.T_map_base = np.eye(4)
    world.arm.on_base_moved()


def test_stowed_tool_is_out_of_the_head_cameras_view():
    """From every tour stop, looking at the device, no part of the stowed tool is in the image."""
    from worlds.sim import SimWorld
    with SimWorld("aware_home", seed=0, image_size=(80, 60)) as world:
        home = np.asarray(world.arm.config.home)
        corners = np.array([[dx, dy, dz] for dx in (-0.07, 0.0) for dy in (-0.02, 0.02)
                            for dz in (-0.035, 0.035)]) + home
        for stop in world.home.tour:
            world.place_robot(stop.parking_pose)
            hint_base = np.linalg.inv(world.true_pose().matrix()) @ np.append(stop.hint, 1.0)
            run_to_end(world.robot.look_at(hint_base[:3]))
            frame = world.robot.capture()
            T_cam_base = np.linalg.inv(frame.T_base_cam)
            cam = (T_cam_base @ np.c_[corners, np.ones(len(corners))].T)[:3]
            uv = (frame.K @ cam)[:2] / cam[2]
            inside = ((cam[2] > 0) & (uv[0] >= 0) & (uv[0] < frame.width) & (uv[1] >= 0)
                      & (uv[1] < frame.height))
            assert not inside.any(), f"tool visible from {stop.device}'s parking pose"
