"""A rocker light switch: a paddle that tilts about its horizontal middle inside a bezel.

Pressing the upper half tilts the top in (on), the lower half the bottom in (off). A detent holds
either end, so only a press far enough from the axis gives the torque that flips it; near the
middle the press stalls. The bezel (as real plates have) keeps a finger from dragging the
paddle's edge.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

from worlds.devices.base import DetentSwitch, DevicePlacer, set_link_dynamics

__all__ = ["RockerMechanics", "RockerAppearance", "RockerSwitch"]


@dataclass(frozen=True)
class RockerMechanics:
    """How the paddle moves. Lengths in metres, angles in radians, torques in N·m."""

    paddle_width: float = 0.033
    paddle_height: float = 0.066
    paddle_thickness: float = 0.010
    paddle_mass: float = 0.02
    paddle_inertia: float = 1e-4
    throw: float = 0.08              # end stops at ±throw
    detent_torque: float = 0.1
    detent_width: float = 0.01
    damping: float = 0.002
    max_velocity: float = 2.0
    bezel_depth: float = 0.007       # how far the bezel stands off the plate
    bezel_border: float = 0.006
    bezel_gap: float = 0.001
    plate_thickness: float = 0.006
    initially_on: bool = False


@dataclass(frozen=True)
class RockerAppearance:
    """What the switch looks like: RGB colours in [0, 1] and a texture name for the plate."""

    plate_rgb: tuple[float, float, float] = (0.95, 0.95, 0.93)
    plate_texture: str = "plastic"
    bezel_rgb: tuple[float, float, float] = (0.90, 0.90, 0.88)
    paddle_rgb: tuple[float, float, float] = (0.98, 0.98, 0.97)


class RockerSwitch(DetentSwitch):
    """Plate (fixed base) + bezel (fixed link 0) + paddle (revolute link 1). Top in = on."""

    kind = "rocker"
    joint = 1

    def __init__(self, client: int, name: str, size: tuple[float, float],
                 mechanics: RockerMechanics, appearance: RockerAppearance,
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
    def _bezel_boxes(m: RockerMechanics) -> list[tuple[list[float], list[float]]]:
        """(centre, half extents) of the four bezel bars, in the bezel link's frame."""
        hx = m.bezel_depth / 2
        iw = m.paddle_width / 2 + m.bezel_gap     # inner half width / height of the opening
        ih = m.paddle_height / 2 + m.bezel_gap
        b = m.bezel_border
        return [([hx, 0, ih + b / 2], [hx, iw + b, b / 2]),
                ([hx, 0, -ih - b / 2], [hx, iw + b, b / 2]),
                ([hx, iw + b / 2, 0], [hx, b / 2, ih]),
                ([hx, -iw - b / 2, 0], [hx, b / 2, ih])]
