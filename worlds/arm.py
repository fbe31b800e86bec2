"""The simulated arm: a small parallel gripper moved by a force-limited constraint.

The tool is a free body (palm + two fingers on prismatic joints) held by a fixed constraint whose
target the arm moves in straight lines, one control tick at a time. Closed, the fingers form the
2 cm wide finger used on switches; open, they straddle a handle. A grasp is a second constraint,
created only when the closing fingers really enclose something (both fingers touch the same link
between palm and fingertips).

The arm's kinematics are exact relative to the base: commands and readings are in the base frame
and go through the *true* base pose. Each motion adds a few millimetres of execution noise.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import pybullet as p

from skills.robot import Motion, MotionResult
from worlds.engine import STEPS_PER_TICK, TICK_DT

__all__ = ["ArmConfig", "Arm"]

PALM = -1
UPPER, LOWER = 0, 1   # finger links


@dataclass(frozen=True)
class ArmConfig:
    """Geometry, reach and forces of the arm (metres, newtons, kilograms)."""

    shoulder: tuple[float, float, float] = (0.0, -0.15, 0.95)   # base frame
    min_reach: float = 0.30
    max_reach: float = 0.90
    min_forward: float = 0.15          # targets must lie at least this far in front of the base
    home: tuple[float, float, float] = (0.05, -0.38, 0.45)      # stowed tool tip, base frame
    finger_length: float = 0.045
    finger_width: float = 0.020        # the closed gripper is a finger this wide
    finger_thickness: float = 0.008
    max_opening: float = 0.040
    palm_mass: float = 0.05
    finger_mass: float = 0.01
    arm_force: float = 10.0            # per constraint row, while not holding anything
    holding_force: float = 50.0        # per constraint row, while a grasp holds something
    grasp_force: float = 200.0
    grip_force: float = 20.0
    execution_noise: float = 0.002     # σ per axis of each motion's target error
    tolerance: float = 0.006           # a motion has reached its target within this distance
    settle_ticks: int = 6              # extra ticks a motion waits for the tool to catch up
    gripper_ticks: int = 30            # at most this many ticks to open or close


class Arm:
    """The arm half of ``skills.Robot`` on pybullet.

    ``step_fn(n)`` runs ``n`` physics steps (with every device's ``before_step``) and advances
    robot time; ``T_map_base_fn()`` returns the true map ← base transform.
    """

    def __init__(self, client: int, step_fn: Callable[[int], None],
                 T_map_base_fn: Callable[[], np.ndarray], rng: np.random.Generator,
                 config: ArmConfig | None = None):
        self.client = client
        self.config = cfg = config or ArmConfig()
        self._step = step_fn
        self._T_map_base = T_map_base_fn
        self._rng = rng
        self._ignored: set[int] = set()
        self._closed = False
        self._grasp: int | None = None
        self._grasped: tuple[int, int] | None = None
        self._tip_offset = np.array([cfg.finger_length, 0.0, 0.0])
        self.tool = self._build_tool()
        self._ignored.add(self.tool)
        home_map = self._to_map(np.asarray(cfg.home, float))
        self._constraint = p.createConstraint(
            self.tool, PALM, -1, -1, p.JOINT_FIXED, [0, 0, 0],
            parentFramePosition=self._tip_offset.tolist(), childFramePosition=home_map.tolist(),
            physicsClientId=client)
        self._velocity = np.zeros(3)
        self._acceleration = 0.0
        self._touched_in_tick = False
        self.on_base_moved()

    # --- construction -----------------------------------------------------------------------
    def _build_tool(self) -> int:
        cfg, c = self.config, self.client
        L, W, t, g = cfg.finger_length, cfg.finger_width, cfg.finger_thickness, cfg.max_opening
        palm_half = [0.01, W / 2 + 0.005, g / 2 + t + 0.004]
        finger_half = [L / 2, W / 2, t / 2]
        self._part_halves = (np.array(palm_half), np.array(finger_half))
        finger_col = p.createCollisionShape(p.GEOM_BOX, halfExtents=finger_half,
                                            physicsClientId=c)
        finger_vis = p.createVisualShape(p.GEOM_BOX, halfExtents=finger_half,
                                         rgbaColor=[0.25, 0.25, 0.28, 1], physicsClientId=c)
        body = p.createMultiBody(
            baseMass=cfg.palm_mass,
            baseCollisionShapeIndex=p.createCollisionShape(
                p.GEOM_BOX, halfExtents=palm_half, collisionFramePosition=[-palm_half[0], 0, 0],
                physicsClientId=c),
            baseVisualShapeIndex=p.createVisualShape(
                p.GEOM_BOX, halfExtents=palm_half, visualFramePosition=[-palm_half[0], 0, 0],
                rgbaColor=[0.35, 0.35, 0.4, 1], physicsClientId=c),
            basePosition=[0, 0, 5], baseOrientation=[0, 0, 0, 1],
            baseInertialFramePosition=[0, 0, 0],
            linkMasses=[cfg.finger_mass] * 2,
            linkCollisionShapeIndices=[finger_col] * 2, linkVisualShapeIndices=[finger_vis] * 2,
            linkPositions=[[L / 2, 0, g / 2 + t / 2], [L / 2, 0, -g / 2 - t / 2]],
            linkOrientations=[[0, 0, 0, 1]] * 2,
            linkInertialFramePositions=[[0, 0, 0]] * 2,
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * 2,
            linkParentIndices=[0, 0], linkJointTypes=[p.JOINT_PRISMATIC] * 2,
            linkJointAxis=[[0, 0, -1], [0, 0, 1]],     # positive = closing
            physicsClientId=c)
        closed = g / 2 - 0.0002
        for link in (PALM, UPPER, LOWER):
            p.changeDynamics(body, link, lateralFriction=0.5, linearDamping=0.0,
                             angularDamping=0.0, physicsClientId=c)
        for link in (UPPER, LOWER):
            p.changeDynamics(body, link, localInertiaDiagonal=[1e-5] * 3, physicsClientId=c)
            p.changeDynamics(body, link, jointLowerLimit=0.0, jointUpperLimit=closed,
                             jointLimitForce=1000.0, physicsClientId=c)
        self._finger_closed = closed
        return body

    def ignore_collisions_with(self, body: int) -> None:
        """Let the tool pass through ``body`` (the robot's own base and head)."""
        self._ignored.add(body)
        for tool_link in (PALM, UPPER, LOWER):
            for link in range(-1, p.getNumJoints(body, physicsClientId=self.client)):
                p.setCollisionFilterPair(self.tool, body, tool_link, link, 0,
                                         physicsClientId=self.client)

    # --- frames -----------------------------------------------------------------------------
    def _to_map(self, point_base: np.ndarray) -> np.ndarray:
        T = self._T_map_base()
        return T[:3, :3] @ point_base + T[:3, 3]

    def _to_base(self, point_map: np.ndarray) -> np.ndarray:
        T = self._T_map_base()
        return T[:3, :3].T @ (point_map - T[:3, 3])

    def _base_quat(self) -> list[float]:
        T = self._T_map_base()
        return list(p.getQuaternionFromEuler([0.0, 0.0, float(np.arctan2(T[1, 0], T[0, 0]))]))

    def _tip_map(self) -> np.ndarray:
        pos, quat = p.getBasePositionAndOrientation(self.tool, physicsClientId=self.client)
        R = np.array(p.getMatrixFromQuaternion(quat)).reshape(3, 3)
        return np.asarray(pos) + R @ self._tip_offset

    # --- commands ---------------------------------------------------------------------------
    def _command(self, point_base: np.ndarray) -> None:
        force = self.config.holding_force if self._grasp is not None else self.config.arm_force
        p.changeConstraint(self._constraint, jointChildPivot=self._to_map(point_base).tolist(),
                           jointChildFrameOrientation=self._base_quat(), maxForce=force,
                           physicsClientId=self.client)

    def _hold(self) -> None:
        self._command(self.tool_position())

    def _tick(self) -> None:
        before = self._tip_map()
        # Step by step, so that the pressure sensor feels contacts that flicker within a tick.
        touched = False
        for _ in range(STEPS_PER_TICK):
            self._step(1)
            touched = touched or self._touching()
        self._touched_in_tick = touched
        velocity = (self._tip_map() - before) / TICK_DT
        self._acceleration = float(np.linalg.norm(velocity - self._velocity) / TICK_DT)
        self._velocity = velocity

    def on_base_moved(self) -> None:
        """Re-park the tool at its home pose for the base's new (true) pose; takes no ticks."""
        self._release()
        home = np.asarray(self.config.home, float)
        palm = self._to_map(home - self._tip_offset)
        quat = self._base_quat()
        p.resetBasePositionAndOrientation(self.tool, palm.tolist(), quat,
                                          physicsClientId=self.client)
        p.resetBaseVelocity(self.tool, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)
        q = self._finger_closed if self._closed else 0.0
        for link in (UPPER, LOWER):
            p.resetJointState(self.tool, link, q, 0.0, physicsClientId=self.client)
        self._drive_fingers()
        self._command(home)
        self._velocity = np.zeros(3)
        self._acceleration = 0.0
        self._touched_in_tick = False

    # --- the Robot protocol's arm half ------------------------------------------------------
    def reachable(self, point_base: np.ndarray) -> bool:
        """Whether the tool tip can be placed at this base-frame point."""
        point = np.asarray(point_base, float).reshape(3)
        if not np.all(np.isfinite(point)):
            return False
        r = float(np.linalg.norm(point - np.asarray(self.config.shoulder)))
        return (self.config.min_reach <= r <= self.config.max_reach
                and point[0] >= self.config.min_forward)

    def move_tool(self, target: np.ndarray, *, speed: float = 0.1,
                  stop_on_contact: bool = False) -> Motion:
        """Move the tool tip in a straight line to ``target`` (base frame) at ``speed`` m/s."""
        target = np.asarray(target, float).reshape(3)
        if not self.reachable(target):
            return MotionResult(False, reason=f"target {np.round(target, 3).tolist()} (base) "
                                              f"is out of reach")
        return (yield from self._line(target, speed, stop_on_contact))

    def move_tool_home(self) -> Motion:
        """Move the tool to its stowed pose, clear of the camera and the devices."""
        return (yield from self._line(np.asarray(self.config.home, float), 0.3, False,
                                      noisy=False))

    def _line(self, target: np.ndarray, speed: float, stop_on_contact: bool, *,
              noisy: bool = True) -> Motion:
        cfg = self.config
        start = self.tool_position()
        goal = target + (self._rng.normal(0.0, cfg.execution_noise, 3) if noisy else 0.0)
        steps = max(1, int(np.ceil(np.linalg.norm(goal - start) / (max(speed, 1e-3) * TICK_DT))))
        finished = False
        try:
            for k in range(1, steps + cfg.settle_ticks + 1):
                self._command(start + (goal - start) * min(1.0, k / steps))
                self._tick()
                yield
                here = self.tool_position()
                if stop_on_contact and self.fingertip_contact():
                    self._hold()
                    finished = True
                    return MotionResult(False, contact=True,
                                        travelled=float(np.linalg.norm(here - start)),
                                        reason="stopped at contact")
                if k >= steps and np.linalg.norm(here - goal) <= cfg.tolerance:
                    finished = True
                    return MotionResult(True, travelled=float(np.linalg.norm(here - start)),
                                        reason="reached")
            here = self.tool_position()
            finished = True
            self._hold()
            return MotionResult(False, travelled=float(np.linalg.norm(here - start)),
                                reason=f"blocked {np.linalg.norm(here - goal) * 100:.1f} cm "
                                       f"short of the target")
        finally:
            if not finished:      # closed mid-way: hold where it is
                self._hold()

    def set_gripper(self, closed: bool) -> Motion:
        """Close or open the gripper; closing around a graspable part grasps it."""
        if not closed:
            self._release()
        self._closed = bool(closed)
        self._drive_fingers()
        last = self.gripper_opening()
        for k in range(self.config.gripper_ticks):
            self._tick()
            yield
            now = self.gripper_opening()
            if k >= 2 and abs(now - last) < 2e-4:
                break
            last = now
        if closed:
            self._try_grasp()
        return MotionResult(True, reason="closed" if closed else "opened")

    def stop(self) -> None:
        """Hold the tool where it is, open the gripper and drop any grasp; takes no ticks."""
        self._release()
        self._closed = False
        self._drive_fingers()
        self._hold()

    def tool_position(self) -> np.ndarray:
        """The tool tip in the base frame (exact encoders relative to the true base)."""
        return self._to_base(self._tip_map())

    def tool_boxes(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """The tool's solid parts as boxes ``(T_base_box (4, 4), half_extents (3,))``, where
        the encoders put them (the palm, then the two fingers)."""
        c = self.client
        palm_half, finger_half = self._part_halves
        T_base_map = np.linalg.inv(self._T_map_base())
        pos, quat = p.getBasePositionAndOrientation(self.tool, physicsClientId=c)
        parts = [(pos, quat, np.array([-palm_half[0], 0.0, 0.0]), palm_half)]
        for link in (UPPER, LOWER):
            state = p.getLinkState(self.tool, link, computeForwardKinematics=True,
                                   physicsClientId=c)
            parts.append((state[4], state[5], np.zeros(3), finger_half))
        boxes = []
        for position, orientation, centre, half in parts:
            T = np.eye(4)
            T[:3, :3] = np.array(p.getMatrixFromQuaternion(orientation)).reshape(3, 3)
            T[:3, 3] = np.asarray(position) + T[:3, :3] @ centre
            boxes.append((T_base_map @ T, half))
        return boxes

    def gripper_opening(self) -> float:
        """Gap between the fingers in metres (≈ 0 when closed on nothing)."""
        q = [p.getJointState(self.tool, link, physicsClientId=self.client)[0]
             for link in (UPPER, LOWER)]
        return float(max(0.0, self.config.max_opening - q[0] - q[1]))

    def fingertip_contact(self) -> bool:
        """Whether the tool touched anything but the robot itself during the last tick."""
        return self._touched_in_tick or self._touching()

    def _touching(self) -> bool:
        for point in p.getContactPoints(bodyA=self.tool, physicsClientId=self.client):
            if point[2] not in self._ignored and point[8] < 0.0:   # penetrating points only
                return True
        return False

    def tool_acceleration(self) -> float:
        """Magnitude of the tool's acceleration over the last tick (m/s²)."""
        return self._acceleration

    def holding(self) -> tuple[int, int] | None:
        """(body, link) the gripper holds, or None — for tests and the evaluation."""
        return self._grasped

    # --- gripper internals ------------------------------------------------------------------
    def _drive_fingers(self) -> None:
        q = self._finger_closed if self._closed else 0.0
        for link in (UPPER, LOWER):
            p.setJointMotorControl2(self.tool, link, p.POSITION_CONTROL, targetPosition=q,
                                    force=self.config.grip_force, maxVelocity=0.15,
                                    physicsClientId=self.client)

    def _release(self) -> None:
        if self._grasp is not None:
            p.removeConstraint(self._grasp, physicsClientId=self.client)
        self._grasp = None
        self._grasped = None

    def _enclosed_links(self) -> set[tuple[int, int]]:
        """Links touched by both fingers' inner faces between the palm and the fingertips."""
        cfg = self.config
        pos, quat = p.getBasePositionAndOrientation(self.tool, physicsClientId=self.client)
        R = np.array(p.getMatrixFromQuaternion(quat)).reshape(3, 3)
        touched: dict[int, set[tuple[int, int]]] = {UPPER: set(), LOWER: set()}
        for finger in (UPPER, LOWER):
            for point in p.getContactPoints(bodyA=self.tool, linkIndexA=finger,
                                            physicsClientId=self.client):
                if point[2] in self._ignored or point[8] > 5e-4:
                    continue
                local = R.T @ (np.asarray(point[5]) - np.asarray(pos))
                between = (0.0 < local[0] < cfg.finger_length
                           and abs(local[1]) <= cfg.finger_width / 2 + 1e-3)
                if between:
                    touched[finger].add((point[2], point[4]))
        return touched[UPPER] & touched[LOWER]

    def _try_grasp(self) -> None:
        for body, link in sorted(self._enclosed_links()):
            if p.getDynamicsInfo(body, link, physicsClientId=self.client)[0] <= 0.0:
                continue     # immovable: nothing to hold
            palm_pos, palm_quat = p.getBasePositionAndOrientation(self.tool,
                                                                  physicsClientId=self.client)
            if link == -1:
                obj_pos, obj_quat = p.getBasePositionAndOrientation(body,
                                                                    physicsClientId=self.client)
            else:
                state = p.getLinkState(body, link, computeForwardKinematics=True,
                                       physicsClientId=self.client)
                obj_pos, obj_quat = state[0], state[1]    # centre-of-mass frame
            inv_pos, inv_quat = p.invertTransform(palm_pos, palm_quat)
            rel_pos, rel_quat = p.multiplyTransforms(inv_pos, inv_quat, obj_pos, obj_quat)
            self._grasp = p.createConstraint(self.tool, PALM, body, link, p.JOINT_FIXED,
                                             [0, 0, 0], parentFramePosition=rel_pos,
                                             childFramePosition=[0, 0, 0],
                                             parentFrameOrientation=rel_quat,
                                             childFrameOrientation=[0, 0, 0, 1],
                                             physicsClientId=self.client)
            p.changeConstraint(self._grasp, maxForce=self.config.grasp_force,
                               physicsClientId=self.client)
            self._grasped = (body, link)
            return
