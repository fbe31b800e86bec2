"""The adapter against the stand-in rosbridge server: a real websocket, the rosbridge v2 JSON
protocol, a simulated robot behind it (not ROS — see the README)."""
import numpy as np
import pytest

from perception.cloud import RegisteredCloud
from skills.errors import NavigationError, RobotError
from skills.robot import Pose2D, Robot

from conftest import drive, wait_for


def _twists(standin):
    return [m["msg"]["twist"]["linear"] for m in standin.ops("publish")
            if m["topic"] == "/servo_node/delta_twist_cmds"]


def _last_twist_is_zero(standin) -> bool:
    """Whether the last arm command the stand-in received (it arrives asynchronously) is zero."""
    def zero():
        twists = _twists(standin)
        return bool(twists) and (twists[-1]["x"], twists[-1]["y"], twists[-1]["z"]) == (0, 0, 0)
    return wait_for(zero)


def test_the_adapter_implements_the_robot_protocol(robot, handle):
    """It is a skills.Robot, ticks in real time at the configured rate, has no ground truth."""
    assert isinstance(robot, Robot)
    assert handle.realtime and handle.tick_period == pytest.approx(0.02) and handle.world is None


def test_navigation_reaches_the_goal_through_nav2(robot, standin):
    """NavigateToPose: the base arrives, TF says so, and the goal went out in the map frame."""
    result = drive(robot.navigate_to(Pose2D(0.6, -0.3, 0.5)))
    assert result.reached and result.travelled == pytest.approx(0.67, abs=0.05)
    pose = robot.estimated_pose()
    assert (pose.x, pose.y, pose.theta) == pytest.approx((0.6, -0.3, 0.5), abs=0.01)
    (goal,) = standin.ops("send_action_goal")
    assert goal["action"] == "/navigate_to_pose"
    assert goal["action_type"] == "nav2_msgs/action/NavigateToPose"
    assert goal["args"]["pose"]["header"]["frame_id"] == "map"


def test_an_aborted_navigation_is_a_navigation_error(robot):
    """Nav2 aborting (a goal inside an obstacle) raises NavigationError naming the goal."""
    with pytest.raises(NavigationError, match=r"Nav2 aborted the goal \(5.00, 5.00"):
        drive(robot.navigate_to(Pose2D(5.0, 5.0, 0.0)))


def test_closing_navigation_cancels_the_goal(robot, standin):
    """The executive closing the motion mid-way cancels the Nav2 goal; the base stops short."""
    motion = robot.navigate_to(Pose2D(3.0, 0.0, 0.0))
    for _ in range(10):
        next(motion)
        wait_for(lambda: False, 0.02)
    motion.close()
    assert wait_for(lambda: standin.ops("cancel_action_goal"))
    stopped = standin.model.base.copy()
    wait_for(lambda: False, 0.2)
    assert 0.0 < stopped[0] < 3.0 and np.allclose(standin.model.base, stopped, atol=1e-3)


def test_move_tool_servos_to_a_free_target_and_stops(robot, standin):
    """A straight Cartesian move reaches the target; the last command is a zero twist."""
    target = np.array([0.55, -0.05, 0.75])
    result = drive(robot.move_tool(target, speed=0.2))
    assert result.reached and not result.contact
    assert np.linalg.norm(robot.tool_position() - target) < 0.006
    assert _last_twist_is_zero(standin)
    assert max(np.linalg.norm([t["x"], t["y"], t["z"]]) for t in _twists(standin)) <= 0.15 + 1e-9


def test_move_tool_stops_on_contact_with_the_wall(robot, standin):
    """Pushing through the wall stops at contact (from the wrench topic), at the wall."""
    drive(robot.move_tool(np.array([0.60, 0.0, 0.8])))
    result = drive(robot.move_tool(np.array([0.85, 0.0, 0.8]), stop_on_contact=True))
    assert result.contact and not result.reached and result.reason == "stopped at contact"
    assert robot.tool_position()[0] == pytest.approx(0.70, abs=0.005)
    assert robot.fingertip_contact()


def test_the_force_limit_stops_a_motion_without_stop_on_contact(robot, standin):
    """Without stop_on_contact a push into the wall still ends at the force limit."""
    drive(robot.move_tool(np.array([0.65, 0.0, 0.8])))
    result = drive(robot.move_tool(np.array([0.85, 0.0, 0.8])))
    assert result.contact and "force limit" in result.reason
    assert standin.model.force()[0] < -25.0


def test_closing_a_tool_motion_publishes_a_zero_twist(robot, standin):
    """Closing the generator (the executive's stop) leaves the arm commanded to zero."""
    motion = robot.move_tool(np.array([0.6, 0.2, 0.9]), speed=0.1)
    for _ in range(5):
        next(motion)
    motion.close()
    assert _last_twist_is_zero(standin)
    here = robot.tool_position()
    wait_for(lambda: False, 0.3)
    assert np.linalg.norm(robot.tool_position() - here) < 0.01


def test_a_target_outside_the_workspace_is_refused_before_any_command(robot, standin):
    """Refusal takes no tick and sends no twist."""
    wait_for(lambda: False, 0.1)
    before = len(_twists(standin))
    motion = robot.move_tool(np.array([0.3, 0.0, 2.5]))
    with pytest.raises(StopIteration) as done:
        next(motion)
    assert not done.value.value.reached and "outside the arm's workspace" in done.value.value.reason
    wait_for(lambda: False, 0.2)
    assert len(_twists(standin)) == before and not robot.reachable([0.3, 0.0, 2.5])


def test_capture_is_a_registered_frame_of_the_wall(robot, standin):
    """RGB + depth + CameraInfo + TF: the cloud lies on the wall plane x = 0.70 in the base
    frame, the image is the camera's, and pixels without a depth return are NaN."""
    frame = robot.capture()
    rgb, _ = standin.model.images()
    assert np.array_equal(frame.rgb, rgb) and np.isnan(frame.depth[:4, :4]).all()
    assert frame.K[0, 0] == 64.0
    cloud = RegisteredCloud.from_frame(frame)
    assert len(cloud) == 64 * 48 - 16
    assert np.allclose(cloud.points[:, 0], 0.70, atol=1e-5)
    centre = cloud.points[cloud.nearest(np.array([0.70, 0.0, 1.20]))]
    assert np.allclose(centre, [0.70, 0.0, 1.20], atol=0.02)


def test_capture_refuses_an_image_size_the_store_does_not_expect(standin):
    """A session at 320x240 cannot use a 64x48 camera: one clear RobotError."""
    from executive.robots import robot_settings
    from homeskills_rosbridge.plugin import RosbridgeRobotPlugin
    config = robot_settings(RosbridgeRobotPlugin, {"port": standin.port})
    handle = RosbridgeRobotPlugin().open(None, seed=0, image_size=(320, 240), config=config)
    try:
        assert wait_for(lambda: handle.robot.bridge.latest("/camera/color/image_raw"))
        with pytest.raises(RobotError, match="gives 64x48 images; this session expects 320x240"):
            handle.robot.capture()
    finally:
        handle.close()


def test_gripper_closes_and_opens_through_its_action(robot, standin):
    """GripperCommand: closed reads ≈ 0 m, open ≈ 0.08 m (joint 0.04 × scale 2)."""
    assert drive(robot.set_gripper(True)).reached
    # the joint state topic may trail the action's result by one message
    assert wait_for(lambda: abs(robot.gripper_opening()) < 1e-3)
    assert drive(robot.set_gripper(False)).reached
    assert wait_for(lambda: abs(robot.gripper_opening() - 0.08) < 1e-3)
    goals = [g for g in standin.ops("send_action_goal") if "gripper" in g["action"]]
    assert [g["args"]["command"]["position"] for g in goals] == [0.0, 0.04]


def test_stop_zeroes_the_arm_and_opens_the_gripper(robot, standin):
    """stop() takes no ticks: a zero twist and an open-gripper goal go out at once."""
    drive(robot.set_gripper(True))
    robot.stop()
    assert wait_for(lambda: standin.model.finger > 0.039)
    assert _last_twist_is_zero(standin)


def test_a_silent_state_publisher_stops_the_motion_with_a_reason(robot, standin):
    """TF stops arriving mid-motion: after stale_after_s (0.5 s) of waiting for a fresh one
    the motion raises RobotError naming the transform, and the arm is commanded to zero."""
    motion = robot.move_tool(np.array([0.6, 0.2, 0.9]), speed=0.05)
    next(motion)
    standin.muted.add("/tf")
    with pytest.raises(RobotError, match=r"TF base_link → tool_link is \d\.\d\d s old \(limit 0.5 s\)"):
        drive(motion)
    assert _last_twist_is_zero(standin)


def test_a_dead_camera_is_named(robot, standin):
    """No fresh image for longer than the limit: capture says which topic went quiet."""
    standin.muted.add("/camera/color/image_raw")
    wait_for(lambda: False, 0.6)
    with pytest.raises(RobotError, match=r"latest message on /camera/color/image_raw is "
                                         r"\d\.\d s old"):
        robot.capture()
