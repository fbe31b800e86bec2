"""A toggle light switch: a small bistable lever on a wall plate.

The lever pivots about a horizontal axis just behind the plate's face (inside the switch body).
A detent torque pushes it towards whichever end stop is nearer, so it rests up (on) or down (off)
and flips only when a finger pushes it past the middle — which a sliding finger does only when it
catches the lever. (With the pivot at the face itself, a finger sliding along the plate would
meet the lever's root right at the axis and stall there.)
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

from worlds.devices.base import DetentSwitch, DevicePlacer, set_link_dynamics

__all__ = ["ToggleMechanics", "ToggleAppearance", "ToggleSwitch"]


@dataclass(frozen=True)
class ToggleMechanics:
    """How the lever moves. Lengths in metres, angles in radians, torques in N·m."""

    lever_length: float = 0.018      # how far the lever sticks out of the plate
    pivot_depth: float = 0.004       # the pivot sits this far behind the plate's face
    lever_width: float = 0.008
    lever_thickness: float = 0.005
    lever_mass: float = 0.01
    lever_inertia: float = 1e-4      # inflated so the solver converges under contact
    throw: float = 0.45              # end stops at ±throw
    detent_torque: float = 0.015     # peak of the bistable torque
    detent_width: float = 0.045      # tanh width of the detent around the middle
    damping: float = 0.002           # N·m·s/rad
    max_velocity: float = 5.0        # rad/s
    plate_thickness: float = 0.006   # the plate stands this far off the wall
    initially_on: bool = False


@dataclass(frozen=True)
class ToggleAppearance:
    """What the switch looks like: RGB colours in [0, 1] and a texture name for the plate."""

    plate_rgb: tuple[float, float, float] = (0.93, 0.45, 0.12)
    plate_texture: str = "plastic"   # none | plastic | paint | ornate | brushed_metal | brass
    lever_rgb: tuple[float, float, float] = (0.96, 0.95, 0.92)


class ToggleSwitch(DetentSwitch):
    """Plate (fixed base) + lever (revolute link 0). Lever up = on = its room light on."""

    kind = "toggle"
    joint = 0

    def __init__(self, client: int, name: str, size: tuple[float, float],
                 mechanics: ToggleMechanics, appearance: ToggleAppearance,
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
