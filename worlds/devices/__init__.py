"""Simulated devices whose success depends physically on where a finger or gripper acts.

:func:`build_device` turns a home file's ``DeviceSpec`` into pybullet bodies. Per kind, the
``mechanics`` and ``appearance`` dataclasses (fields with defaults) say what a home file may set;
the home loader validates YAML against their fields (:data:`MECHANICS`, :data:`APPEARANCE`).

``spec.size`` is ``(width, height)`` of the device's face in metres: the wall plate of a switch,
the drawer's front.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from homeskills.errors import ConfigError
from worlds.devices.base import Device, coerce
from worlds.devices.drawer import Drawer, DrawerAppearance, DrawerMechanics
from worlds.devices.rocker import RockerAppearance, RockerMechanics, RockerSwitch
from worlds.devices.toggle import ToggleAppearance, ToggleMechanics, ToggleSwitch

__all__ = ["Device", "build_device", "MECHANICS", "APPEARANCE", "DEVICE_CLASSES",
           "ToggleSwitch", "ToggleMechanics", "ToggleAppearance",
           "RockerSwitch", "RockerMechanics", "RockerAppearance",
           "Drawer", "DrawerMechanics", "DrawerAppearance"]

DEVICE_CLASSES: dict[str, type[Device]] = {"toggle": ToggleSwitch, "rocker": RockerSwitch,
                                           "drawer": Drawer}
MECHANICS: dict[str, type] = {"toggle": ToggleMechanics, "rocker": RockerMechanics,
                              "drawer": DrawerMechanics}
APPEARANCE: dict[str, type] = {"toggle": ToggleAppearance, "rocker": RockerAppearance,
                               "drawer": DrawerAppearance}


def build_device(client: int, spec: Any, T_map_device: np.ndarray) -> Device:
    """Create the bodies of device ``spec`` (a ``worlds.home.DeviceSpec``) at ``T_map_device``.

    ``T_map_device``: origin at the centre of the device's face, +x the face normal into the
    room, z up. Switches sit on a wall whose surface is at x = −plate_thickness; a drawer brings
    its cabinet. ``spec.mechanics`` / ``spec.appearance`` may be the kind's dataclasses, mappings
    of their fields, or None (defaults).
    """
    kind = spec.kind
    if kind not in DEVICE_CLASSES:
        raise ConfigError(f"device '{spec.name}': unknown kind '{kind}' "
                          f"(valid: {', '.join(DEVICE_CLASSES)})", key="kind")
    size = tuple(float(v) for v in spec.size)
    if len(size) < 2 or min(size[:2]) <= 0:
        raise ConfigError(f"device '{spec.name}': size must be (width, height) > 0 in metres, "
                          f"got {spec.size}", key="size")
    mechanics = coerce(MECHANICS[kind], getattr(spec, "mechanics", None),
                       what=f"device '{spec.name}' mechanics")
    appearance = coerce(APPEARANCE[kind], getattr(spec, "appearance", None),
                        what=f"device '{spec.name}' appearance")
    cls = DEVICE_CLASSES[kind]
    return cls(client, spec.name, size[:2], mechanics, appearance, T_map_device)
