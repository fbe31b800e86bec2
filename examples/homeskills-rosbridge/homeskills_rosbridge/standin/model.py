"""Just enough of a robot for the adapter's tests: a planar base with a Nav2-like goal, a
Cartesian-servoed tool in front of a compliant wall with a wrist force sensor, a gripper, a
head that points, and an RGB-D camera looking at the wall. No ROS, no network: the server
(:mod:`homeskills_rosbridge.standin.server`) turns it into rosbridge messages.

The wall is a plane ``x = wall_x`` in the *base* frame (it moves with the base): the tool cannot
pass it, and the further the servo commands push past it, the larger the reaction force. With
``switch=(y, z)`` a rocker of 4 × 6 cm sits on the wall there: pressing its upper half 5 mm
into the wall turns the room light on (the image gets brighter), its lower half turns it off.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["StandInRobot", "ActionGoal", "CAMERA_IN_BASE"]

CAMERA_IN_BASE = np.array([0.10, 0.0, 1.20])
R_BASE_OPTICAL = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
"""Optical axes (x right, y down, z forward) in the base frame (x forward, y left, z up)."""


@dataclass
class ActionGoal:
    """One goal the stand-in's action servers are working on."""

    goal_id: str
    action: str
    args: dict
    started: float
    status: int = 2                     # EXECUTING; 4 succeeded, 5 canceled, 6 aborted
    result: dict = field(default_factory=dict)
    feedback: dict | None = None
    client: Any = None                  # who sent it (the server's business)


class StandInRobot:
    """The simulated robot state; :meth:`step` advances it by ``dt`` seconds."""

    def __init__(self, *, wall_x: float = 0.80, stiffness: float = 800.0,
                 image_size: tuple[int, int] = (64, 48), blocked=((5.0, 5.0, 0.5),),
                 base_speed: float = 1.0, nav_action: str = "/navigate_to_pose",
                 gripper_action: str = "/gripper_controller/gripper_cmd",
                 head_action: str = "/head_controller/point_head",
                 switch: tuple[float, float] | None = None):
        self.wall_x, self.stiffness = wall_x, stiffness
        self.image_size = tuple(image_size)
        self.blocked = [tuple(b) for b in blocked]        # (x, y, radius) in the map frame
        self.base_speed = base_speed
        self.actions = {"nav": nav_action, "gripper": gripper_action, "head": head_action}
        self.base = np.array([0.0, 0.0, 0.0])             # x, y, θ in the map
        self.tool = np.array([0.35, -0.25, 0.60])         # tool tip in the base frame
        self._pushed = self.tool.copy()                   # where the servo commands would be
        self.twist = np.zeros(3)
        self.twist_time = -1.0
        self.finger = 0.04                                # gripper joint position
        self.goals: dict[str, ActionGoal] = {}
        self.switch = None if switch is None else (float(switch[0]), float(switch[1]))
        self.light_on = switch is None                    # no switch: the light is just on

    # --- commands ---------------------------------------------------------------------------
    def command_twist(self, msg: dict, now: float) -> None:
        lin = msg["twist"]["linear"]
        self.twist = np.clip([lin["x"], lin["y"], lin["z"]], -0.5, 0.5)
        self.twist_time = now

    def start_goal(self, goal_id: str, action: str, args: dict, now: float) -> ActionGoal:
        goal = ActionGoal(goal_id, action, args, now)
        for other in self.goals.values():       # one goal per action server: a new one preempts
            if other.action == action and other.status == 2:
                other.status = 6
        self.goals[goal_id] = goal
        if action == self.actions["nav"]:
            x, y = (float(args["pose"]["pose"]["position"][k]) for k in ("x", "y"))
            if any(math.hypot(x - bx, y - by) < r for bx, by, r in self.blocked):
                goal.status = 6
        elif action not in self.actions.values():
            goal.status = 6
        return goal

    def cancel(self, goal_id: str) -> ActionGoal | None:
        goal = self.goals.get(goal_id)
        if goal is not None and goal.status == 2:
            goal.status = 5
        return goal

    # --- physics ----------------------------------------------------------------------------
    def step(self, dt: float, now: float) -> None:
        if now - self.twist_time > 0.1:                   # servo watchdog: no command, no motion
            self.twist = np.zeros(3)
        self._pushed = self._pushed + self.twist * dt
        self._pushed[0] = min(self._pushed[0], self.wall_x + 0.05)   # the arm's compliance
        self.tool = self._pushed.copy()
        self.tool[0] = min(self.tool[0], self.wall_x)
        if self.switch is not None and self._pushed[0] - self.wall_x > 0.005:
            dy, dz = self.tool[1] - self.switch[0], self.tool[2] - self.switch[1]
            if abs(dy) < 0.02 and 0.005 < abs(dz) < 0.03:
                self.light_on = dz > 0
        for goal in self.goals.values():
            if goal.status == 2:
                self._advance(goal, dt, now)

    def _advance(self, goal: ActionGoal, dt: float, now: float) -> None:
        if goal.action == self.actions["nav"]:
            p = goal.args["pose"]["pose"]
            q = p["orientation"]
            want = np.array([p["position"]["x"], p["position"]["y"],
                             2 * math.atan2(q["z"], q["w"])])
            delta = want[:2] - self.base[:2]
            dist = float(np.linalg.norm(delta))
            if dist > 1e-3:
                self.base[:2] += delta * min(1.0, self.base_speed * dt / dist)
            else:
                turn = math.atan2(math.sin(want[2] - self.base[2]), math.cos(want[2] - self.base[2]))
                self.base[2] += float(np.clip(turn, -2.0 * dt, 2.0 * dt))
                if abs(turn) < 1e-3:
                    goal.status, goal.result = 4, {"result": {}}
            goal.feedback = {"distance_remaining": dist}
        elif goal.action == self.actions["gripper"]:
            want = float(goal.args["command"]["position"])
            self.finger += float(np.clip(want - self.finger, -0.1 * dt, 0.1 * dt))
            if abs(want - self.finger) < 1e-4:
                goal.status = 4
                goal.result = {"position": self.finger, "effort": 0.0, "stalled": False,
                               "reached_goal": True}
        elif goal.action == self.actions["head"] and now - goal.started > 0.2:
            goal.status = 4

    # --- sensors ----------------------------------------------------------------------------
    def force(self) -> np.ndarray:
        """The wall's reaction on the tool (base frame, newtons)."""
        push = self._pushed[0] - self.wall_x
        return np.array([-self.stiffness * push if push > 0 else 0.0, 0.0, 0.0])

    def camera_matrix(self) -> np.ndarray:
        w, h = self.image_size
        return np.array([[float(w), 0.0, (w - 1) / 2], [0.0, float(w), (h - 1) / 2],
                         [0.0, 0.0, 1.0]])

    def images(self) -> tuple[np.ndarray, np.ndarray]:
        """(RGB uint8, depth float32 metres): the wall seen straight on, a dark plate in the
        middle, and a 4×4 patch without depth returns in the top-left corner."""
        w, h = self.image_size
        u, v = np.meshgrid(np.arange(w), np.arange(h))
        rgb = np.stack([80 + 100 * u / w, 80 + 100 * v / h, np.full_like(u, 150.0)], axis=-1)
        plate = (abs(u - w / 2) < w / 8) & (abs(v - h / 2) < h / 6)
        rgb[plate] = (40, 40, 40)
        rgb = np.clip(rgb * (1.0 if self.light_on else 0.6), 0, 255).astype(np.uint8)
        depth = np.full((h, w), self.wall_x - CAMERA_IN_BASE[0], dtype=np.float32)
        depth[:4, :4] = np.nan
        return rgb, depth
