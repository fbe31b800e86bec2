"""``RosbridgeRobot``: the ``skills.Robot`` protocol on a ROS robot, through rosbridge.

Every motion is a generator that polls the bridge once per control tick (the executive keeps
the tick period) and, however it ends — reached, contact, timeout, an error, or closed early by
the executive — leaves the robot stopped: a zero twist for the arm, a cancelled goal for Nav2,
the head and the gripper. What it reads: TF (``map → base``, ``base → tool``, ``base →
camera``), the wrench topic (contact), joint states (gripper opening), the camera topics.
"""
from __future__ import annotations

import math
import time
from collections import deque
from typing import Any, Mapping

import numpy as np

from perception.frame import Frame
from skills.errors import NavigationError, RobotError
from skills.robot import Motion, MotionResult, Pose2D

from homeskills_rosbridge.bridge import Bridge, Goal
from homeskills_rosbridge.messages import (MessageError, camera_matrix, image_to_depth,
                                           image_to_rgb, pose_stamped, stamp_seconds,
                                           twist_stamped, yaw_of)
from homeskills_rosbridge.tf import TFBuffer, TFLookupError

__all__ = ["RosbridgeRobot"]

TYPES = {
    "tf": "tf2_msgs/msg/TFMessage",
    "image": "sensor_msgs/msg/Image",
    "camera_info": "sensor_msgs/msg/CameraInfo",
    "wrench": "geometry_msgs/msg/WrenchStamped",
    "joints": "sensor_msgs/msg/JointState",
    "twist": "geometry_msgs/msg/TwistStamped",
    "navigate": "nav2_msgs/action/NavigateToPose",
    "gripper": "control_msgs/action/GripperCommand",
    "point_head": "control_msgs/action/PointHead",
}


class RosbridgeRobot:
    """A ROS robot behind ``skills.Robot``. ``config`` holds the plugin's settings
    (:mod:`homeskills_rosbridge.plugin`); ``image_size`` is what the store expects."""

    def __init__(self, bridge: Bridge, config: Mapping[str, Any], image_size: tuple[int, int]):
        self.bridge, self.cfg = bridge, dict(config)
        self.image_size = tuple(image_size)
        self.period = 1.0 / float(self.cfg["rate_hz"])
        self.tf = TFBuffer()
        self._tare = np.zeros(3)
        self._tool_samples: deque[tuple[float, np.ndarray]] = deque(maxlen=3)
        self._captures = 0
        self._gripper_goal: Goal | None = None
        bridge.subscribe("/tf", TYPES["tf"], self.tf.on_message)
        bridge.subscribe("/tf_static", TYPES["tf"], lambda m: self.tf.on_message(m, static=True))
        for key, kind in (("rgb_topic", "image"), ("depth_topic", "image"),
                          ("camera_info_topic", "camera_info"), ("wrench_topic", "wrench"),
                          ("joint_states_topic", "joints")):
            if self.cfg[key]:
                bridge.subscribe(self.cfg[key], TYPES[kind])

    def wait_ready(self, timeout: float) -> None:
        """Block until TF knows where the base and the tool are and the camera has sent an
        image, a depth image and its intrinsics; RobotError naming what is missing after
        ``timeout`` seconds."""
        deadline = time.time() + timeout
        while True:
            missing = []
            for target, source in ((self.cfg["map_frame"], self.cfg["base_frame"]),
                                   (self.cfg["base_frame"], self.cfg["tool_frame"])):
                try:
                    self.tf.lookup(target, source)
                except TFLookupError:
                    missing.append(f"TF {target} → {source}")
            missing += [f"a message on {self.cfg[key]}" for key in
                        ("rgb_topic", "depth_topic", "camera_info_topic")
                        if self.bridge.latest(self.cfg[key]) is None]
            if not missing:
                return
            if time.time() > deadline:
                known = ", ".join(self.tf.frames()) or "none"
                raise RobotError(f"{self.bridge.url}: no {', '.join(missing)} after "
                                 f"{timeout:g} s (TF frames seen: {known}); check the frame "
                                 f"and topic names in the robot settings")
            time.sleep(0.02)

    # --- time and state ---------------------------------------------------------------------
    def time(self) -> float:
        """Robot time: the wall clock (ROS time on a robot that does not use sim time)."""
        return time.time()

    def _lookup(self, target: str, source: str) -> np.ndarray:
        """The latest TF ``target ← source``. When it is older than ``stale_after_s`` (the
        executive may just have held this process busy, leaving messages unread), wait up to
        that long again for a fresh one before calling it an error."""
        limit = self.cfg["stale_after_s"]
        waited = 0.0
        while True:
            try:
                T, age = self.tf.lookup(target, source)
            except TFLookupError as exc:
                raise RobotError(f"TF: {exc}") from None
            if age <= limit:
                return T
            if waited >= limit:
                raise RobotError(f"TF {target} → {source} is {age:.2f} s old (limit {limit:g} s):"
                                 f" is the robot's state publisher running?")
            time.sleep(0.005)
            waited += 0.005

    def estimated_pose(self) -> Pose2D:
        """The base's pose in the map frame, from TF (the robot's localisation)."""
        T = self._lookup(self.cfg["map_frame"], self.cfg["base_frame"])
        return Pose2D(float(T[0, 3]), float(T[1, 3]), yaw_of(T[:3, :3]))

    def tool_position(self) -> np.ndarray:
        """The tool tip in the base frame (TF ``base → tool``)."""
        p = self._lookup(self.cfg["base_frame"], self.cfg["tool_frame"])[:3, 3].copy()
        if not self._tool_samples or self._tool_samples[-1][0] != time.time():
            self._tool_samples.append((time.time(), p))
        return p

    def _force(self) -> np.ndarray:
        latest = self.bridge.latest(self.cfg["wrench_topic"]) if self.cfg["wrench_topic"] else None
        if latest is None:
            return np.zeros(3)
        f = latest[0]["wrench"]["force"]
        return np.array([float(f["x"]), float(f["y"]), float(f["z"])])

    def fingertip_contact(self) -> bool:
        """The wrench sensor feels more than ``contact_force`` newtons beyond its tare (taken
        when the last tool motion started)."""
        return bool(np.linalg.norm(self._force() - self._tare) > self.cfg["contact_force"])

    def tool_acceleration(self) -> float:
        """|acceleration| of the tool from its last three TF positions (m/s²)."""
        if len(self._tool_samples) < 3:
            return 0.0
        (t0, p0), (t1, p1), (t2, p2) = self._tool_samples
        if min(t1 - t0, t2 - t1) <= 1e-6:
            return 0.0
        v1, v2 = (p1 - p0) / (t1 - t0), (p2 - p1) / (t2 - t1)
        return float(np.linalg.norm(v2 - v1) / (0.5 * (t2 - t0)))

    def gripper_opening(self) -> float:
        """Gap between the fingers (m): the gripper joint's position × ``gripper_scale``."""
        name = self.cfg["gripper_joint"]
        latest = self.bridge.latest(self.cfg["joint_states_topic"]) if name else None
        if latest is not None and name in latest[0].get("name", []):
            i = latest[0]["name"].index(name)
            return float(latest[0]["position"][i]) * self.cfg["gripper_scale"]
        goal = self._gripper_goal
        if goal is not None and "position" in (goal.result or goal.feedback):
            return float((goal.result or goal.feedback)["position"]) * self.cfg["gripper_scale"]
        raise RobotError(f"no gripper position: joint '{name}' is not on "
                         f"{self.cfg['joint_states_topic']} and no gripper result arrived")

    # --- base -------------------------------------------------------------------------------
    def navigate_to(self, pose: Pose2D) -> Motion:
        """Nav2 ``NavigateToPose`` to a map pose; NavigationError when Nav2 aborts, rejects or
        takes longer than ``nav_timeout_s``. Closing the motion cancels the goal."""
        self._publish_twist((0.0, 0.0, 0.0))              # the arm holds while the base drives
        goal = self.bridge.send_goal(
            self.cfg["nav_action"], TYPES["navigate"],
            {"pose": pose_stamped(pose.x, pose.y, pose.theta, self.cfg["map_frame"], time.time()),
             "behavior_tree": ""})
        where = f"({pose.x:.2f}, {pose.y:.2f}, {math.degrees(pose.theta):.0f}°)"
        start, last, travelled = time.time(), None, 0.0
        try:
            while not goal.done:
                if time.time() - start > self.cfg["nav_timeout_s"]:
                    raise NavigationError(f"Nav2 did not reach {where} within "
                                          f"{self.cfg['nav_timeout_s']:g} s")
                here = self._base_xy()
                if here is not None and last is not None:
                    travelled += float(np.linalg.norm(here - last))
                last = here if here is not None else last
                yield
        finally:
            goal.cancel()                                  # no-op once it is done
        if not goal.succeeded:
            reason = f": {goal.error}" if goal.error else ""
            raise NavigationError(f"Nav2 {goal.status_name} the goal {where}{reason}")
        return MotionResult(True, travelled=travelled, reason="arrived")

    def _base_xy(self) -> np.ndarray | None:
        try:
            return self._lookup(self.cfg["map_frame"], self.cfg["base_frame"])[:2, 3]
        except RobotError:
            return None

    # --- head camera ------------------------------------------------------------------------
    def look_at(self, point_base: np.ndarray) -> Motion:
        """Point the head through the ``PointHead`` action; with no head action set (a fixed
        camera) there is nothing to move."""
        if not self.cfg["head_action"]:
            return MotionResult(True, reason="fixed camera: nothing to point")
        x, y, z = (float(v) for v in np.asarray(point_base, float).reshape(3))
        goal = self.bridge.send_goal(self.cfg["head_action"], TYPES["point_head"], {
            "target": {"header": {"frame_id": self.cfg["base_frame"]},
                       "point": {"x": x, "y": y, "z": z}},
            "pointing_axis": {"x": 0.0, "y": 0.0, "z": 1.0},
            "pointing_frame": self.cfg["camera_frame"], "max_velocity": 1.0})
        yield from self._await(goal, "the head", self.cfg["head_timeout_s"])
        if not goal.succeeded:
            return MotionResult(False, reason=f"the head action {goal.status_name} the goal"
                                              f"{': ' + goal.error if goal.error else ''}")
        return MotionResult(True, reason="looking at the point")

    def capture(self) -> Frame:
        """The latest RGB, depth and CameraInfo, with TF ``base → camera``, as one Frame."""
        msgs = {key: self._fresh(self.cfg[key], stale=key != "camera_info_topic")
                for key in ("rgb_topic", "depth_topic", "camera_info_topic")}
        try:
            rgb = image_to_rgb(msgs["rgb_topic"])
            depth = image_to_depth(msgs["depth_topic"])
            K = camera_matrix(msgs["camera_info_topic"])
        except (MessageError, KeyError) as exc:
            raise RobotError(f"camera message unreadable: {exc}") from None
        h, w = rgb.shape[:2]
        if depth.shape != (h, w):
            raise RobotError(f"depth {depth.shape[1]}x{depth.shape[0]} is not registered to the "
                             f"colour image {w}x{h}: use the depth topic aligned to the colour "
                             f"camera")
        if (w, h) != self.image_size:
            raise RobotError(f"the camera gives {w}x{h} images; this session expects "
                             f"{self.image_size[0]}x{self.image_size[1]} (--image-size)")
        header = msgs["rgb_topic"].get("header", {})
        camera = self.cfg["camera_frame"] or header.get("frame_id", "")
        T = self._lookup(self.cfg["base_frame"], camera)
        self._captures += 1
        stamp = stamp_seconds(header)
        return Frame(rgb, depth, K, T, stamp=stamp, frame_id=f"ros-{stamp:.3f}-c{self._captures}")

    def _fresh(self, topic: str, *, stale: bool = True) -> dict:
        """The latest message of ``topic``; one older than ``stale_after_s`` is waited on for
        as long again, then an error (``stale=False``: any age will do, e.g. CameraInfo)."""
        limit, waited = self.cfg["stale_after_s"], 0.0
        while True:
            latest = self.bridge.latest(topic)
            if latest is None:
                raise RobotError(f"no message on {topic} yet: is the camera driver running?")
            age = time.time() - latest[1]
            if not stale or age <= limit:
                return latest[0]
            if waited >= limit:
                raise RobotError(f"the latest message on {topic} is {age:.1f} s old (limit "
                                 f"{limit:g} s)")
            time.sleep(0.005)
            waited += 0.005

    # --- arm and tool -----------------------------------------------------------------------
    def reachable(self, point_base: np.ndarray) -> bool:
        """Inside the configured workspace box and within ``max_reach`` of the shoulder."""
        p = np.asarray(point_base, float).reshape(3)
        lo, hi = np.asarray(self.cfg["workspace_min"]), np.asarray(self.cfg["workspace_max"])
        return bool(np.all(np.isfinite(p)) and np.all(p >= lo) and np.all(p <= hi) and
                    np.linalg.norm(p - np.asarray(self.cfg["shoulder"])) <= self.cfg["max_reach"])

    def move_tool(self, target: np.ndarray, *, speed: float = 0.1,
                  stop_on_contact: bool = False) -> Motion:
        """Servo the tool tip in a straight line to ``target`` (base frame): one Cartesian
        velocity command per tick, capped at ``max_tool_speed``; stops at contact (with
        ``stop_on_contact``), above ``max_force`` always, and with a zero twist however it ends.
        A target outside the workspace is refused before any command."""
        target = np.asarray(target, float).reshape(3)
        if not self.reachable(target):
            return MotionResult(False, reason=f"target {np.round(target, 3).tolist()} (base) "
                                              f"is outside the arm's workspace")
        speed = min(float(speed), self.cfg["max_tool_speed"])
        start = last = self.tool_position()
        self._tare = self._force()
        distance = float(np.linalg.norm(target - start))
        ticks = int(math.ceil(distance / max(speed, 1e-3) / self.period * 2)) + \
            int(self.cfg["rate_hz"] * 2)
        travelled = 0.0
        try:
            for _ in range(ticks):
                here = self.tool_position()
                travelled += float(np.linalg.norm(here - last))
                last = here
                force = float(np.linalg.norm(self._force() - self._tare))
                if force > self.cfg["max_force"]:
                    return MotionResult(False, contact=True, travelled=travelled,
                                        reason=f"stopped: {force:.0f} N exceeds the force limit")
                if stop_on_contact and force > self.cfg["contact_force"]:
                    return MotionResult(False, contact=True, travelled=travelled,
                                        reason="stopped at contact")
                error = target - here
                gap = float(np.linalg.norm(error))
                if gap <= self.cfg["tolerance"]:
                    return MotionResult(True, travelled=travelled, reason="reached")
                self._publish_twist(error / gap * min(speed, gap / self.period))
                yield
            return MotionResult(False, travelled=travelled,
                                reason=f"blocked {np.linalg.norm(target - last) * 100:.1f} cm "
                                       f"short of the target")
        finally:
            self._publish_twist((0.0, 0.0, 0.0))

    def move_tool_home(self) -> Motion:
        """Move the tool to ``tool_home`` (base frame), clear of the camera."""
        return (yield from self.move_tool(np.asarray(self.cfg["tool_home"], float),
                                          speed=self.cfg["max_tool_speed"]))

    def set_gripper(self, closed: bool) -> Motion:
        """``GripperCommand`` to the closed or open position; a stalled close (holding
        something) counts as done. Closing the motion cancels the goal."""
        position = self.cfg["gripper_closed"] if closed else self.cfg["gripper_open"]
        goal = self._gripper_goal = self.bridge.send_goal(
            self.cfg["gripper_action"], TYPES["gripper"],
            {"command": {"position": position, "max_effort": self.cfg["gripper_effort"]}})
        yield from self._await(goal, "the gripper", self.cfg["gripper_timeout_s"])
        if goal.succeeded or goal.result.get("stalled"):
            return MotionResult(True, reason="closed" if closed else "opened")
        raise RobotError(f"the gripper action {goal.status_name} the goal"
                         f"{': ' + goal.error if goal.error else ''}")

    def stop(self) -> None:
        """Zero twist (the arm holds where it is) and open the gripper; takes no ticks."""
        self._publish_twist((0.0, 0.0, 0.0))
        self._gripper_goal = self.bridge.send_goal(
            self.cfg["gripper_action"], TYPES["gripper"],
            {"command": {"position": self.cfg["gripper_open"],
                         "max_effort": self.cfg["gripper_effort"]}})

    # --- helpers ----------------------------------------------------------------------------
    def _publish_twist(self, linear) -> None:
        self.bridge.publish(self.cfg["servo_topic"], TYPES["twist"],
                            twist_stamped(linear, self.cfg["base_frame"], time.time()))

    def _await(self, goal: Goal, what: str, timeout: float):
        """Poll ``goal`` once per tick until it is done; RobotError after ``timeout``; the goal
        is cancelled however this ends early."""
        start = time.time()
        try:
            while not goal.done:
                if time.time() - start > timeout:
                    raise RobotError(f"{what} did not finish within {timeout:g} s")
                yield
        finally:
            goal.cancel()
