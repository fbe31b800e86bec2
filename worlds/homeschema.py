"""The fields of a home file, declared once (:mod:`homeskills.schema`).

Each section of the file has a :class:`~homeskills.schema.Schema`; :data:`HOME` is the whole file.
A device entry is checked in two steps, because its fields depend on its kind:
:func:`device_schema` is :data:`DEVICE` plus the kind's ``placement`` keys (and ``light`` for
kinds that switch a room's light); its ``mechanics``, ``appearance`` and ``state`` are checked
by the kind's own schemas.
"""
from __future__ import annotations

from functools import lru_cache

from homeskills.schema import REQUIRED, Field, ListOf, Schema, Section, Vector

__all__ = ["HOME", "DEVICE", "device_schema", "FURNITURE_KINDS", "SURFACES", "FLOOR_TEXTURES",
           "LIGHT"]

FURNITURE_KINDS = ("cabinet", "counter", "table", "sofa", "bed", "shelf", "box")
SURFACES = ("wood", "paint", "fabric", "plastic", "metal", "tiles")
FLOOR_TEXTURES = ("wood", "tiles", "carpet")


def _rgb(default: tuple[float, float, float], what: str = "colour") -> Field:
    return Field("color", Vector(3), default, f"{what}, RGB in [0, 1]", low=0.0, high=1.0)


def _pose(name: str, what: str) -> Field:
    return Field(name, Vector(3), REQUIRED, f"{what}: [x, y, heading in degrees] in the map")


FLOOR = Schema([
    Field("texture", str, "wood", "procedural floor texture", choices=FLOOR_TEXTURES),
    _rgb((0.55, 0.38, 0.22)),
])

LIGHTING = Schema([
    Field("direction", Vector(3), (0.4, -0.3, 1.0), "direction towards the daylight (map)"),
    Field("ambient", float, 0.45, "ambient share of the daylight", low=0.0, high=1.5),
    Field("diffuse", float, 0.25, "diffuse share of the daylight", low=0.0, high=1.5),
    _rgb((1.0, 1.0, 1.0), "daylight colour"),
    Field("drift_degrees", float, 4.0, "std of the daylight direction's drift between captures "
          "(degrees)", low=0.0, high=45.0),
    Field("ambient_drift", float, 0.015, "std of the ambient level's drift between captures",
          low=0.0, high=0.2),
])

WALL = Schema([
    Field("from", Vector(2), REQUIRED, "start of the wall's centre line [x, y]"),
    Field("to", Vector(2), REQUIRED, "end of the wall's centre line [x, y]"),
    Field("height", float, 2.5, "height (m)", low=0.3, high=5.0),
    Field("thickness", float, 0.1, "thickness (m)", low=0.02, high=1.0),
    _rgb((0.9, 0.88, 0.82)),
])

LIGHT = Schema([
    Field("position", Vector(3), REQUIRED, "where the ceiling light hangs [x, y, z]"),
    Field("ambient", float, 0.3, "ambient light it adds when on", low=0.0, high=1.5),
    Field("diffuse", float, 0.3, "diffuse light it adds when on", low=0.0, high=1.5),
    _rgb((1.0, 0.93, 0.8), "light colour"),
])

ROOM = Schema([
    Field("name", str, REQUIRED, "the room's name (a switch's light: names it)"),
    Field("area", Vector(4), REQUIRED, "[x0, y0, x1, y1] of the room in the map"),
    Field("light", Section(LIGHT), None, "the room's ceiling light, if it has one"),
], name_key="name")

FURNITURE = Schema([
    Field("name", str, REQUIRED, "the piece's name"),
    Field("kind", str, REQUIRED, "what it is (its shape)", choices=FURNITURE_KINDS),
    Field("position", Vector(2), REQUIRED, "centre of its footprint [x, y]"),
    Field("facing", float, 0.0, "direction its front faces (degrees)", low=-360, high=360),
    Field("size", Vector(3), REQUIRED, "[width, depth, height] (m)", low=0.02, high=5.0),
    _rgb((0.6, 0.45, 0.3)),
    Field("surface", str, "wood", "procedural surface texture", choices=SURFACES),
], name_key="name")

SAFE_ZONE = Schema([
    Field("half_extents", Vector(3), REQUIRED, "half size of the box the tool may act in, "
          "along the device's normal, width and height (m)", low=0.01, high=2.0),
    Field("offset", Vector(3), (0.0, 0.0, 0.0), "the box's centre from the face centre, in the "
          "device frame (m)", low=-1.0, high=1.0),
])

DEVICE = Schema([
    Field("name", str, REQUIRED, "the device's name (tour stops and task trees use it)"),
    Field("kind", str, REQUIRED, "a registered device kind (python -m worlds.kinds lists them)"),
    Field("position", Vector(3), REQUIRED, "centre of the device's front face [x, y, z] (m)",
          low=-100.0, high=100.0),
    Field("facing", float, REQUIRED, "direction the face's normal points into the room "
          "(degrees)", low=-360, high=360),
    Field("size", Vector(2), REQUIRED, "[width, height] of the face (m)", low=0.01, high=1.5),
    Field("appearance", dict, {}, "the kind's appearance fields"),
    Field("mechanics", dict, {}, "the kind's mechanics fields"),
    Field("safe_zone", Section(SAFE_ZONE), REQUIRED, "the box the robot may act in"),
    Field("state", dict, {}, "the state the device starts in, in its kind's words"),
], name_key="name")

LIGHT_KEY = Field("light", str, REQUIRED, "the room whose ceiling light this device switches")

MAP = Schema([
    Field("resolution", float, 0.05, "cell size of the occupancy grid (m)", low=0.01, high=0.5),
    Field("robot_radius", float, 0.3, "the base's radius: how far its centre keeps from "
          "obstacles (m)", low=0.0, high=1.0),
])

ROBOT = Schema([_pose("start_pose", "where the robot starts")])

TOUR_STOP = Schema([
    Field("device", str, REQUIRED, "the device this stop shows"),
    Field("skills", ListOf(str, 2, 2), None, "the pair [B, B*] (default: the kind's pair)"),
    _pose("parking_pose", "where the user parked the robot, facing the device"),
    Field("hint", Vector(3), REQUIRED, "where the user pointed [x, y, z] (map)"),
    Field("practice_poses", ListOf(Vector(3), 1, 16), REQUIRED,
          "poses in the room the robot practises from, each [x, y, heading in degrees]"),
], name_key="device")

HOME = Schema([
    Field("name", str, None, "the home's name (default: the file's stem)"),
    Field("description", str, "", "one line about the home"),
    Field("bounds", Vector(4), REQUIRED, "[x0, y0, x1, y1]: the map's extent (m)"),
    Field("floor", Section(FLOOR), {}, "the floor's look"),
    Field("lighting", Section(LIGHTING), {}, "the daylight"),
    Field("walls", ListOf(Section(WALL), 1), REQUIRED, "wall segments"),
    Field("rooms", ListOf(Section(ROOM), 1), REQUIRED, "named areas, with their ceiling lights"),
    Field("furniture", ListOf(Section(FURNITURE)), (), "furniture that is not a device"),
    Field("devices", ListOf(dict, 1), REQUIRED, "the devices (their keys depend on the kind)"),
    Field("map", Section(MAP), {}, "the occupancy grid's settings"),
    Field("robot", Section(ROBOT), REQUIRED, "the robot"),
    Field("tour", ListOf(Section(TOUR_STOP), 1), REQUIRED, "the home tour, one stop per device"),
])


@lru_cache(maxsize=None)
def _device_schema(kind_class: type) -> Schema:
    extra = [LIGHT_KEY] if kind_class.controls_light else []
    return DEVICE.extended([*extra, *kind_class.placement])


def device_schema(kind) -> Schema:
    """The keys of a device entry of ``kind`` (a :class:`worlds.kinds.DeviceKind`)."""
    return _device_schema(type(kind))
