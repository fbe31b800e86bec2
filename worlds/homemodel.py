"""The home, as data: what a validated home file holds and :class:`worlds.SimWorld` builds.

Conventions: lengths in metres, angles in radians (the file has degrees), colours RGB in [0, 1].
A device's ``position`` is the centre of its front face and ``yaw`` the direction its face
normal points into the room; its frame (:attr:`DeviceSpec.T_map_device`) has x along that
normal, z up and y = z × x, the device's body behind the face (x ≤ 0).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from skills.api import SafeZone
from skills.robot import Pose2D
from worlds.kinds import DeviceKind, device_kind
from worlds.navigation import OccupancyMap, Rect

__all__ = ["Home", "DeviceSpec", "TourStop", "Wall", "Room", "RoomLight", "Furniture", "Floor",
           "Daylight", "RobotSpec"]

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Wall:
    """A straight wall segment on the floor, from ``start`` to ``end`` (its centre line)."""

    start: tuple[float, float]
    end: tuple[float, float]
    height: float
    thickness: float
    color: Vec3

    def rect(self) -> Rect:
        (x0, y0), (x1, y1) = self.start, self.end
        length = math.hypot(x1 - x0, y1 - y0)
        return Rect(((x0 + x1) / 2, (y0 + y1) / 2), (length / 2 + self.thickness / 2,
                                                      self.thickness / 2),
                    math.atan2(y1 - y0, x1 - x0))


@dataclass(frozen=True)
class RoomLight:
    """A ceiling light: where it hangs, and how much ambient and diffuse light it adds when on."""

    position: Vec3
    ambient: float
    diffuse: float
    color: Vec3


@dataclass(frozen=True)
class Room:
    """A named axis-aligned area of the map, optionally with a ceiling light."""

    name: str
    area: tuple[float, float, float, float]   # x0, y0, x1, y1
    light: RoomLight | None

    def contains(self, x: float, y: float) -> bool:
        x0, y0, x1, y1 = self.area
        return x0 <= x <= x1 and y0 <= y <= y1


@dataclass(frozen=True)
class Furniture:
    """A piece of furniture that is not a device: a box-like body standing on the floor."""

    name: str
    kind: str
    position: tuple[float, float]   # centre of the footprint
    yaw: float                      # radians; the furniture's front faces +x rotated by yaw
    size: Vec3                      # width (along its front), depth, height
    color: Vec3
    surface: str

    def rect(self) -> Rect:
        w, d, _ = self.size
        return Rect(self.position, (d / 2, w / 2), self.yaw)


@dataclass(frozen=True)
class Floor:
    texture: str
    color: Vec3


@dataclass(frozen=True)
class Daylight:
    """The daylight that is always there; it drifts a little between captures."""

    direction: Vec3          # towards the light, map frame
    ambient: float
    diffuse: float
    color: Vec3
    drift_degrees: float     # std of the direction's drift per capture
    ambient_drift: float     # std of the ambient coefficient's drift per capture


@dataclass(frozen=True, eq=False)
class DeviceSpec:
    """One device as the home file describes it (what its kind's builder gets).

    ``kind`` names a registered device kind (:func:`worlds.kinds.device_kind`); ``mechanics``,
    ``appearance`` and ``placement`` are that kind's validated fields
    (:class:`homeskills.schema.Values`: ``spec.mechanics.throw``). ``size`` is (width, height)
    of the device's face. ``light`` names the room whose light the device controls (kinds that
    control one). ``initial_state`` is the home file's ``state:``, in the kind's vocabulary.
    """

    name: str
    kind: str
    position: np.ndarray          # (3,) face centre, map frame
    yaw: float                    # radians, direction of the face normal
    size: tuple[float, float]
    appearance: Any
    mechanics: Any
    safe_zone: SafeZone
    light: str | None = None
    placement: Mapping[str, Any] = field(default_factory=dict)
    initial_state: Mapping[str, Any] = field(default_factory=dict)

    @property
    def device_kind(self) -> DeviceKind:
        """The registered :class:`worlds.kinds.DeviceKind` of this device."""
        return device_kind(self.kind)

    @property
    def pose(self) -> np.ndarray:
        """``[x, y, z, yaw]`` of the face centre in the map frame."""
        return np.array([*self.position, self.yaw], float)

    @property
    def normal(self) -> np.ndarray:
        """Unit vector (3,) out of the face, into the room."""
        return np.array([math.cos(self.yaw), math.sin(self.yaw), 0.0])

    @property
    def T_map_device(self) -> np.ndarray:
        """4×4 map ← device (x out of the face, z up, origin at the face centre)."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        T = np.eye(4)
        T[:3, :3] = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
        T[:3, 3] = self.position
        return T

    def to_map(self, local: Any) -> np.ndarray:
        """A point (3,) of the device frame in the map frame."""
        return (self.T_map_device @ np.append(np.asarray(local, float), 1.0))[:3]

    def footprint(self) -> Rect | None:
        """The floor area the device occupies (its kind says; None for wall-mounted ones)."""
        return self.device_kind.footprint(self)


@dataclass(frozen=True, eq=False)
class TourStop:
    """What the user shows the robot for one device on the home tour."""

    device: str
    skills: tuple[str, str]          # (B, B*)
    parking_pose: Pose2D             # map frame
    hint: np.ndarray                 # (3,) map frame, where the user pointed
    practice_poses: tuple[Pose2D, ...]


@dataclass(frozen=True)
class RobotSpec:
    start_pose: Pose2D


@dataclass(frozen=True, eq=False)
class Home:
    """A validated home: everything :class:`worlds.SimWorld` needs to build it."""

    name: str
    path: Path
    description: str
    bounds: tuple[float, float, float, float]
    floor: Floor
    walls: tuple[Wall, ...]
    rooms: tuple[Room, ...]
    furniture: tuple[Furniture, ...]
    devices: dict[str, DeviceSpec]
    daylight: Daylight
    map: OccupancyMap
    tour: list[TourStop]
    robot: RobotSpec

    def room_at(self, x: float, y: float) -> Room | None:
        """The room whose area contains the map point (x, y), if any."""
        for room in self.rooms:
            if room.contains(x, y):
                return room
        return None

    def tour_stop(self, device: str) -> TourStop:
        for stop in self.tour:
            if stop.device == device:
                return stop
        raise KeyError(f"home '{self.name}' has no tour stop for device '{device}' "
                       f"(tour: {', '.join(s.device for s in self.tour)})")
