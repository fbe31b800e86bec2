"""A rocker light switch: a paddle that tilts about its horizontal middle inside a bezel.

Pressing the upper half tilts the top in (on), the lower half the bottom in (off). A detent holds
either end, so only a press far enough from the axis gives the torque that flips it; near the
middle the press stalls. The bezel (as real plates have) keeps a finger from dragging the
paddle's edge.
"""
from __future__ import annotations

import numpy as np
import pybullet as p

from homeskills.schema import Values
from worlds.devices.base import DetentSwitch, DevicePlacer, set_link_dynamics

__all__ = ["RockerSwitch"]


class RockerSwitch(DetentSwitch):
    """Plate (fixed base) + bezel (fixed link 0) + paddle (revolute link 1). Top in = on.

    ``mechanics`` / ``appearance``: the ``rocker`` kind's fields (:mod:`worlds.kinds.switches`).
    """

    kind = "rocker"
    joint = 1

    def __init__(self, client: int, name: str, size: tuple[float, float],
                 mechanics: Values, appearance: Values,
                 T_map_device: np.ndarray):
        super().__init__(client, name, mechanics, appearance)
        m, a = mechanics, appearance
        place = DevicePlacer(T_map_device)
        c, t = client, m.plate_thickness
        paddle_half = [m.paddle_thickness / 2, m.paddle_width / 2, m.paddle_height / 2]
        bezel_boxes = self._bezel_boxes(m)
        bezel_col = p.createCollisionShapeArray(
            [p.GEOM_BOX] * 4, halfExtents=[b[1] for b in bezel_boxes],
            collisionFramePositions=[b[0] for b in bezel_boxes], physicsClientId=c)
        bezel_vis = p.createVisualShapeArray(
            [p.GEOM_BOX] * 4, halfExtents=[b[1] for b in bezel_boxes],
            visualFramePositions=[b[0] for b in bezel_boxes],
            rgbaColors=[[*a.bezel_rgb, 1.0]] * 4, physicsClientId=c)
        self.body = p.createMultiBody(
            **self._plate_base(size, place),
            linkMasses=[0.01, m.paddle_mass],
            linkCollisionShapeIndices=[bezel_col, p.createCollisionShape(
                p.GEOM_BOX, halfExtents=paddle_half, physicsClientId=c)],
            linkVisualShapeIndices=[bezel_vis, p.createVisualShape(
                p.GEOM_BOX, halfExtents=paddle_half, rgbaColor=[*a.paddle_rgb, 1.0],
                physicsClientId=c)],
            linkPositions=[[t / 2, 0, 0], [t / 2 + paddle_half[0], 0, 0]],
            linkOrientations=[[0, 0, 0, 1]] * 2,
            linkInertialFramePositions=[[0, 0, 0]] * 2,
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * 2,
            linkParentIndices=[0, 0], linkJointTypes=[p.JOINT_FIXED, p.JOINT_REVOLUTE],
            linkJointAxis=[[0, 0, 1], [0.0, -1.0, 0.0]],   # positive angle = top in
            physicsClientId=c)
        self.bodies = [self.body]
        for link in (-1, 0):
            p.changeDynamics(self.body, link, lateralFriction=0.5, physicsClientId=c)
        set_link_dynamics(c, self.body, 1, inertia=m.paddle_inertia, lower=-m.throw,
                          upper=m.throw, max_velocity=m.max_velocity)
        self.set_state(on=m.initially_on)

    @staticmethod
    def _bezel_boxes(m: Values) -> list[tuple[list[float], list[float]]]:
        """(centre, half extents) of the four bezel bars, in the bezel link's frame."""
        hx = m.bezel_depth / 2
        iw = m.paddle_width / 2 + m.bezel_gap     # inner half width / height of the opening
        ih = m.paddle_height / 2 + m.bezel_gap
        b = m.bezel_border
        return [([hx, 0, ih + b / 2], [hx, iw + b, b / 2]),
                ([hx, 0, -ih - b / 2], [hx, iw + b, b / 2]),
                ([hx, iw + b / 2, 0], [hx, b / 2, ih]),
                ([hx, -iw - b / 2, 0], [hx, b / 2, ih])]
