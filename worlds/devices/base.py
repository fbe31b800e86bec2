"""What every simulated device shares: the :class:`Device` interface and pybullet build helpers.

A device lives in its own frame (``T_map_device``): origin at the centre of its face, +x the face
normal pointing into the room, z up. Builders work in that frame and place bodies in the map.
"""
from __future__ import annotations

import zlib
from abc import ABC, abstractmethod
from typing import Any, Sequence

import numpy as np
import pybullet as p
from scipy.spatial.transform import Rotation

from homeskills.errors import ConfigError
from worlds import meshes, textures

__all__ = ["Device", "DetentSwitch", "texture_image", "visual_box", "DevicePlacer",
           "set_link_dynamics"]


class Device(ABC):
    """One simulated device: its bodies, its mechanics hook, and its ground-truth state.

    ``before_step()`` must be called before every physics step (it applies the detent torques,
    which pybullet keeps for one step only). ``state()`` and ``set_state()`` are for tests and the
    evaluation; skills never see them.
    """

    kind: str = ""

    def __init__(self, client: int, name: str):
        self.client = client
        self.name = name
        self.body: int = -1
        self.bodies: list[int] = []                   # every body this device created
        self.no_depth_links: list[tuple[int, int]] = []   # (body, link) the depth sensor misses

    def before_step(self) -> None:
        """Apply this device's per-step forces (detents); default: none."""

    @abstractmethod
    def state(self) -> dict[str, Any]:
        """Ground truth, e.g. ``{'on': True, 'angle': 0.45}`` or ``{'open': 0.12}``."""

    @abstractmethod
    def set_state(self, **state: Any) -> None:
        """Put the device into a known state (tests and evaluation)."""

    def light_on(self) -> bool | None:
        """Whether the room light this device controls is on; None when it controls none."""
        return None

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r}, state={self.state()})"


class DetentSwitch(Device):
    """A light switch whose one revolute joint a detent holds at either end stop: angle > 0 is on.

    Subclasses set ``joint`` (the index of the switch's revolute link) and build ``self.body``
    on the wall plate (:meth:`_plate_base`). Their ``mechanics`` have ``detent_torque``,
    ``detent_width``, ``damping``, ``throw`` (the end stops at ±throw) and ``plate_thickness``;
    their ``appearance`` has ``plate_rgb`` and ``plate_texture``.
    """

    joint: int = 0

    def __init__(self, client: int, name: str, mechanics: Any, appearance: Any):
        super().__init__(client, name)
        self.mechanics, self.appearance = mechanics, appearance

    def _plate_base(self, size: tuple[float, float], place: DevicePlacer) -> dict[str, Any]:
        """``createMultiBody`` keywords of the fixed base: the wall plate, ``size`` (width,
        height) and ``plate_thickness`` deep, its face at the device origin."""
        c, t, a = self.client, self.mechanics.plate_thickness, self.appearance
        half = [t / 2, float(size[0]) / 2, float(size[1]) / 2]
        return dict(baseMass=0.0,
                    baseCollisionShapeIndex=p.createCollisionShape(p.GEOM_BOX, halfExtents=half,
                                                                   physicsClientId=c),
                    baseVisualShapeIndex=visual_box(c, half, a.plate_rgb, a.plate_texture,
                                                    f"{self.name}-plate"),
                    basePosition=place.point([-t / 2, 0.0, 0.0]), baseOrientation=place.quat)

    def before_step(self) -> None:
        q, qd = p.getJointState(self.body, self.joint, physicsClientId=self.client)[:2]
        m = self.mechanics
        torque = m.detent_torque * np.tanh(q / m.detent_width) - m.damping * qd
        p.setJointMotorControl2(self.body, self.joint, p.TORQUE_CONTROL, force=float(torque),
                                physicsClientId=self.client)

    def angle(self) -> float:
        """The switch joint's angle (rad); positive is on."""
        return float(p.getJointState(self.body, self.joint, physicsClientId=self.client)[0])

    def state(self) -> dict[str, Any]:
        q = self.angle()
        return {"on": bool(q > 0.0), "angle": q}

    def set_state(self, *, on: bool) -> None:
        q = self.mechanics.throw if on else -self.mechanics.throw
        p.resetJointState(self.body, self.joint, q, 0.0, physicsClientId=self.client)

    def light_on(self) -> bool:
        return self.state()["on"]


def texture_image(kind: str, rgb: Sequence[float], seed_text: str,
                  size: tuple[int, int] = (128, 128)) -> np.ndarray | None:
    """A procedural texture for ``kind`` ('plastic', 'paint', 'wood', 'ornate', 'brushed_metal',
    'brass'), seeded by ``seed_text`` so every device keeps its look; None for 'none'."""
    rng = np.random.default_rng(zlib.crc32(seed_text.encode()))
    if kind == "none":
        return None
    if kind == "plastic":
        return textures.plastic(rng, size, rgb)
    if kind == "paint":
        return textures.paint(rng, size, rgb)
    if kind == "wood":
        return textures.wood(rng, size, rgb, rings=10.0)
    if kind == "ornate":
        return textures.ornate_plate(rng, size, rgb)
    if kind == "brushed_metal":
        return textures.brushed_metal(rng, size, rgb)
    if kind == "brass":
        return textures.brass(rng, size)
    raise ConfigError(f"unknown texture '{kind}' (valid: none, plastic, paint, wood, ornate, "
                      f"brushed_metal, brass)", key="texture")


def visual_box(client: int, half_extents: Sequence[float], rgb: Sequence[float], texture: str,
               name: str) -> int:
    """A visual shape for a box: the procedural texture when given, else a flat colour."""
    image = texture_image(texture, rgb, name)
    if image is None:
        return p.createVisualShape(p.GEOM_BOX, halfExtents=list(half_extents),
                                   rgbaColor=[*rgb, 1.0], physicsClientId=client)
    return meshes.textured_box(client, half_extents, image, name=name)


class DevicePlacer:
    """Converts poses in the device frame into map poses for pybullet calls."""

    def __init__(self, T_map_device: np.ndarray):
        T = np.asarray(T_map_device, float)
        if T.shape != (4, 4):
            raise ValueError(f"T_map_device must be 4x4, got shape {T.shape}")
        self.T = T
        self.quat = [float(v) for v in Rotation.from_matrix(T[:3, :3]).as_quat()]
        self.yaw = float(np.arctan2(T[1, 0], T[0, 0]))

    def point(self, local: Sequence[float]) -> list[float]:
        """A device-frame point in the map frame."""
        return [float(v) for v in self.T[:3, :3] @ np.asarray(local, float) + self.T[:3, 3]]

    def static_box(self, client: int, centre: Sequence[float], half_extents: Sequence[float],
                   rgb: Sequence[float], texture: str, name: str) -> int:
        """A fixed box body, centre given in the device frame, axes aligned with the device."""
        visual = visual_box(client, half_extents, rgb, texture, name)
        collision = p.createCollisionShape(p.GEOM_BOX, halfExtents=list(half_extents),
                                           physicsClientId=client)
        body = p.createMultiBody(0.0, collision, visual, self.point(centre), self.quat,
                                 physicsClientId=client)
        p.changeDynamics(body, -1, lateralFriction=0.5, physicsClientId=client)
        return body


def set_link_dynamics(client: int, body: int, link: int, *, inertia: float,
                      lower: float, upper: float, max_velocity: float) -> None:
    """Inflate a small link's inertia and set its joint limits (SIM_NOTES pitfalls 1–3)."""
    p.changeDynamics(body, link, localInertiaDiagonal=[inertia] * 3, lateralFriction=0.5,
                     linearDamping=0.0, angularDamping=0.0, maxJointVelocity=max_velocity,
                     physicsClientId=client)
    # Limits in a call of their own: combined with the other settings pybullet drops them.
    p.changeDynamics(body, link, jointLowerLimit=lower, jointUpperLimit=upper,
                     jointLimitForce=1000.0, physicsClientId=client)
    # The default velocity motor would hold the joint still: switch it off (pitfall 9).
    p.setJointMotorControl2(body, link, p.VELOCITY_CONTROL, force=0.0, physicsClientId=client)
