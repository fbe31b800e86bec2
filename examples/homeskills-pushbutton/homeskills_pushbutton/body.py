"""The simulated push-button light switch: an ON button above an OFF button, each a square cap
on a spring inside its own raised bezel, on one wall plate.

As in the classic two-button light switch, pressing a button in past ``latch_depth`` latches it
in (it then rests ``latched_depth`` deep) and pops the other one out; the room light follows the
ON button. Pressing the button that is already in changes nothing, so each skill can be run in
either state without undoing the other's work.

Where the finger presses decides whether a press latches: a button that is out stands only
``cap_proud`` in front of its bezel, less than ``latch_depth``, so it latches only when the whole
fingertip fits inside the bezel's opening and can follow the cap below the bezel's face. A
fingertip that overlaps the bezel (off-centre, or between the buttons) is stopped by it.

Device frame (as every homeskills device): origin at the centre of the plate's face, +x out of
the face into the room, z up; the wall's surface is at x = −plate_thickness. The ON button is
``spacing / 2`` above the centre, the OFF button as far below.
"""
from __future__ import annotations

from typing import Any

import numpy as np
import pybullet as p

from worlds.devices.base import Device, DevicePlacer, set_link_dynamics, visual_box

__all__ = ["PushButtonBody", "ON", "OFF"]

BEZEL, ON, OFF = 0, 1, 2         # link indices: the fixed bezels, the two caps


class PushButtonBody(Device):
    """Plate (fixed base) + both bezels (fixed link 0) + ON and OFF caps (prismatic links 1, 2;
    positive = pressed in)."""

    kind = "push_button"

    def __init__(self, client: int, name: str, size: tuple[float, float], mechanics: Any,
                 appearance: Any, T_map_device: np.ndarray):
        super().__init__(client, name)
        self.mechanics, self.appearance = m, a = mechanics, appearance
        place = DevicePlacer(T_map_device)
        c, t = client, m.plate_thickness
        plate_half = [t / 2, float(size[0]) / 2, float(size[1]) / 2]
        cap_half = [m.cap_thickness / 2, m.cap_width / 2, m.cap_width / 2]
        cap_x = t / 2 + m.bezel_depth + m.cap_proud - m.cap_thickness / 2  # cap centre, at rest
        bezels = [box for z in (m.spacing / 2, -m.spacing / 2) for box in self._bezel_boxes(m, z)]
        cap_visuals = [p.createVisualShape(p.GEOM_BOX, halfExtents=cap_half,
                                           rgbaColor=[*rgb, 1.0], physicsClientId=c)
                       for rgb in (a.on_rgb, a.off_rgb)]
        cap_shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=cap_half, physicsClientId=c)
        self.body = p.createMultiBody(
            baseMass=0.0,
            baseCollisionShapeIndex=p.createCollisionShape(p.GEOM_BOX, halfExtents=plate_half,
                                                           physicsClientId=c),
            baseVisualShapeIndex=visual_box(c, plate_half, a.plate_rgb, a.plate_texture,
                                            f"{name}-plate"),
            basePosition=place.point([-t / 2, 0.0, 0.0]), baseOrientation=place.quat,
            linkMasses=[0.01, m.cap_mass, m.cap_mass],
            linkCollisionShapeIndices=[
                p.createCollisionShapeArray([p.GEOM_BOX] * len(bezels),
                                            halfExtents=[b[1] for b in bezels],
                                            collisionFramePositions=[b[0] for b in bezels],
                                            physicsClientId=c), cap_shape, cap_shape],
            linkVisualShapeIndices=[
                p.createVisualShapeArray([p.GEOM_BOX] * len(bezels),
                                         halfExtents=[b[1] for b in bezels],
                                         visualFramePositions=[b[0] for b in bezels],
                                         rgbaColors=[[*a.bezel_rgb, 1.0]] * len(bezels),
                                         physicsClientId=c), *cap_visuals],
            linkPositions=[[t / 2, 0, 0], [cap_x, 0, m.spacing / 2], [cap_x, 0, -m.spacing / 2]],
            linkOrientations=[[0, 0, 0, 1]] * 3,
            linkInertialFramePositions=[[0, 0, 0]] * 3,
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * 3,
            linkParentIndices=[0, 0, 0],
            linkJointTypes=[p.JOINT_FIXED, p.JOINT_PRISMATIC, p.JOINT_PRISMATIC],
            linkJointAxis=[[0, 0, 1], [-1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]],   # + = pressed in
            physicsClientId=c)
        self.bodies = [self.body]
        for link in (-1, BEZEL):
            p.changeDynamics(self.body, link, lateralFriction=0.5, physicsClientId=c)
        for cap in (ON, OFF):
            set_link_dynamics(c, self.body, cap, inertia=1e-4, lower=0.0, upper=m.travel,
                              max_velocity=0.5)
        self.set_state(on=bool(m.initially_on))

    @staticmethod
    def _bezel_boxes(m: Any, z: float) -> list[tuple[list[float], list[float]]]:
        """(centre, half extents) of one bezel's four bars around the opening centred at
        height ``z``, in the bezel link's frame (the plate's face)."""
        hx, half, b = m.bezel_depth / 2, m.bezel_opening / 2, m.bezel_border
        return [([hx, 0, z + half + b / 2], [hx, half + b, b / 2]),
                ([hx, 0, z - half - b / 2], [hx, half + b, b / 2]),
                ([hx, half + b / 2, z], [hx, b / 2, half]),
                ([hx, -half - b / 2, z], [hx, b / 2, half])]

    def depth(self, cap: int) -> float:
        """How far a cap (``ON`` or ``OFF``) is pressed in (m)."""
        return float(p.getJointState(self.body, cap, physicsClientId=self.client)[0])

    def _latched(self) -> int:
        return ON if self._on else OFF

    def before_step(self) -> None:
        m = self.mechanics
        for cap in (ON, OFF):
            q = p.getJointState(self.body, cap, physicsClientId=self.client)[0]
            if q >= m.latch_depth:
                self._on = cap == ON
        for cap in (ON, OFF):
            q, qd = p.getJointState(self.body, cap, physicsClientId=self.client)[:2]
            if cap == self._latched():      # held in by the latch, around latched_depth
                force = -m.spring_rate * (q - m.latched_depth)
            else:                           # pushed out against its end stop
                force = -(m.spring_preload + m.spring_rate * q)
            p.setJointMotorControl2(self.body, cap, p.TORQUE_CONTROL,
                                    force=float(force - m.damping * qd),
                                    physicsClientId=self.client)

    def state(self) -> dict[str, Any]:
        return {"on": self._on, "on_depth": self.depth(ON), "off_depth": self.depth(OFF)}

    def set_state(self, *, on: bool) -> None:
        self._on = bool(on)
        latched = self.mechanics.latched_depth
        for cap in (ON, OFF):
            q = latched if cap == self._latched() else 0.0
            p.resetJointState(self.body, cap, q, 0.0, physicsClientId=self.client)

    def light_on(self) -> bool:
        return self._on
