"""Make the package's entry points visible whether or not it is installed.

The tests run from this folder (``python -m pytest``) with the package on ``sys.path``
(``pythonpath`` in pyproject.toml). When the package is not installed, its entry points are read
from pyproject.toml and added to the installed ones, exactly as declared there.
"""
from __future__ import annotations

import importlib.metadata as metadata
import tomllib
from pathlib import Path

import pytest

from skills.registry import SkillRegistry
from worlds.kinds import DeviceKindRegistry, use_kinds

PACKAGE = Path(__file__).resolve().parents[1]
HOME = PACKAGE / "homes" / "button_hall.yaml"


def entry_points(group: str) -> list[metadata.EntryPoint]:
    """The installed entry points of ``group`` plus this package's, if it is not installed."""
    installed = list(metadata.entry_points(group=group))
    names = {ep.name for ep in installed}
    declared = tomllib.loads((PACKAGE / "pyproject.toml").read_text())
    ours = declared["project"]["entry-points"][group]
    return installed + [metadata.EntryPoint(name, value, group) for name, value in ours.items()
                        if name not in names]


@pytest.fixture
def kinds():
    """The device kinds with push_button among them, for the duration of a test."""
    with use_kinds(DeviceKindRegistry(entry_points("homeskills.devices"))) as registry:
        yield registry


@pytest.fixture
def skills() -> SkillRegistry:
    return SkillRegistry(entry_points("homeskills.skills"))
