"""The ``rosbridge`` robot plugin: its settings (``--robot-config FILE``) and how it connects."""
from __future__ import annotations

import math
from typing import Any, Mapping

from executive.robots import RobotHandle, RobotPlugin
from skills.params import Param

__all__ = ["RosbridgeRobotPlugin", "SETTINGS"]

_VECTOR_SETTINGS = ("workspace_min", "workspace_max", "shoulder", "tool_home")

SETTINGS = (
    # connection and timing
    Param("host", str, "localhost", "rosbridge server host"),
    Param("port", int, 9090, "rosbridge server port", low=1, high=65535),
    Param("connect_timeout_s", float, 5.0, "give up connecting after this long", low=0.1),
    Param("rate_hz", float, 30.0, "control ticks per second (the executive keeps this rate)",
          low=1.0, high=500.0),
    Param("stale_after_s", float, 0.5, "a TF or image older than this is an error", low=0.01),
    # frames
    Param("map_frame", str, "map", "the map frame (Nav2's global frame)"),
    Param("base_frame", str, "base_link", "the robot base frame (x forward, z up)"),
    Param("tool_frame", str, "tool_link", "the frame at the tool tip / fingertip"),
    Param("camera_frame", str, "", "the camera's optical frame (default: the image's "
          "header.frame_id)"),
    # base
    Param("nav_action", str, "/navigate_to_pose", "Nav2 NavigateToPose action"),
    Param("nav_timeout_s", float, 120.0, "a navigation goal taking longer is cancelled",
          low=1.0),
    # camera and head
    Param("rgb_topic", str, "/camera/color/image_raw", "colour image (rgb8/bgr8)"),
    Param("depth_topic", str, "/camera/aligned_depth_to_color/image_raw",
          "depth registered to the colour image (32FC1 m or 16UC1 mm)"),
    Param("camera_info_topic", str, "/camera/color/camera_info", "colour camera intrinsics"),
    Param("head_action", str, "", "control_msgs PointHead action ('' = a fixed camera)"),
    Param("head_timeout_s", float, 10.0, "a head goal taking longer is an error", low=0.1),
    # arm
    Param("servo_topic", str, "/servo_node/delta_twist_cmds",
          "Cartesian velocity command topic (geometry_msgs/TwistStamped, base frame)"),
    Param("wrench_topic", str, "/wrist_wrench", "force-torque at the wrist "
          "(geometry_msgs/WrenchStamped)"),
    Param("contact_force", float, 4.0, "newtons beyond the tare that count as contact",
          low=0.1),
    Param("max_force", float, 25.0, "newtons beyond the tare that stop any motion", low=0.5),
    Param("max_tool_speed", float, 0.15, "m/s cap on every tool motion", low=0.005, high=1.0),
    Param("tolerance", float, 0.004, "m: a tool target closer than this is reached",
          low=0.0005, high=0.05),
    Param("workspace_min", list, [0.25, -0.45, 0.30], "lowest base-frame x, y, z the tool "
          "may be sent to"),
    Param("workspace_max", list, [0.95, 0.45, 1.50], "highest base-frame x, y, z"),
    Param("shoulder", list, [0.0, 0.0, 1.0], "base-frame point the reach is measured from"),
    Param("max_reach", float, 0.95, "m from the shoulder the tool may go", low=0.05),
    Param("tool_home", list, [0.35, -0.25, 0.60], "base-frame stowed tool position, clear of "
          "the camera"),
    # gripper
    Param("gripper_action", str, "/gripper_controller/gripper_cmd",
          "control_msgs GripperCommand action"),
    Param("gripper_open", float, 0.04, "GripperCommand position when open"),
    Param("gripper_closed", float, 0.0, "GripperCommand position when closed"),
    Param("gripper_effort", float, 30.0, "GripperCommand max_effort", low=0.0),
    Param("gripper_timeout_s", float, 5.0, "a gripper goal taking longer is an error", low=0.1),
    Param("joint_states_topic", str, "/joint_states", "joint states (gripper opening)"),
    Param("gripper_joint", str, "gripper_finger_joint", "joint whose position gives the "
          "opening ('' = from the gripper action's result)"),
    Param("gripper_scale", float, 2.0, "opening in metres per unit of that joint's position",
          low=0.0),
)


class RosbridgeRobotPlugin(RobotPlugin):
    """A ROS 1 or ROS 2 robot through rosbridge (roslibpy): Nav2, a servoed arm with a wrist
    force sensor, an RGB-D camera, a gripper action."""

    name = "rosbridge"
    summary = "a ROS robot through rosbridge (Nav2, Cartesian servo + wrench, RGB-D, gripper)"
    parameters = SETTINGS
    ground_truth = False

    @classmethod
    def check_settings(cls, settings: Mapping[str, Any]) -> dict[str, str]:
        problems = {}
        for key in _VECTOR_SETTINGS:
            v = settings[key]
            if len(v) != 3 or not all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                      and math.isfinite(x) for x in v):
                problems[key] = f"must be 3 numbers [x, y, z] in metres, got {v!r}"
        if not problems:
            lo, hi = settings["workspace_min"], settings["workspace_max"]
            if any(a >= b for a, b in zip(lo, hi)):
                problems["workspace_max"] = f"must be above workspace_min {lo} on every axis"
            elif not all(a <= h <= b for a, h, b in zip(lo, settings["tool_home"], hi)):
                problems["tool_home"] = "must lie inside the workspace box"
        if settings["contact_force"] >= settings["max_force"]:
            problems["contact_force"] = (f"must be below max_force "
                                         f"({settings['max_force']:g} N)")
        return problems

    def open(self, home, *, seed, image_size, config) -> RobotHandle:
        from homeskills_rosbridge.bridge import Bridge
        from homeskills_rosbridge.robot import RosbridgeRobot
        bridge = Bridge(config["host"], config["port"], timeout=config["connect_timeout_s"])
        try:
            robot = RosbridgeRobot(bridge, config, image_size)
            robot.wait_ready(config["connect_timeout_s"])
        except BaseException:
            bridge.close()
            raise

        def close() -> None:
            try:
                robot.stop()
            finally:
                bridge.close()
        return RobotHandle(robot, tick_period=robot.period, realtime=True, world=None,
                           close=close)
