"""Device kinds as plugins: the :class:`DeviceKind` contract and its registry.

A kind says how a device is declared in a home file, built in the simulated home, operated by
default and judged (its state vocabulary). Kinds come from the entry-point group
``homeskills.devices``; homeskills' own ``toggle``, ``rocker`` and ``drawer`` are registered
there like any third party's. ``device_kind('toggle')`` is the registered kind;
``use_kinds(registry)`` swaps the registry (tests, packages that are not installed).
"""
from worlds.kinds.base import DeviceKind
from worlds.kinds.registry import (COMMON_KEYS, DeviceKindRegistry, device_kind, kind_problems,
                                   kinds, use_kinds)

__all__ = ["DeviceKind", "DeviceKindRegistry", "device_kind", "kinds", "use_kinds",
           "kind_problems", "COMMON_KEYS"]
