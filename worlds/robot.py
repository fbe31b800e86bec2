"""``SimRobot``: the simulated mobile manipulator behind the ``skills.Robot`` protocol.

The base and the head camera are implemented here; the arm half (tool motions, gripper,
contact and acceleration sensing) is delegated to :class:`worlds.arm.Arm`. Every motion is a
generator that steps the physics one control tick per ``yield``. The robot knows only its
belief (:meth:`estimated_pose`); the truth stays in the world.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from perception.frame import Frame
from skills.robot import Motion, MotionResult, Pose2D
from worlds.camera import pan_tilt_towards
from worlds.engine import STEPS_PER_TICK, TICK_DT
from worlds.navigation import drive, plan_path, wrap_angle

if TYPE_CHECKING:  # pragma: no cover
    from worlds.sim import SimWorld

__all__ = ["SimRobot"]


class SimRobot:
    """The robot of a :class:`~worlds.sim.SimWorld`; implements ``skills.Robot``."""

    base_speed = 0.6        # m/s
    base_turn_rate = 1.5    # rad/s
    simulated_ticks = 15    # physics runs for this many ticks after leaving and before
                            # arriving; in between the world is at rest and only time passes

    def __init__(self, world: "SimWorld"):
        self._world = world
        self._arm = world.arm
        self._camera = world.camera
        self._estimate = world.true_pose()
        self._captures = 0

    # --- base -------------------------------------------------------------------------------
    def navigate_to(self, pose: Pose2D) -> Motion:
        """Drive to a map pose along a collision-free path; ends at the goal plus the
        navigation error. Raises ``NavigationError`` (at the first step) when the goal is inside
        an obstacle or unreachable."""
        w = self._world
        goal = Pose2D(float(pose.x), float(pose.y), wrap_angle(float(pose.theta)))
        start_true, start_belief = w.true_pose(), self._estimate
        path = plan_path(w.home.map, (start_true.x, start_true.y), (goal.x, goal.y))
        end = w.navigation_error.sample(goal, w.navigation_rng)
        self._arm.stop()
        length = float(sum(math.dist(a, b) for a, b in zip(path, path[1:])))
        poses = list(drive(start_true, path, end, dt=TICK_DT, speed=self.base_speed,
                           turn_rate=self.base_turn_rate))
        finished = False
        try:
            for k, here in enumerate(poses, start=1):
                w._set_true_pose(here)
                if k <= self.simulated_ticks or k > len(poses) - self.simulated_ticks:
                    self._arm.on_base_moved()
                    w.step(STEPS_PER_TICK)
                else:     # devices are at rest and the tool stowed: only time passes
                    w.advance_clock(STEPS_PER_TICK)
                if k < len(poses):
                    f = k / len(poses)
                    self._estimate = Pose2D(start_belief.x + f * (goal.x - start_belief.x),
                                            start_belief.y + f * (goal.y - start_belief.y),
                                            wrap_angle(start_belief.theta + f * wrap_angle(
                                                goal.theta - start_belief.theta)))
                    yield
            finished = True
        finally:
            if finished:
                self._estimate = goal
        return MotionResult(True, travelled=length, reason="arrived")

    def estimated_pose(self) -> Pose2D:
        """The robot's belief of its map pose (the goal of its last navigation)."""
        return self._estimate

    # --- head camera ------------------------------------------------------------------------
    def look_at(self, point_base: np.ndarray) -> Motion:
        """Pan and tilt the head until the optical axis points at ``point_base``."""
        point = np.asarray(point_base, float).reshape(3)
        cam = self._camera
        want_pan, want_tilt = pan_tilt_towards(cam.spec, point)
        pan, tilt = cam.clamp(want_pan, want_tilt)
        clamped = abs(pan - want_pan) > 1e-9 or abs(tilt - want_tilt) > 1e-9
        max_step = cam.spec.slew_rate * TICK_DT
        while True:
            dp, dt = pan - cam.pan, tilt - cam.tilt
            if abs(dp) < 1e-9 and abs(dt) < 1e-9:
                break
            scale = min(1.0, max_step / max(abs(dp), abs(dt)))
            cam.pan += dp * scale
            cam.tilt += dt * scale
            self._world.step(STEPS_PER_TICK)
            yield
        if clamped:
            return MotionResult(False, reason="the point is beyond the head's pan/tilt limits")
        return MotionResult(True, reason="looking at the point")

    def capture(self) -> Frame:
        """One registered RGB-D frame in the base frame (takes no ticks)."""
        self._captures += 1
        return self._world._render(frame_id=f"s{self._world.seed}-c{self._captures}")

    def head_angles(self) -> tuple[float, float]:
        """(pan, tilt) in radians; tilt > 0 looks down."""
        return self._camera.pan, self._camera.tilt

    # --- arm: delegated ---------------------------------------------------------------------
    def reachable(self, point_base: np.ndarray) -> bool:
        return self._arm.reachable(point_base)

    def move_tool(self, target: np.ndarray, *, speed: float = 0.1,
                  stop_on_contact: bool = False) -> Motion:
        return self._arm.move_tool(target, speed=speed, stop_on_contact=stop_on_contact)

    def move_tool_home(self) -> Motion:
        return self._arm.move_tool_home()

    def set_gripper(self, closed: bool) -> Motion:
        return self._arm.set_gripper(closed)

    def stop(self) -> None:
        self._arm.stop()

    def tool_position(self) -> np.ndarray:
        return self._arm.tool_position()

    def tool_boxes(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """Optional capability: the tool's parts as boxes (base frame), as the encoders say."""
        return self._arm.tool_boxes()

    def gripper_opening(self) -> float:
        return self._arm.gripper_opening()

    def fingertip_contact(self) -> bool:
        return self._arm.fingertip_contact()

    def tool_acceleration(self) -> float:
        return self._arm.tool_acceleration()

    def time(self) -> float:
        """Robot time in seconds."""
        return self._world.time

    def _reset_belief(self, pose: Pose2D) -> None:
        self._estimate = pose
