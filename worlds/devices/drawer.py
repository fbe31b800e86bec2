"""A drawer in its cabinet: the front slides out on a prismatic joint; a bar handle on standoffs.

The cabinet (carcass) is immovable. The drawer resists motion with a friction force, so it moves
only while something pulls (a gripper holding the handle) or pushes it (a finger on the front or
the handle). Pushing the cabinet frame moves nothing.
"""
from __future__ import annotations

from typing import Any

import numpy as np
import pybullet as p

from homeskills.schema import Values
from worlds.devices.base import Device, DevicePlacer, visual_box

__all__ = ["Drawer", "FRONT", "BOX", "HANDLE"]

FRONT, BOX, HANDLE = 0, 1, 2       # link indices of the drawer body


class Drawer(Device):
    """Cabinet (static boxes) + drawer body: anchor base, front (prismatic link 0), box, handle.

    ``mechanics`` / ``appearance``: the ``drawer`` kind's fields (:mod:`worlds.kinds.drawer`).
    """

    kind = "drawer"

    def __init__(self, client: int, name: str, size: tuple[float, float],
                 mechanics: Values, appearance: Values,
                 T_map_device: np.ndarray):
        super().__init__(client, name)
        m, a = mechanics, appearance
        self.mechanics, self.appearance = m, a
        self.width, self.height = float(size[0]), float(size[1])
        place = DevicePlacer(T_map_device)
        cabinet = self._build_cabinet(place)
        self.body = self._build_drawer(place)
        self.bodies = [self.body, *cabinet]
        self.cabinet_bodies = cabinet
        self.no_depth_links = [(self.body, HANDLE)]
        self.set_state(open=m.initially_open)

    def _build_cabinet(self, place: DevicePlacer) -> list[int]:
        m, a, c = self.mechanics, self.appearance, self.client
        w2, h2 = self.width / 2 + m.gap, self.height / 2 + m.gap
        b, d = m.cabinet_margin, m.cabinet_depth
        parts = {  # name: (centre, half extents) in the device frame
            "top": ([-d / 2, 0, h2 + b / 2], [d / 2, w2 + b, b / 2]),
            "bottom": ([-d / 2, 0, -h2 - b / 2], [d / 2, w2 + b, b / 2]),
            "left": ([-d / 2, w2 + b / 2, 0], [d / 2, b / 2, h2]),
            "right": ([-d / 2, -w2 - b / 2, 0], [d / 2, b / 2, h2]),
            "back": ([-d - 0.01, 0, 0], [0.01, w2 + b, h2 + b]),
        }
        return [place.static_box(c, centre, half, a.cabinet_rgb, a.cabinet_texture,
                                 f"{self.name}-cabinet-{part}")
                for part, (centre, half) in parts.items()]

    def _build_drawer(self, place: DevicePlacer) -> int:
        m, a, c = self.mechanics, self.appearance, self.client
        ft, w2, h2 = m.front_thickness, self.width / 2, self.height / 2
        front_half = [ft / 2, w2, h2]
        inner_depth = m.cabinet_depth - ft - 0.04
        wall = 0.008
        box_parts = [  # drawer box behind the front, in the box link frame (front's back face)
            ([-inner_depth / 2, 0, -h2 + 0.01 + wall / 2], [inner_depth / 2, w2 - 0.01, wall / 2]),
            ([-inner_depth / 2, w2 - 0.01 - wall / 2, 0], [inner_depth / 2, wall / 2, h2 - 0.02]),
            ([-inner_depth / 2, -w2 + 0.01 + wall / 2, 0], [inner_depth / 2, wall / 2, h2 - 0.02]),
            ([-inner_depth + wall / 2, 0, 0], [wall / 2, w2 - 0.01, h2 - 0.02]),
        ]
        r, s, half_len = m.handle_radius, m.handle_standoff, m.handle_length / 2
        post = [(s - r) / 2, 0.006, 0.006]
        handle_shapes = [  # bar along y plus two standoffs, in the handle frame (front face)
            (p.GEOM_CYLINDER, [s, 0, 0], None),
            (p.GEOM_BOX, [post[0], half_len - 0.012, 0], post),
            (p.GEOM_BOX, [post[0], -half_len + 0.012, 0], post),
        ]
        bar_quat = p.getQuaternionFromEuler([np.pi / 2, 0, 0])
        handle_col = p.createCollisionShapeArray(
            [s_[0] for s_ in handle_shapes], radii=[r, 0, 0], lengths=[m.handle_length, 0, 0],
            halfExtents=[[0, 0, 0], post, post],
            collisionFramePositions=[s_[1] for s_ in handle_shapes],
            collisionFrameOrientations=[bar_quat, [0, 0, 0, 1], [0, 0, 0, 1]],
            physicsClientId=c)
        handle_rgba = [*a.handle_rgb, 1.0]
        handle_vis = p.createVisualShapeArray(
            [s_[0] for s_ in handle_shapes], radii=[r, 0, 0], lengths=[m.handle_length, 0, 0],
            halfExtents=[[0, 0, 0], post, post],
            visualFramePositions=[s_[1] for s_ in handle_shapes],
            visualFrameOrientations=[bar_quat, [0, 0, 0, 1], [0, 0, 0, 1]],
            rgbaColors=[handle_rgba] * 3, physicsClientId=c)
        box_rgba = [*(0.85 * np.asarray(a.front_rgb)), 1.0]
        body = p.createMultiBody(
            baseMass=0.0, baseCollisionShapeIndex=-1, baseVisualShapeIndex=-1,
            basePosition=place.point([0, 0, 0]), baseOrientation=place.quat,
            linkMasses=[0.75 * m.mass, 0.2 * m.mass, 0.05 * m.mass],
            linkCollisionShapeIndices=[
                p.createCollisionShape(p.GEOM_BOX, halfExtents=front_half, physicsClientId=c),
                p.createCollisionShapeArray([p.GEOM_BOX] * 4, halfExtents=[q[1] for q in box_parts],
                                            collisionFramePositions=[q[0] for q in box_parts],
                                            physicsClientId=c),
                handle_col],
            linkVisualShapeIndices=[
                visual_box(c, front_half, a.front_rgb, a.front_texture, f"{self.name}-front"),
                p.createVisualShapeArray([p.GEOM_BOX] * 4, halfExtents=[q[1] for q in box_parts],
                                         visualFramePositions=[q[0] for q in box_parts],
                                         rgbaColors=[box_rgba] * 4, physicsClientId=c),
                handle_vis],
            # The front's link frame is its centre, so a textured (unshifted) mesh fits it.
            linkPositions=[[-ft / 2, 0, 0], [-ft / 2, 0, 0], [ft / 2, 0, m.handle_height]],
            linkOrientations=[[0, 0, 0, 1]] * 3,
            linkInertialFramePositions=[[0, 0, 0], [-inner_depth / 2, 0, 0], [s, 0, 0]],
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * 3,
            linkParentIndices=[0, FRONT + 1, FRONT + 1],
            linkJointTypes=[p.JOINT_PRISMATIC, p.JOINT_FIXED, p.JOINT_FIXED],
            linkJointAxis=[[1, 0, 0], [0, 0, 1], [0, 0, 1]],
            physicsClientId=c)
        for link in (FRONT, BOX, HANDLE):
            p.changeDynamics(body, link, lateralFriction=0.5, linearDamping=0.0,
                             angularDamping=0.0, physicsClientId=c)
        p.changeDynamics(body, FRONT, maxJointVelocity=1.0, physicsClientId=c)
        # Limits in a call of their own: combined with other settings pybullet drops them.
        p.changeDynamics(body, FRONT, jointLowerLimit=0.0, jointUpperLimit=m.travel,
                         jointLimitForce=1e4, physicsClientId=c)
        # The slides' friction: a velocity motor that holds still with a limited force.
        p.setJointMotorControl2(body, FRONT, p.VELOCITY_CONTROL, targetVelocity=0.0,
                                force=m.friction, physicsClientId=c)
        return body

    def opening(self) -> float:
        return float(p.getJointState(self.body, FRONT, physicsClientId=self.client)[0])

    def state(self) -> dict[str, Any]:
        return {"open": self.opening()}

    def set_state(self, *, open: float) -> None:  # noqa: A002 - the state's name
        q = float(np.clip(open, 0.0, self.mechanics.travel))
        p.resetJointState(self.body, FRONT, q, 0.0, physicsClientId=self.client)
