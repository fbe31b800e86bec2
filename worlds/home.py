"""Home files: the dataclasses that describe a simulated home, and the validating YAML loader.

A home file (``worlds/homes/<name>.yaml``) holds the map bounds, floor, walls, rooms with their
ceiling lights, furniture, the devices, the daylight, the occupancy-map settings, the robot's
start pose and the home tour. :func:`load_home` checks the *whole* file before anything is
built: an unknown key, a missing field, a wrong type or an out-of-range value raises one
:class:`~homeskills.errors.ConfigError` whose message names file, line and key, for instance::

    aware_home.yaml:42: device 'orange_switch': unknown key 'colour' — did you mean 'color'? (valid: ...)

The file's sections (see ``worlds/homes/aware_home.yaml`` for a complete example)::

    name, description                 optional; name defaults to the file's stem
    bounds: [x0, y0, x1, y1]          the map's extent
    floor: {texture: wood|tiles|carpet, color}
    lighting: {direction, ambient, diffuse, color, drift_degrees, ambient_drift}   daylight
    walls: [{from: [x, y], to: [x, y], height, thickness, color}, ...]
    rooms: [{name, area: [x0, y0, x1, y1], light: {position, ambient, diffuse, color}}, ...]
    furniture: [{name, kind, position: [x, y], facing, size: [w, d, h], color, surface}, ...]
    devices: [{name, kind: toggle|rocker|drawer, position: [x, y, z], facing, size: [w, h],
               housing: [w, h, d] (drawers), housing_offset, light: ROOM (switches),
               appearance: {...}, mechanics: {...}, safe_zone: {half_extents, offset}, state}]
    map: {resolution, robot_radius}   the occupancy grid is rasterised from walls, furniture
                                      and drawer housings
    robot: {start_pose: [x, y, heading]}
    tour: [{device, skills: [B, B*], parking_pose: [x, y, heading], hint: [x, y, z],
            practice_poses: [[x, y, heading], ...]}, ...]

Conventions: lengths in metres; angles in the file in **degrees**, in Python in radians; colours
RGB in [0, 1]. A device's ``position`` is the centre of its front face (the plate front of a
switch, the front of the closed drawer) and ``facing`` the direction its face normal points into
the room. The device frame (:attr:`DeviceSpec.T_map_device`) has x along that normal, z up and
y = z × x; the device's body lies behind the face (x ≤ 0).
"""
from __future__ import annotations

import dataclasses
import importlib
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from homeskills.errors import ConfigError
from skills.api import SafeZone
from skills.params import REQUIRED, did_you_mean
from skills.robot import Pose2D
from skills.yamlsource import LocatedDict, LocatedList, load_located
from worlds.navigation import OccupancyMap, Rect

__all__ = ["Home", "DeviceSpec", "TourStop", "Wall", "Room", "RoomLight", "Furniture", "Floor",
           "Daylight", "RobotSpec", "load_home", "home_path", "HOMES_DIR", "DEVICE_KINDS",
           "DEFAULT_SKILLS"]

HOMES_DIR = Path(__file__).resolve().parent / "homes"
DEVICE_KINDS = ("toggle", "rocker", "drawer")
DEFAULT_SKILLS = {"toggle": ("light_switch.up", "light_switch.down"),
                  "rocker": ("rocker.on", "rocker.off"),
                  "drawer": ("drawer.open", "drawer.close")}
SWITCH_KINDS = ("toggle", "rocker")
FURNITURE_KINDS = ("cabinet", "counter", "table", "sofa", "bed", "shelf", "box")
SURFACES = ("wood", "paint", "fabric", "plastic", "metal", "tiles")
FLOOR_TEXTURES = ("wood", "tiles", "carpet")
MIN_PRACTICE_DISTANCE = 0.5

Vec3 = tuple[float, float, float]


# --------------------------------------------------------------------------------------------
# The home, as data
# --------------------------------------------------------------------------------------------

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
    """One device as the home file describes it (what the mechanics builder gets).

    ``size`` is (width, height) of the device's face: the switch plate, or the drawer front.
    ``housing`` is, for drawers, the (width, height, depth) of the dresser the drawer sits in:
    it stands on the floor, its front flush with the drawer front, centred on the drawer
    horizontally (shifted by ``housing_offset`` along the device's y). The scene builds the
    dresser around the device's own cabinet frame. ``appearance`` and ``mechanics`` are
    instances of the kind's dataclasses in ``worlds/devices/<kind>.py`` (a plain dict when the
    kind defines none). ``light`` names the room whose light a switch controls.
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
    housing: Vec3 | None = None
    initial_state: Mapping[str, Any] = field(default_factory=dict)
    housing_offset: float = 0.0    # drawers: lateral shift of the cabinet centre (device y)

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

    def footprint(self) -> Rect | None:
        """The floor area the device's housing occupies (None for wall-mounted devices)."""
        if self.housing is None:
            return None
        w, _, d = self.housing
        local = np.array([-d / 2, self.housing_offset, 0.0, 1.0])
        centre = self.T_map_device @ local
        return Rect((float(centre[0]), float(centre[1])), (d / 2, w / 2), self.yaw)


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


# --------------------------------------------------------------------------------------------
# Reading with precise errors
# --------------------------------------------------------------------------------------------

def _type_name(value: Any) -> str:
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, (int, float)):
        return "number"
    if isinstance(value, str):
        return "string"
    if isinstance(value, list):
        return "list"
    if isinstance(value, dict):
        return "mapping"
    return "nothing" if value is None else type(value).__name__


class _Section:
    """One mapping of the file, checked for unknown and missing keys; typed getters that raise
    ConfigErrors naming file, line, the section (``what``) and the key."""

    def __init__(self, value: Any, what: str, path: str, line: int | None,
                 allowed: Sequence[str], required: Sequence[str] = ()):
        self.what, self.path = what, path
        if not isinstance(value, dict):
            raise ConfigError(f"{what} must be a mapping, got {_type_name(value)} {value!r}",
                              path=path, line=line)
        self.data = value
        self.line = value.line if isinstance(value, LocatedDict) else line
        for key in value:
            if key not in allowed:
                raise ConfigError(f"{what}: unknown key '{key}'{did_you_mean(str(key), allowed)}"
                                  f" (valid: {', '.join(allowed)})", path=path,
                                  line=self.line_of(key), key=str(key))
        for key in required:
            if key not in value:
                raise ConfigError(f"{what}: missing field '{key}'", path=path, line=self.line,
                                  key=key)

    def line_of(self, key: str) -> int | None:
        if isinstance(self.data, LocatedDict) and key in self.data.key_lines:
            return self.data.key_lines[key][0]
        return self.line

    def error(self, key: str, message: str) -> ConfigError:
        return ConfigError(f"{self.what}: {message}", path=self.path, line=self.line_of(key),
                           key=key)

    def has(self, key: str) -> bool:
        return key in self.data

    def raw(self, key: str, default: Any = REQUIRED) -> Any:
        if key not in self.data:
            if default is REQUIRED:
                raise ConfigError(f"{self.what}: missing field '{key}'", path=self.path,
                                  line=self.line, key=key)
            return default
        return self.data[key]

    def number(self, key: str, default: Any = REQUIRED, *, low: float | None = None,
               high: float | None = None) -> float:
        value = self.raw(key, default)
        if key not in self.data:
            return value
        return self._check_number(key, value, low, high, f"'{key}'")

    def _check_number(self, key: str, value: Any, low, high, label: str) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(key, f"{label} must be a number, got {_type_name(value)} {value!r}")
        if not math.isfinite(value):
            raise self.error(key, f"{label} must be a finite number, got {value!r}")
        if (low is not None and value < low) or (high is not None and value > high):
            raise self.error(key, f"{label} must be {_range_text(low, high)}, got {value!r}")
        return float(value)

    def vector(self, key: str, n: int, default: Any = REQUIRED, *, low: float | None = None,
               high: float | None = None) -> tuple[float, ...]:
        value = self.raw(key, default)
        if key not in self.data:
            return value
        return self._check_vector(key, value, n, low, high)

    def _check_vector(self, key: str, value: Any, n: int, low, high,
                      label: str | None = None) -> tuple[float, ...]:
        label = label or f"'{key}'"
        if not isinstance(value, list) or len(value) != n:
            got = f"{len(value)} items" if isinstance(value, list) else \
                f"{_type_name(value)} {value!r}"
            raise self.error(key, f"{label} must be a list of {n} numbers, got {got}")
        return tuple(self._check_number(key, v, low, high, f"{label} item {i + 1}")
                     for i, v in enumerate(value))

    def pose(self, key: str, default: Any = REQUIRED) -> Pose2D:
        """``[x, y, heading_degrees]`` → Pose2D (radians)."""
        value = self.raw(key, default)
        if key not in self.data:
            return value
        return self.pose_from(key, value)

    def pose_from(self, key: str, value: Any, label: str | None = None) -> Pose2D:
        x, y, deg = self._check_vector(key, value, 3, None, None,
                                       label or f"'{key}' ([x, y, heading in degrees])")
        return Pose2D(x, y, math.radians(deg))

    def text(self, key: str, default: Any = REQUIRED, *,
             choices: Sequence[str] | None = None) -> str:
        value = self.raw(key, default)
        if key not in self.data:
            return value
        if not isinstance(value, str):
            raise self.error(key, f"'{key}' must be a string, got {_type_name(value)} {value!r}")
        if choices is not None and value not in choices:
            raise self.error(key, f"'{key}' must be one of {', '.join(choices)}, got '{value}'"
                                  f"{did_you_mean(value, choices)}")
        return value

    def items(self, key: str, default: Any = REQUIRED, *, min_items: int = 0,
              max_items: int | None = None) -> list[tuple[Any, int | None]]:
        """A list value as (item, line) pairs."""
        value = self.raw(key, default)
        if key not in self.data:
            return [(v, self.line) for v in value]
        if not isinstance(value, list):
            raise self.error(key, f"'{key}' must be a list, got {_type_name(value)} {value!r}")
        if len(value) < min_items or (max_items is not None and len(value) > max_items):
            want = f"{min_items}" if max_items == min_items else \
                f"{min_items} to {max_items}" if max_items is not None else f"at least {min_items}"
            raise self.error(key, f"'{key}' must hold {want} items, got {len(value)}")
        lines = value.item_lines if isinstance(value, LocatedList) else [None] * len(value)
        return [(v, (ln[0] if ln else self.line_of(key))) for v, ln in zip(value, lines)]

    def section(self, key: str, what: str, allowed: Sequence[str],
                required: Sequence[str] = (), default: Any = REQUIRED) -> "_Section":
        value = self.raw(key, default)
        if key not in self.data:
            value = LocatedDict(value)
            value.line, value.column, value.key_lines = self.line or 0, 0, {}
        return _Section(value, what, self.path, self.line_of(key), allowed, required)


def _range_text(low: float | None, high: float | None) -> str:
    if low is not None and high is not None:
        return f"between {low:g} and {high:g}"
    return f">= {low:g}" if low is not None else f"<= {high:g}"


# --------------------------------------------------------------------------------------------
# Kind-specific mechanics / appearance dataclasses (defined in worlds/devices/<kind>.py)
# --------------------------------------------------------------------------------------------

def kind_dataclass(kind: str, part: str) -> type | None:
    """The dataclass ``<Kind><Part>`` (e.g. ``DrawerMechanics``) of ``worlds.devices.<kind>``,
    or None when that module or class does not exist."""
    module_name = f"worlds.devices.{kind}"
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name in (module_name, "worlds.devices"):
            return None
        raise
    cls = getattr(module, f"{kind.capitalize()}{part.capitalize()}", None)
    return cls if cls is not None and dataclasses.is_dataclass(cls) else None


def _read_kind_section(sec: _Section, key: str, kind: str, part: str) -> Any:
    cls = kind_dataclass(kind, part)
    value = sec.raw(key, {})
    if cls is None:
        if not isinstance(value, dict):
            raise sec.error(key, f"'{key}' must be a mapping, got {_type_name(value)}")
        return dict(value)
    fields = [f for f in dataclasses.fields(cls) if f.init]
    names = [f.name for f in fields]
    sub = sec.section(key, f"{sec.what} {key}", names, default={})
    hints = typing.get_type_hints(cls)
    values = {}
    for f in fields:
        if not sub.has(f.name):
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
                raise ConfigError(f"{sub.what}: missing field '{f.name}'", path=sub.path,
                                  line=sub.line, key=f.name)
            continue
        values[f.name] = _read_typed(sub, f.name, hints.get(f.name, Any), f.metadata)
    try:
        return cls(**values)
    except (ValueError, TypeError) as exc:
        raise ConfigError(f"{sub.what}: {exc}", path=sub.path, line=sub.line) from None


def _read_typed(sec: _Section, key: str, hint: Any, meta: Mapping[str, Any]) -> Any:
    low, high, choices = meta.get("low"), meta.get("high"), meta.get("choices")
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    value = sec.data[key]
    if hint is float:
        return sec.number(key, low=low, high=high)
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise sec.error(key, f"'{key}' must be an integer, got {_type_name(value)} {value!r}")
        return int(sec.number(key, low=low, high=high))
    if hint is bool:
        if not isinstance(value, bool):
            raise sec.error(key, f"'{key}' must be true or false, got {_type_name(value)} "
                                 f"{value!r}")
        return value
    if hint is str or origin is typing.Literal:
        options = choices or (args if origin is typing.Literal else None)
        return sec.text(key, choices=options)
    if origin is tuple and args:
        n = len(args) if args[-1] is not Ellipsis else len(value) if isinstance(value, list) else 0
        return sec.vector(key, n, low=low, high=high)
    return value


# --------------------------------------------------------------------------------------------
# The loader
# --------------------------------------------------------------------------------------------

def home_path(name_or_path: str | Path) -> Path:
    """``aware_home`` → ``worlds/homes/aware_home.yaml``; a path is returned as is."""
    text = str(name_or_path)
    if "/" in text or text.endswith((".yaml", ".yml")):
        return Path(text)
    path = HOMES_DIR / f"{text}.yaml"
    if not path.exists():
        known = sorted(q.stem for q in HOMES_DIR.glob("*.yaml"))
        raise ConfigError(f"no home named '{text}'{did_you_mean(text, known)} "
                          f"(shipped: {', '.join(known)}; or give a path to a .yaml file)")
    return path


def _display(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


_TOP_KEYS = ("name", "description", "bounds", "floor", "lighting", "walls", "rooms",
             "furniture", "devices", "map", "robot", "tour")


def load_home(name_or_path: str | Path) -> Home:
    """Read and validate a home file (a name in ``worlds/homes/`` or a path) into a :class:`Home`.

    Raises :class:`ConfigError` (one line: file:line: what is wrong) on any problem.
    """
    path = home_path(name_or_path)
    shown = _display(path)
    data = load_located(path)
    if data is None:
        raise ConfigError("the file is empty", path=shown)
    top = _Section(data, "home", shown, 1, _TOP_KEYS,
                   required=("bounds", "walls", "rooms", "devices", "robot", "tour"))
    name = top.text("name", path.stem)
    bounds = top.vector("bounds", 4)
    if bounds[2] - bounds[0] < 1.0 or bounds[3] - bounds[1] < 1.0:
        raise top.error("bounds", "'bounds' [x0, y0, x1, y1] must span at least 1 m each way")

    floor = _read_floor(top)
    daylight = _read_daylight(top)
    walls = tuple(_read_wall(top, v, ln, i) for i, (v, ln) in
                  enumerate(top.items("walls", min_items=1)))
    rooms = tuple(_read_room(top, v, ln, i) for i, (v, ln) in
                  enumerate(top.items("rooms", min_items=1)))
    _unique(top, "rooms", [r.name for r in rooms], "room")
    furniture = tuple(_read_furniture(top, v, ln, i) for i, (v, ln) in
                      enumerate(top.items("furniture", [])))
    _unique(top, "furniture", [f.name for f in furniture], "furniture")

    device_items = top.items("devices", min_items=1)
    devices: dict[str, DeviceSpec] = {}
    for i, (v, ln) in enumerate(device_items):
        spec = _read_device(top, v, ln, i, rooms)
        if spec.name in devices:
            raise ConfigError(f"device '{spec.name}' is defined twice", path=shown, line=ln,
                              key="name")
        devices[spec.name] = spec

    grid = _read_map(top, bounds, walls, furniture, devices)
    robot_sec = top.section("robot", "robot", ("start_pose",), required=("start_pose",))
    start = robot_sec.pose("start_pose")
    if not grid.is_free(start.x, start.y):
        raise robot_sec.error("start_pose", f"'start_pose' ({start.x:g}, {start.y:g}) is inside "
                                            f"an obstacle or too close to one")
    tour = [_read_stop(top, v, ln, i, devices, grid) for i, (v, ln) in
            enumerate(top.items("tour", min_items=1))]
    _unique(top, "tour", [s.device for s in tour], "tour stop for device")
    return Home(name=name, path=path, description=top.text("description", ""), bounds=bounds,
                floor=floor, walls=walls, rooms=rooms, furniture=furniture, devices=devices,
                daylight=daylight, map=grid, tour=tour, robot=RobotSpec(start))


def _unique(top: _Section, key: str, names: list[str], what: str) -> None:
    seen = set()
    for n in names:
        if n in seen:
            raise top.error(key, f"{what} '{n}' appears twice")
        seen.add(n)


def _read_floor(top: _Section) -> Floor:
    sec = top.section("floor", "floor", ("texture", "color"), default={})
    return Floor(sec.text("texture", "wood", choices=FLOOR_TEXTURES),
                 sec.vector("color", 3, (0.55, 0.38, 0.22), low=0, high=1))


def _read_daylight(top: _Section) -> Daylight:
    sec = top.section("lighting", "lighting", ("direction", "ambient", "diffuse", "color",
                                               "drift_degrees", "ambient_drift"), default={})
    direction = sec.vector("direction", 3, (0.4, -0.3, 1.0))
    if np.linalg.norm(direction) < 1e-6:
        raise sec.error("direction", "'direction' must not be the zero vector")
    return Daylight(direction=direction,
                    ambient=sec.number("ambient", 0.45, low=0.0, high=1.5),
                    diffuse=sec.number("diffuse", 0.25, low=0.0, high=1.5),
                    color=sec.vector("color", 3, (1.0, 1.0, 1.0), low=0, high=1),
                    drift_degrees=sec.number("drift_degrees", 4.0, low=0.0, high=45.0),
                    ambient_drift=sec.number("ambient_drift", 0.015, low=0.0, high=0.2))


def _read_wall(top: _Section, value: Any, line: int | None, i: int) -> Wall:
    sec = _Section(value, f"wall {i + 1}", top.path, line,
                   ("from", "to", "height", "thickness", "color"), required=("from", "to"))
    start, end = sec.vector("from", 2), sec.vector("to", 2)
    if math.dist(start, end) < 0.05:
        raise sec.error("to", "a wall must be at least 5 cm long")
    return Wall(start, end, sec.number("height", 2.5, low=0.3, high=5.0),
                sec.number("thickness", 0.1, low=0.02, high=1.0),
                sec.vector("color", 3, (0.9, 0.88, 0.82), low=0, high=1))


def _read_room(top: _Section, value: Any, line: int | None, i: int) -> Room:
    name = value.get("name", f"#{i + 1}") if isinstance(value, dict) else f"#{i + 1}"
    sec = _Section(value, f"room '{name}'", top.path, line, ("name", "area", "light"),
                   required=("name", "area"))
    name = sec.text("name")
    x0, y0, x1, y1 = sec.vector("area", 4)
    if x1 <= x0 or y1 <= y0:
        raise sec.error("area", "'area' must be [x0, y0, x1, y1] with x1 > x0 and y1 > y0")
    light = None
    if sec.has("light"):
        lsec = sec.section("light", f"room '{name}' light",
                           ("position", "ambient", "diffuse", "color"), required=("position",))
        light = RoomLight(lsec.vector("position", 3),
                          lsec.number("ambient", 0.3, low=0.0, high=1.5),
                          lsec.number("diffuse", 0.3, low=0.0, high=1.5),
                          lsec.vector("color", 3, (1.0, 0.93, 0.8), low=0, high=1))
    return Room(name, (x0, y0, x1, y1), light)


def _read_furniture(top: _Section, value: Any, line: int | None, i: int) -> Furniture:
    name = value.get("name", f"#{i + 1}") if isinstance(value, dict) else f"#{i + 1}"
    sec = _Section(value, f"furniture '{name}'", top.path, line,
                   ("name", "kind", "position", "facing", "size", "color", "surface"),
                   required=("name", "kind", "position", "size"))
    return Furniture(name=sec.text("name"), kind=sec.text("kind", choices=FURNITURE_KINDS),
                     position=sec.vector("position", 2),
                     yaw=math.radians(sec.number("facing", 0.0, low=-360, high=360)),
                     size=sec.vector("size", 3, low=0.02, high=5.0),
                     color=sec.vector("color", 3, (0.6, 0.45, 0.3), low=0, high=1),
                     surface=sec.text("surface", "wood", choices=SURFACES))


_DEVICE_KEYS = ("name", "kind", "position", "facing", "size", "housing", "housing_offset",
                "appearance", "mechanics", "safe_zone", "light", "state")


def _read_device(top: _Section, value: Any, line: int | None, i: int,
                 rooms: Sequence[Room]) -> DeviceSpec:
    name = value.get("name", f"#{i + 1}") if isinstance(value, dict) else f"#{i + 1}"
    what = f"device '{name}'"
    sec = _Section(value, what, top.path, line, _DEVICE_KEYS,
                   required=("name", "kind", "position", "facing", "size", "safe_zone"))
    name = sec.text("name")
    kind = sec.text("kind", choices=DEVICE_KINDS)
    position = np.array(sec.vector("position", 3, low=-100, high=100))
    if not 0.05 <= position[2] <= 2.5:
        raise sec.error("position", f"'position' height must be between 0.05 and 2.5 m, "
                                    f"got {position[2]:g}")
    yaw = math.radians(sec.number("facing", low=-360, high=360))
    size = sec.vector("size", 2, low=0.01, high=1.5)
    housing = None
    if kind == "drawer":
        housing = sec.vector("housing", 3, low=0.05, high=3.0)
        if housing[0] < size[0] or housing[1] < size[1]:
            raise sec.error("housing", "'housing' must be at least as wide and tall as the "
                                       "drawer front ('size')")
        if position[2] - size[1] / 2 < 0.02 or position[2] + size[1] / 2 > housing[1] - 0.02:
            raise sec.error("position", f"the drawer front (height {position[2]:g} m) must lie "
                                        f"inside its housing, 0 to {housing[1]:g} m high")
    elif sec.has("housing"):
        raise sec.error("housing", f"'housing' is only for drawers, not for a {kind}")
    light = None
    if kind in SWITCH_KINDS:
        light = sec.text("light")
        by_name = {r.name: r for r in rooms}
        if light not in by_name:
            raise sec.error("light", f"'light' names room '{light}', which is not in the home"
                                     f"{did_you_mean(light, by_name)} (rooms: {', '.join(by_name)})")
        if by_name[light].light is None:
            raise sec.error("light", f"room '{light}' has no light for this switch to control")
    elif sec.has("light"):
        raise sec.error("light", f"'light' is only for switches, not for a {kind}")
    zsec = sec.section("safe_zone", f"{what} safe_zone", ("half_extents", "offset"),
                       required=("half_extents",))
    half = zsec.vector("half_extents", 3, low=0.01, high=2.0)
    offset = np.array(zsec.vector("offset", 3, (0.0, 0.0, 0.0), low=-1.0, high=1.0))
    c, s = math.cos(yaw), math.sin(yaw)
    centre = position + np.array([c * offset[0] - s * offset[1], s * offset[0] + c * offset[1],
                                  offset[2]])
    state = sec.raw("state", {})
    if not isinstance(state, dict):
        raise sec.error("state", f"'state' must be a mapping, got {_type_name(state)}")
    return DeviceSpec(name=name, kind=kind, position=position, yaw=yaw, size=size,
                      appearance=_read_kind_section(sec, "appearance", kind, "appearance"),
                      mechanics=_read_kind_section(sec, "mechanics", kind, "mechanics"),
                      safe_zone=SafeZone(tuple(map(float, centre)), half, yaw), light=light,
                      housing=housing, initial_state=dict(state),
                      housing_offset=sec.number("housing_offset", 0.0, low=-1.5, high=1.5))


def _read_map(top: _Section, bounds, walls, furniture, devices) -> OccupancyMap:
    sec = top.section("map", "map", ("resolution", "robot_radius"), default={})
    obstacles = [w.rect() for w in walls] + [f.rect() for f in furniture]
    obstacles += [r for r in (d.footprint() for d in devices.values()) if r is not None]
    return OccupancyMap.from_rects(bounds, obstacles,
                                   resolution=sec.number("resolution", 0.05, low=0.01, high=0.5),
                                   robot_radius=sec.number("robot_radius", 0.3, low=0.0,
                                                           high=1.0))


def _read_stop(top: _Section, value: Any, line: int | None, i: int,
               devices: Mapping[str, DeviceSpec], grid: OccupancyMap) -> TourStop:
    name = value.get("device", f"#{i + 1}") if isinstance(value, dict) else f"#{i + 1}"
    sec = _Section(value, f"tour stop '{name}'", top.path, line,
                   ("device", "skills", "parking_pose", "hint", "practice_poses"),
                   required=("device", "parking_pose", "hint", "practice_poses"))
    device = sec.text("device")
    if device not in devices:
        raise sec.error("device", f"'device' names '{device}', which is not in the home"
                                  f"{did_you_mean(device, devices)} (devices: {', '.join(devices)})")
    spec = devices[device]
    skills = DEFAULT_SKILLS[spec.kind]
    if sec.has("skills"):
        raw = sec.raw("skills")
        if (not isinstance(raw, list) or len(raw) != 2
                or not all(isinstance(s, str) and "." in s for s in raw)):
            raise sec.error("skills", f"'skills' must be a pair of skill names like "
                                      f"[{', '.join(skills)}], got {raw!r}")
        skills = (raw[0], raw[1])
    parking = sec.pose("parking_pose")
    _check_free(sec, "parking_pose", parking, grid)
    to_device = spec.position[:2] - np.array([parking.x, parking.y])
    bearing = math.atan2(to_device[1], to_device[0])
    if abs(math.remainder(bearing - parking.theta, 2 * math.pi)) > math.radians(30):
        raise sec.error("parking_pose", f"'parking_pose' must face the device (within 30°); "
                                        f"the device is at bearing "
                                        f"{math.degrees(bearing):.0f}°")
    hint = np.array(sec.vector("hint", 3))
    if not spec.safe_zone.contains_map(hint):
        raise sec.error("hint", f"'hint' {hint.tolist()} lies outside device '{device}''s "
                                f"safe zone")
    poses = []
    for j, (v, ln) in enumerate(sec.items("practice_poses", min_items=1, max_items=16)):
        pose = sec.pose_from("practice_poses", v, f"practice pose {j + 1}")
        dist = math.hypot(pose.x - spec.position[0], pose.y - spec.position[1])
        if dist < MIN_PRACTICE_DISTANCE:
            raise ConfigError(f"{sec.what}: practice pose {j + 1} is {dist:.2f} m from the "
                              f"device; it must be >= {MIN_PRACTICE_DISTANCE} m",
                              path=sec.path, line=ln, key="practice_poses")
        if not grid.is_free(pose.x, pose.y):
            raise ConfigError(f"{sec.what}: practice pose {j + 1} ({pose.x:g}, {pose.y:g}) is "
                              f"inside an obstacle or too close to one", path=sec.path, line=ln,
                              key="practice_poses")
        poses.append(pose)
    return TourStop(device, skills, parking, hint, tuple(poses))


def _check_free(sec: _Section, key: str, pose: Pose2D, grid: OccupancyMap) -> None:
    if not grid.is_free(pose.x, pose.y):
        raise sec.error(key, f"'{key}' ({pose.x:g}, {pose.y:g}) is inside an obstacle or too "
                             f"close to one (robot radius {grid.robot_radius:g} m)")
