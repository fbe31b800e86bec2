"""From validated home-file sections to the home's dataclasses, with the checks that span fields.

:data:`worlds.homeschema.HOME` has already checked every key, type and range; what is left here
needs several fields at once (a wall's length, a room a switch names, a practice pose's distance
from its device, a parking pose that must face the device) or the device's kind. Every error is
located where the offending value was written (``Values.error``).
"""
from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np

from homeskills.plugins import PluginError, did_you_mean
from homeskills.schema import At, Values
from skills.api import SafeZone
from skills.robot import Pose2D
from worlds.homemodel import (Daylight, DeviceSpec, Floor, Furniture, Room, RoomLight, TourStop,
                              Wall)
from worlds.homeschema import DEVICE, device_schema
from worlds.kinds import device_kind, kinds
from worlds.navigation import OccupancyMap

__all__ = ["read_floor", "read_daylight", "read_wall", "read_room", "read_furniture",
           "read_device", "read_map", "read_stop", "check_unique", "pose_of",
           "MIN_PRACTICE_DISTANCE"]

MIN_PRACTICE_DISTANCE = 0.5


def pose_of(xyd: Sequence[float]) -> Pose2D:
    """``[x, y, heading in degrees]`` → Pose2D (radians)."""
    x, y, deg = xyd
    return Pose2D(float(x), float(y), math.radians(deg))


def check_unique(items: Sequence[Values], key: str, what: str) -> None:
    seen: set[str] = set()
    for item in items:
        if item[key] in seen:
            raise item.error(key, f"{what} '{item[key]}' appears twice")
        seen.add(item[key])


def read_floor(v: Values) -> Floor:
    return Floor(v.texture, v.color)


def read_daylight(v: Values) -> Daylight:
    if np.linalg.norm(v.direction) < 1e-6:
        raise v.error("direction", "'direction' must not be the zero vector")
    return Daylight(v.direction, v.ambient, v.diffuse, v.color, v.drift_degrees, v.ambient_drift)


def read_wall(v: Values) -> Wall:
    start, end = v["from"], v["to"]
    if math.dist(start, end) < 0.05:
        raise v.error("to", "a wall must be at least 5 cm long")
    return Wall(start, end, v.height, v.thickness, v.color)


def read_room(v: Values) -> Room:
    x0, y0, x1, y1 = v.area
    if x1 <= x0 or y1 <= y0:
        raise v.error("area", "'area' must be [x0, y0, x1, y1] with x1 > x0 and y1 > y0")
    light = None if v.light is None else RoomLight(v.light.position, v.light.ambient,
                                                   v.light.diffuse, v.light.color)
    return Room(v.name, (x0, y0, x1, y1), light)


def read_furniture(v: Values) -> Furniture:
    return Furniture(v.name, v.kind, v.position, math.radians(v.facing), v.size, v.color,
                     v.surface)


# --------------------------------------------------------------------------------------------
# Devices: the kind decides the keys
# --------------------------------------------------------------------------------------------

def read_device(raw: Mapping[str, Any], at: At, rooms: Sequence[Room]) -> DeviceSpec:
    """One device entry (a mapping straight from the file) at list position ``at``."""
    name = raw.get("name")
    at = At(at.file, f"devices/{name}" if isinstance(name, str) and name else at.path,
            at.line, at.column)
    if "kind" not in raw:
        raise at.error(f"missing key 'kind' (the device kind: {', '.join(kinds().names())})",
                       "kind")
    kind_name = DEVICE.by_name["kind"].read(raw["kind"], at.of(raw, "kind"))
    try:
        kind = device_kind(kind_name)
    except PluginError as exc:
        raise at.of(raw, "kind").error(str(exc), "kind") from None
    schema = device_schema(kind)
    for key in raw:
        if key not in schema:
            owners = [n for n, cls in kinds().items() if key in device_schema(cls())]
            if owners:
                raise at.of(raw, key).error(f"'{key}' is a key of {', '.join(owners)} devices, "
                                            f"not of a {kind.name}", str(key))
    v = schema.validate(raw, at)
    if not 0.05 <= v.position[2] <= 2.5:
        raise v.error("position", f"'position' height must be between 0.05 and 2.5 m, "
                                  f"got {v.position[2]:g}")
    light = _check_light(v, rooms) if kind.controls_light else None
    mechanics = kind.mechanics.validate(v.mechanics, v.section_at("mechanics"))
    appearance = kind.appearance.validate(v.appearance, v.section_at("appearance"))
    state = kind.state.validate(v.state, v.section_at("state"))
    v = v.replace(mechanics=mechanics, appearance=appearance)
    kind.check(v)
    yaw = math.radians(v.facing)
    position = np.array(v.position)
    c, s = math.cos(yaw), math.sin(yaw)
    ox, oy, oz = v.safe_zone.offset
    centre = position + np.array([c * ox - s * oy, s * ox + c * oy, oz])
    return DeviceSpec(name=v.name, kind=kind.name, position=position, yaw=yaw, size=v.size,
                      appearance=appearance, mechanics=mechanics,
                      safe_zone=SafeZone(tuple(map(float, centre)), v.safe_zone.half_extents,
                                         yaw, outward=(c, s, 0.0)),   # open towards the room
                      light=light, placement={f.name: v[f.name] for f in kind.placement},
                      initial_state={key: state[key] for key in v.state})


def _check_light(v: Values, rooms: Sequence[Room]) -> str:
    by_name = {r.name: r for r in rooms}
    if v.light not in by_name:
        raise v.error("light", f"'light' names room '{v.light}', which is not in the home"
                               f"{did_you_mean(v.light, by_name)} (rooms: {', '.join(by_name)})")
    if by_name[v.light].light is None:
        raise v.error("light", f"room '{v.light}' has no light for this device to switch")
    return v.light


def read_map(v: Values, bounds, walls, furniture, devices) -> OccupancyMap:
    obstacles = [w.rect() for w in walls] + [f.rect() for f in furniture]
    obstacles += [r for r in (d.footprint() for d in devices.values()) if r is not None]
    return OccupancyMap.from_rects(bounds, obstacles, resolution=v.resolution,
                                   robot_radius=v.robot_radius)


# --------------------------------------------------------------------------------------------
# The tour
# --------------------------------------------------------------------------------------------

def read_stop(v: Values, devices: Mapping[str, DeviceSpec], grid: OccupancyMap) -> TourStop:
    if v.device not in devices:
        raise v.error("device", f"'device' names '{v.device}', which is not in the home"
                                f"{did_you_mean(v.device, devices)} "
                                f"(devices: {', '.join(devices)})")
    spec = devices[v.device]
    skills = tuple(v.skills) if v.skills is not None else tuple(spec.device_kind.default_skills)
    parking = pose_of(v.parking_pose)
    check_free(v, "parking_pose", parking, grid)
    to_device = spec.position[:2] - np.array([parking.x, parking.y])
    bearing = math.atan2(to_device[1], to_device[0])
    if abs(math.remainder(bearing - parking.theta, 2 * math.pi)) > math.radians(30):
        raise v.error("parking_pose", f"'parking_pose' must face the device (within 30°); the "
                                      f"device is at bearing {math.degrees(bearing):.0f}°")
    hint = np.array(v.hint)
    if not spec.safe_zone.contains_map(hint):
        raise v.error("hint", f"'hint' {hint.tolist()} lies outside device '{v.device}''s safe "
                              f"zone")
    poses = []
    for j, xyd in enumerate(v.practice_poses):
        pose = pose_of(xyd)
        dist = math.hypot(pose.x - spec.position[0], pose.y - spec.position[1])
        if dist < MIN_PRACTICE_DISTANCE:
            raise v.error("practice_poses", f"practice pose {j + 1} is {dist:.2f} m from the "
                                            f"device; it must be >= {MIN_PRACTICE_DISTANCE} m",
                          index=j)
        if not grid.is_free(pose.x, pose.y):
            raise v.error("practice_poses", f"practice pose {j + 1} ({pose.x:g}, {pose.y:g}) is "
                                            f"inside an obstacle or too close to one", index=j)
        poses.append(pose)
    return TourStop(v.device, (skills[0], skills[1]), parking, hint, tuple(poses))


def check_free(v: Values, key: str, pose: Pose2D, grid: OccupancyMap) -> None:
    if not grid.is_free(pose.x, pose.y):
        raise v.error(key, f"'{key}' ({pose.x:g}, {pose.y:g}) is inside an obstacle or too "
                           f"close to one (robot radius {grid.robot_radius:g} m)")
