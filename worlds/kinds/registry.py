"""Find the installed device kinds: the entry-point group ``homeskills.devices``.

Each entry point's name is the kind's name (what a home file writes as ``kind:``) and its value
``module:Class``, a :class:`~worlds.kinds.base.DeviceKind` subclass. homeskills registers its
toggle, rocker and drawer there exactly as a third-party package registers its own kinds. A kind
that cannot be used is kept in ``registry.broken`` with its reason and never stops the others.
"""
from __future__ import annotations

import contextlib
import inspect
import re
from typing import Any, Iterator

from homeskills.plugins import GROUPS, PluginRegistry, describe_object
from homeskills.schema import Schema
from worlds.kinds.base import DeviceKind

__all__ = ["DeviceKindRegistry", "kind_problems", "device_kind", "kinds", "use_kinds",
           "COMMON_KEYS"]

COMMON_KEYS = ("name", "kind", "position", "facing", "size", "appearance", "mechanics",
               "safe_zone", "state", "light")
"""The keys of a home file's device entry that every kind shares (a kind's ``placement`` may
not reuse them)."""

_NAME = re.compile(r"^[a-z][a-z0-9_]*$")


def kind_problems(cls: Any) -> list[tuple[str, str]]:
    """What is wrong with ``cls`` as a device kind on its own: ``[(expected, found), ...]``."""
    if not (inspect.isclass(cls) and issubclass(cls, DeviceKind)):
        return [("a subclass of worlds.kinds.DeviceKind", describe_object(cls))]
    problems: list[tuple[str, str]] = []
    name = getattr(cls, "name", "")
    if not (isinstance(name, str) and _NAME.match(name)):
        problems.append(("'name' as a lower-case identifier (what a home file writes as "
                         "kind:)", repr(name)))
    pair = getattr(cls, "default_skills", None)
    if not (isinstance(pair, tuple) and len(pair) == 2
            and all(isinstance(s, str) and s.strip() for s in pair)):
        problems.append(("'default_skills' as a pair of skill names", repr(pair)))
    for attr in ("mechanics", "appearance", "placement", "state"):
        schema = getattr(cls, attr, None)
        if not isinstance(schema, Schema):
            problems.append((f"'{attr}' as a homeskills.schema.Schema", repr(schema)[:80]))
        elif attr != "placement" and any(f.required for f in schema):
            problems.append((f"a default for every '{attr}' field",
                             f"required: {', '.join(f.name for f in schema if f.required)}"))
    placement = getattr(cls, "placement", None)
    if isinstance(placement, Schema):
        clash = [n for n in placement.names if n in COMMON_KEYS]
        if clash:
            problems.append(("'placement' keys other than the common device keys",
                             ", ".join(clash)))
    problems += _state_problems(cls)
    if cls.build is DeviceKind.build and not _is_body_path(getattr(cls, "body", "")):
        problems.append(("'body' as 'module:Class' (or an overridden build())",
                         repr(getattr(cls, "body", ""))))
    return problems


def _state_problems(cls: Any) -> list[tuple[str, str]]:
    states, schema = getattr(cls, "states", None), getattr(cls, "state", None)
    if not (isinstance(states, dict) and len(states) >= 2
            and all(isinstance(v, dict) and v for v in states.values())):
        return [("'states' as a mapping of at least 2 named states (B's start, then B*'s)",
                 repr(states)[:80])]
    if not isinstance(schema, Schema):
        return []
    problems = []
    for label, state in states.items():
        unknown = [k for k in state if k not in schema]
        if unknown:
            problems.append((f"state '{label}' in the 'state' schema's fields "
                             f"({', '.join(schema.names) or 'none'})",
                             f"unknown {', '.join(unknown)}"))
            continue
        try:
            schema.validate(state)
        except Exception as exc:                # a ConfigError, worded for a file
            problems.append((f"state '{label}' valid for the 'state' schema", str(exc)))
    return problems


def _is_body_path(text: Any) -> bool:
    return isinstance(text, str) and re.match(r"^[\w.]+:[\w.]+$", text) is not None


class DeviceKindRegistry(PluginRegistry):
    """The device kinds available to this process, by name.

    ``DeviceKindRegistry.discover()`` reads the installed entry points;
    ``DeviceKindRegistry(eps)`` uses the entry points given (tests fake a package this way).
    :meth:`kind` returns the one instance of a kind this registry hands out.
    """

    kind = "device kind"
    group = GROUPS["devices"]

    def problems(self, obj: Any) -> list[tuple[str, str]]:
        return kind_problems(obj)

    def _after_loading(self) -> None:
        self._instances: dict[str, DeviceKind] = {}

    def device_kind(self, name: str) -> DeviceKind:
        """The kind registered as ``name`` (``PluginError`` with a did-you-mean, or the reason
        it is broken, when there is none)."""
        if name not in self._instances:
            self._instances[name] = self.get(name)()
        return self._instances[name]


_active: DeviceKindRegistry | None = None


def kinds() -> DeviceKindRegistry:
    """The process's device kinds: the installed entry points, discovered on first use."""
    global _active
    if _active is None:
        _active = DeviceKindRegistry.discover()
    return _active


def device_kind(name: str) -> DeviceKind:
    """The registered device kind ``name`` (``PluginError`` naming what exists if none)."""
    return kinds().device_kind(name)


@contextlib.contextmanager
def use_kinds(registry: DeviceKindRegistry) -> Iterator[DeviceKindRegistry]:
    """Make ``registry`` the process's device kinds for a while (tests, or a package that is
    not installed): ``with use_kinds(DeviceKindRegistry(entry_points)): ...``."""
    global _active
    saved, _active = _active, registry
    try:
        yield registry
    finally:
        _active = saved
