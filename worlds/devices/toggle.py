"""A toggle light switch: a small bistable lever on a wall plate.

The lever pivots about a horizontal axis just behind the plate's face (inside the switch body).
A detent torque pushes it towards whichever end stop is nearer, so it rests up (on) or down (off)
and flips only when a finger pushes it past the middle — which a sliding finger does only when it
catches the lever. (With the pivot at the face itself, a finger sliding along the plate would
meet the lever's root right at the axis and stall there.)
"""
from __future__ import annotations

import numpy as np
import pybullet as p

from homeskills.schema import Values
from worlds.devices.base import DetentSwitch, DevicePlacer, set_link_dynamics

__all__ = ["ToggleSwitch"]


class ToggleSwitch(DetentSwitch):
    """Plate (fixed base) + lever (revolute link 0). Lever up = on = its room light on.

    ``mechanics`` / ``appearance``: the ``toggle`` kind's fields (:mod:`worlds.kinds.switches`).
    """

    kind = "toggle"
    joint = 0

    def __init__(self, client: int, name: str, size: tuple[float, float],
                 mechanics: Values, appearance: Values,
                 T_map_device: np.ndarray):
        super().__init__(client, name, mechanics, appearance)
        m, a = mechanics, appearance
        place = DevicePlacer(T_map_device)
        t = m.plate_thickness
        # The lever runs from its pivot (inside the switch body, behind the face) out of the plate.
        lever_half = [(m.lever_length + m.pivot_depth) / 2, m.lever_width / 2,
                      m.lever_thickness / 2]
        c = client
        self.body = p.createMultiBody(
            **self._plate_base(size, place),
            linkMasses=[m.lever_mass],
            linkCollisionShapeIndices=[p.createCollisionShape(
                p.GEOM_BOX, halfExtents=lever_half, collisionFramePosition=[lever_half[0], 0, 0],
                physicsClientId=c)],
            linkVisualShapeIndices=[p.createVisualShape(
                p.GEOM_BOX, halfExtents=lever_half, visualFramePosition=[lever_half[0], 0, 0],
                rgbaColor=[*a.lever_rgb, 1.0], physicsClientId=c)],
            linkPositions=[[t / 2 - m.pivot_depth, 0.0, 0.0]], linkOrientations=[[0, 0, 0, 1]],
            linkInertialFramePositions=[[lever_half[0], 0, 0]],
            linkInertialFrameOrientations=[[0, 0, 0, 1]],
            linkParentIndices=[0], linkJointTypes=[p.JOINT_REVOLUTE],
            linkJointAxis=[[0.0, -1.0, 0.0]],   # positive angle = lever tip up
            physicsClientId=c)
        self.bodies = [self.body]
        p.changeDynamics(self.body, -1, lateralFriction=0.5, physicsClientId=c)
        set_link_dynamics(c, self.body, 0, inertia=m.lever_inertia, lower=-m.throw,
                          upper=m.throw, max_velocity=m.max_velocity)
        self.set_state(on=m.initially_on)
