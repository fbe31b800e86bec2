"""Robots as plugins: the entry-point group ``homeskills.robots``.

A robot plugin is a :class:`RobotPlugin` subclass: a name, a one-line summary, its declared
settings (``parameters``, read from ``--robot-config FILE``) and :meth:`RobotPlugin.open`, a
factory that connects to the robot and returns a :class:`RobotHandle` — the ``skills.Robot``
object, how long one control tick lasts in robot time and whether the robot's clock runs on its
own (a real robot: the executive sleeps to keep the tick period) or advances only when the robot
is stepped (a simulator). The simulated home is registered the same way
(``sim = executive.wiring:SimulatedHome``)::

    [project.entry-points."homeskills.robots"]
    myrobot = "my_package.robot:MyRobotPlugin"
"""
from __future__ import annotations

import inspect
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, ClassVar, Mapping, Sequence

from homeskills.errors import ConfigError
from homeskills.plugins import GROUPS, PluginRegistry, describe_object, did_you_mean
from skills.params import Param

__all__ = ["RobotPlugin", "RobotHandle", "RobotRegistry", "DEFAULT_ROBOT", "load_robot_config",
           "robot_settings", "open_robot"]

DEFAULT_ROBOT = "sim"
"""The robot every command uses unless ``--robot`` names another: the simulated home."""


@dataclass
class RobotHandle:
    """What a robot plugin opened.

    ``tick_period``: seconds of robot time one control tick lasts (one ``yield`` of a motion);
    ``realtime``: the robot's clock runs by itself, so the executive sleeps to keep the period
    (False for a simulator, whose clock advances as its motions step it); ``world``: the
    simulator's ground truth and device-state control, which only a simulator has (the
    evaluation needs it); ``close``: disconnects (and stops the robot).
    """

    robot: Any
    tick_period: float
    realtime: bool
    world: Any = None
    close: Callable[[], None] = field(default=lambda: None)


class RobotPlugin(ABC):
    """Base of every robot plugin.

    ``name`` is the plugin's entry-point name (what ``--robot`` takes), ``summary`` one line for
    listings, ``parameters`` the settings its ``--robot-config`` file may hold, and
    ``ground_truth`` whether :meth:`open` gives a ``world`` that can tell and set device states
    (only a simulator can; ``evaluate`` needs it).
    """

    name: ClassVar[str] = ""
    summary: ClassVar[str] = ""
    parameters: ClassVar[Sequence[Param]] = ()
    ground_truth: ClassVar[bool] = False

    @classmethod
    def check_settings(cls, settings: Mapping[str, Any]) -> dict[str, str]:
        """Problems beyond each parameter's type and range, by setting name ("must be 3
        numbers"); each is reported at that setting's line in the file. Default: none."""
        return {}

    @abstractmethod
    def open(self, home: Any, *, seed: int, image_size: tuple[int, int],
             config: Mapping[str, Any]) -> RobotHandle:
        """Connect to the robot of ``home``. ``config`` holds every declared parameter (the
        file's values, defaults filled in); ``image_size`` is (width, height) of the head
        camera's images the store expects; ``seed`` seeds every random choice the robot makes."""


class RobotRegistry(PluginRegistry[type[RobotPlugin]]):
    """The robot plugins installed in this process, by name."""

    kind = "robot"
    group = GROUPS["robots"]

    def problems(self, obj: Any) -> list[tuple[str, str]]:
        if not (inspect.isclass(obj) and issubclass(obj, RobotPlugin)):
            return [("a subclass of executive.robots.RobotPlugin", describe_object(obj))]
        problems = []
        if inspect.isabstract(obj):
            problems.append(("open() implemented", "an abstract class"))
        if not isinstance(obj.name, str) or not obj.name.strip():
            problems.append(("a non-empty string class attribute 'name'", repr(obj.name)))
        params = obj.parameters
        if not (isinstance(params, Sequence) and all(isinstance(p, Param) for p in params)):
            problems.append(("'parameters' as a sequence of skills.Param", repr(params)[:120]))
        return problems


def load_robot_config(path: str | Path, plugin: type[RobotPlugin]) -> dict[str, Any]:
    """The settings of ``plugin`` from a YAML (``.yaml``/``.yml``) or TOML (``.toml``) file,
    checked against its declared parameters; defaults fill in what the file leaves out.

    A mistake is a ``ConfigError`` naming ``file:line:column`` and what would be valid."""
    path = Path(path)
    if path.suffix.lower() == ".toml":
        given, where = _read_toml(path)
    else:
        given, where = _read_yaml(path)
    return robot_settings(plugin, given, path=str(path), where=where)


def robot_settings(plugin: type[RobotPlugin], given: Mapping[str, Any], *,
                   path: str | None = None,
                   where: Callable[[str | None], tuple[int | None, int | None]] | None = None
                   ) -> dict[str, Any]:
    """``given`` checked against ``plugin.parameters``, defaults filled in."""
    where = where or (lambda key: (None, None))
    owner = f"robot '{plugin.name}'"
    declared = {p.name: p for p in plugin.parameters}
    for key in given:
        if key not in declared:
            line, column = where(key)
            valid = ", ".join(declared) or "none"
            raise ConfigError(f"setting '{key}' is not known to {owner}"
                              f"{did_you_mean(key, declared)} (valid: {valid})",
                              path=path, line=line, column=column, key=str(key))
    values: dict[str, Any] = {}
    for name, param in declared.items():
        if name in given:
            try:
                values[name] = param.check(given[name])
            except ValueError as exc:
                line, column = where(name)
                raise ConfigError(f"setting '{name}' of {owner} {exc}", path=path, line=line,
                                  column=column, key=name) from None
        elif param.required:
            line, column = where(None)
            raise ConfigError(f"{owner} needs setting '{name}' ({param.describe()})",
                              path=path, line=line, column=column, key=name)
        else:
            values[name] = param.default
    for name, problem in plugin.check_settings(values).items():
        line, column = where(name if name in given else None)
        raise ConfigError(f"setting '{name}' of {owner} {problem}", path=path, line=line,
                          column=column, key=name)
    return values


def _read_yaml(path: Path):
    from skills.yamlsource import LocatedDict, load_located
    data = load_located(path)
    if data is None:
        data = LocatedDict()
        data.line, data.column, data.key_lines = 1, 1, {}
    if not isinstance(data, LocatedDict):
        raise ConfigError(f"a robot settings file holds a mapping of setting: value, found "
                          f"{type(data).__name__}", path=str(path), line=1, column=1)
    return dict(data), data.where


def _read_toml(path: Path):
    import tomllib
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError("file not found", path=str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"cannot read file: {exc}", path=str(path)) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"TOML syntax error: {exc}", path=str(path)) from None
    lines = text.splitlines()

    def where(key: str | None) -> tuple[int | None, int | None]:
        if key is None:
            return 1, 1
        for number, line in enumerate(lines, start=1):
            stripped = line.lstrip()
            if stripped.split("=", 1)[0].strip().strip('"\'') == key and "=" in stripped:
                return number, len(line) - len(stripped) + 1
        return None, None
    return data, where


def open_robot(name: str, home: Any, *, seed: int, image_size: tuple[int, int],
               config: str | Path | Mapping[str, Any] | None = None,
               registry: RobotRegistry | None = None) -> RobotHandle:
    """Find the robot plugin ``name``, check its settings (a file path or a mapping) and open
    it. ``PluginError`` when no such robot is installed (naming those that are)."""
    registry = registry if registry is not None else RobotRegistry.discover()
    plugin = registry.get(name)
    if isinstance(config, (str, Path)):
        settings = load_robot_config(config, plugin)
    else:
        settings = robot_settings(plugin, config or {})
    handle = plugin().open(home, seed=seed, image_size=tuple(image_size), config=settings)
    if not isinstance(handle, RobotHandle):
        raise ConfigError(f"robot plugin '{name}' returned {describe_object(handle)} from open(),"
                          f" expected an executive.robots.RobotHandle")
    return handle


def describe(registry: RobotRegistry) -> list[str]:
    """One block per installed robot (name, where from, summary, settings), then the broken."""
    lines = []
    for name, plugin in registry.items():
        lines.append(f"{name}  [{registry.source(name)}]  {plugin.summary}")
        lines += [f"    {p.describe()}" for p in plugin.parameters]
    lines += [f"BROKEN {b}" for b in registry.broken]
    return lines


def main(argv: list[str] | None = None) -> int:
    """``python -m executive.robots``: the installed robot plugins and their settings."""
    import argparse
    argparse.ArgumentParser(prog="python -m executive.robots",
                            description="List the installed robot plugins (entry-point group "
                                        "homeskills.robots) and the settings each takes in "
                                        "its --robot-config file.").parse_args(argv)
    registry = RobotRegistry.discover()
    for line in describe(registry):
        print(line)
    return 1 if registry.broken else 0


if __name__ == "__main__":     # run the imported module's main: its RobotPlugin is the one
    import sys                 # that plugins subclass, not this __main__ copy's
    from executive.robots import main as _main
    sys.exit(_main())
