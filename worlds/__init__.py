"""Simulated homes: pybullet worlds built from YAML home files, and the simulated robot.

``load_home`` reads and validates a home file (no pybullet needed); ``SimWorld`` builds it in its
own DIRECT pybullet client and exposes ``world.robot`` (a ``SimRobot`` implementing
``skills.Robot``) plus ground truth for tests and evaluation only. Each device's kind comes from
:mod:`worlds.kinds` (the entry-point group ``homeskills.devices``).
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

from worlds.home import DeviceSpec, Home, TourStop, load_home

if TYPE_CHECKING:  # pragma: no cover
    from worlds.robot import SimRobot
    from worlds.sim import SimWorld

__all__ = ["load_home", "Home", "DeviceSpec", "TourStop", "SimWorld", "SimRobot"]


def __getattr__(name: str) -> Any:
    # pybullet-backed classes load on first use, so reading a home file stays light.
    if name == "SimWorld":
        from worlds.sim import SimWorld
        return SimWorld
    if name == "SimRobot":
        from worlds.robot import SimRobot
        return SimRobot
    raise AttributeError(f"module 'worlds' has no attribute '{name}'")
