"""Simulated devices whose success depends physically on where a finger or gripper acts.

:func:`build_device` turns a home file's ``DeviceSpec`` into pybullet bodies the way the device's
kind says (:mod:`worlds.kinds`): it validates ``mechanics`` and ``appearance`` against the kind's
schemas and calls the kind's ``build``. The built-in bodies: :class:`ToggleSwitch`,
:class:`RockerSwitch`, :class:`Drawer`.

``spec.size`` is ``(width, height)`` of the device's face in metres: the wall plate of a switch,
the drawer's front.
"""
from __future__ import annotations

import dataclasses
import types
from typing import Any

import numpy as np

from homeskills.errors import ConfigError
from homeskills.plugins import PluginError
from homeskills.schema import At
from worlds.devices.base import Device
from worlds.devices.drawer import Drawer
from worlds.devices.rocker import RockerSwitch
from worlds.devices.toggle import ToggleSwitch

__all__ = ["Device", "build_device", "ToggleSwitch", "RockerSwitch", "Drawer"]


def build_device(client: int, spec: Any, T_map_device: np.ndarray, *, kind: Any = None
                 ) -> Device:
    """Create the bodies of device ``spec`` (a ``worlds.home.DeviceSpec``, or anything with
    ``name``, ``kind``, ``size`` and optional ``mechanics`` / ``appearance`` mappings) at
    ``T_map_device``: origin at the centre of the device's face, +x the face normal into the
    room, z up. ``kind`` (a DeviceKind) overrides the registered kind named ``spec.kind``. A
    bad kind, size or field is a ConfigError naming the device."""
    from worlds.kinds import device_kind
    where = At(path=f"devices/{spec.name}")
    if kind is None:
        try:
            kind = device_kind(spec.kind)
        except PluginError as exc:
            raise ConfigError(f"devices/{spec.name}: {exc}", key="kind") from None
    size = tuple(float(v) for v in spec.size)
    if len(size) < 2 or min(size[:2]) <= 0:
        raise where.error(f"'size' must be (width, height) > 0 in metres, got {spec.size}",
                          "size")
    mechanics = kind.mechanics.validate(getattr(spec, "mechanics", None),
                                        where.inside("mechanics"))
    appearance = kind.appearance.validate(getattr(spec, "appearance", None),
                                          where.inside("appearance"))
    checked = _with(spec, size=size[:2], mechanics=mechanics, appearance=appearance)
    return kind.build(client, checked, T_map_device)


def _with(spec: Any, **changes: Any) -> Any:
    if dataclasses.is_dataclass(spec):
        return dataclasses.replace(spec, **changes)
    return types.SimpleNamespace(**{**vars(spec), **changes})
