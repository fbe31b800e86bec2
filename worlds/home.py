"""Home files: read and validate a simulated home's YAML file into a :class:`Home`.

A home file (``worlds/homes/<name>.yaml``, or any path) holds the map bounds, floor, walls, rooms
with their ceiling lights, furniture, the devices, the daylight, the occupancy-map settings, the
robot's start pose and the home tour. :func:`load_home` checks the *whole* file before anything
is built, with the one schema mechanism (:mod:`homeskills.schema`): an unknown key, a missing
field, a wrong type or an out-of-range value raises one :class:`~homeskills.errors.ConfigError`
that names file, line, column, the section's path and what would be valid, for instance::

    aware_home.yaml:93:5: devices/orange_switch: unknown key 'facng' — did you mean 'facing'? (valid: ...)
    aware_home.yaml:90:5: devices/orange_switch: 'facing' must be a number, got string 'north'

The file's sections (every field, with its default and range: ``python -m worlds.kinds`` for the
device kinds, :mod:`worlds.homeschema` for the rest)::

    name, description                 optional; name defaults to the file's stem
    bounds: [x0, y0, x1, y1]          the map's extent
    floor: {texture: wood|tiles|carpet, color}
    lighting: {direction, ambient, diffuse, color, drift_degrees, ambient_drift}   daylight
    walls: [{from: [x, y], to: [x, y], height, thickness, color}, ...]
    rooms: [{name, area: [x0, y0, x1, y1], light: {position, ambient, diffuse, color}}, ...]
    furniture: [{name, kind, position: [x, y], facing, size: [w, d, h], color, surface}, ...]
    devices: [{name, kind, position: [x, y, z], facing, size: [w, h], appearance: {...},
               mechanics: {...}, safe_zone: {half_extents, offset}, state: {...},
               + the kind's own keys: light: ROOM (switches), housing, housing_offset (drawers)}]
    map: {resolution, robot_radius}   the occupancy grid is rasterised from walls, furniture
                                      and the devices' footprints (a drawer's dresser)
    robot: {start_pose: [x, y, heading]}
    tour: [{device, skills: [B, B*], parking_pose: [x, y, heading], hint: [x, y, z],
            practice_poses: [[x, y, heading], ...]}, ...]

A device's ``kind`` is a registered device kind (:mod:`worlds.kinds`, entry-point group
``homeskills.devices``); the kind declares its mechanics, appearance, extra keys, state and
default skill pair. Lengths in metres; angles in the file in **degrees**, in Python in radians;
colours RGB in [0, 1]. The dataclasses are in :mod:`worlds.homemodel`.
"""
from __future__ import annotations

from pathlib import Path

from homeskills.errors import ConfigError
from homeskills.located import load_located
from homeskills.plugins import did_you_mean
from homeskills.schema import At
from worlds.homemodel import (Daylight, DeviceSpec, Floor, Furniture, Home, RobotSpec, Room,
                              RoomLight, TourStop, Wall)
from worlds.homereader import (MIN_PRACTICE_DISTANCE, check_unique, pose_of, read_daylight,
                               read_device, read_floor, read_furniture, read_map, read_room,
                               read_stop, read_wall)
from worlds.homeschema import HOME

__all__ = ["Home", "DeviceSpec", "TourStop", "Wall", "Room", "RoomLight", "Furniture", "Floor",
           "Daylight", "RobotSpec", "load_home", "home_path", "HOMES_DIR",
           "MIN_PRACTICE_DISTANCE"]

HOMES_DIR = Path(__file__).resolve().parent / "homes"


def home_path(name_or_path: str | Path) -> Path:
    """``aware_home`` → ``worlds/homes/aware_home.yaml``; a path (anything with a directory
    separator or a .yaml / .yml ending, ``~`` expanded) is returned as is when the file exists.
    ConfigError (one line) for an unknown name or a missing file."""
    text = str(name_or_path)
    known = sorted(q.stem for q in HOMES_DIR.glob("*.yaml"))
    if isinstance(name_or_path, Path) or len(Path(text).parts) > 1 \
            or text.endswith((".yaml", ".yml")):
        path = Path(text).expanduser()
        if not path.exists():
            stem = path.name.rsplit(".", 1)[0]
            hint = f" — did you mean the shipped home '{stem}'?" if stem in known else ""
            raise ConfigError(f"{text}: no such home file{hint}")
        return path
    path = HOMES_DIR / f"{text}.yaml"
    if not path.exists():
        raise ConfigError(f"no home named '{text}'{did_you_mean(text, known)} "
                          f"(shipped: {', '.join(known)}; or give a path to a .yaml file)")
    return path


def _display(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def load_home(name_or_path: str | Path) -> Home:
    """Read and validate a home file (a name in ``worlds/homes/`` or a path) into a :class:`Home`.

    Raises :class:`ConfigError` (one line: file:line:column: where: what is wrong) on any
    problem.
    """
    path = home_path(name_or_path)
    shown = _display(path)
    data = load_located(path)
    if data is None:
        raise ConfigError("the file is empty", path=shown)
    top = HOME.validate(data, At(file=shown, line=1, column=1))
    name = top.name if top.name is not None else path.stem
    if not name or name[0] in ".-" or not all(c.isalnum() or c in "_.-" for c in name):
        raise top.error("name", f"'name' {name!r} may hold only letters, digits, '_', '-' and "
                                f"'.' (it names the store's and the evaluation's files)"
                        + ("" if "name" in data else
                           "; without a 'name' line it is the file's name: add one"))
    bounds = top.bounds
    if bounds[2] - bounds[0] < 1.0 or bounds[3] - bounds[1] < 1.0:
        raise top.error("bounds", "'bounds' [x0, y0, x1, y1] must span at least 1 m each way")
    walls = tuple(read_wall(v) for v in top.walls)
    check_unique(top.rooms, "name", "room")
    rooms = tuple(read_room(v) for v in top.rooms)
    check_unique(top.furniture, "name", "furniture")
    furniture = tuple(read_furniture(v) for v in top.furniture)
    devices: dict[str, DeviceSpec] = {}
    for i, raw in enumerate(top.devices):
        spec = read_device(raw, top.at("devices", i).inside(f"devices[{i + 1}]"), rooms)
        if spec.name in devices:
            raise top.error("devices", f"device '{spec.name}' is defined twice", index=i)
        devices[spec.name] = spec
    grid = read_map(top.map, bounds, walls, furniture, devices)
    start = pose_of(top.robot.start_pose)
    if not grid.is_free(start.x, start.y):
        raise top.robot.error("start_pose", f"'start_pose' ({start.x:g}, {start.y:g}) is inside "
                                            f"an obstacle or too close to one")
    check_unique(top.tour, "device", "tour stop for device")
    tour = [read_stop(v, devices, grid) for v in top.tour]
    return Home(name=name, path=path, description=top.description, bounds=bounds,
                floor=read_floor(top.floor), walls=walls, rooms=rooms, furniture=furniture,
                devices=devices, daylight=read_daylight(top.lighting), map=grid, tour=tour,
                robot=RobotSpec(start))
