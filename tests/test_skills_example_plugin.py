"""The out-of-tree example plugin (examples/homeskills-rockertap) registers and meets the contract."""
from __future__ import annotations

import importlib.metadata as metadata
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from skills.registry import ENTRY_POINT_GROUP, SkillRegistry
from skills.testing import check_skill

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "homeskills-rockertap"


def example_entry_points() -> list[metadata.EntryPoint]:
    """The entry points exactly as the example's pyproject.toml declares them."""
    declared = tomllib.loads((EXAMPLE / "pyproject.toml").read_text())
    group = declared["project"]["entry-points"][ENTRY_POINT_GROUP]
    return [metadata.EntryPoint(name, value, ENTRY_POINT_GROUP) for name, value in group.items()]


@pytest.fixture
def example_registry(monkeypatch) -> SkillRegistry:
    monkeypatch.syspath_prepend(str(EXAMPLE))
    return SkillRegistry(example_entry_points())


def test_example_pair_registers(example_registry):
    """Both declared entry points load, pair up, and nothing is broken."""
    assert example_registry.names() == ["rocker_tap.off", "rocker_tap.on"]
    assert example_registry.broken == []
    assert example_registry.pair("rocker_tap.on") == ("rocker_tap.on", "rocker_tap.off")


@pytest.mark.parametrize("name", ["rocker_tap.on", "rocker_tap.off"])
def test_example_skill_passes_the_contract(example_registry, name):
    """Each half passes skills.testing.check_skill with its registered complement."""
    cls = example_registry.get(name)
    check_skill(cls, complement_cls=example_registry.get(cls.complement))


def test_example_builds_alongside_the_installed_skills(example_registry):
    """The example's entry points combine with the installed ones without clashes."""
    combined = SkillRegistry(list(metadata.entry_points(group=ENTRY_POINT_GROUP))
                             + example_entry_points())
    assert {"rocker_tap.on", "rocker_tap.off"} <= set(combined.names())
    assert not [b for b in combined.broken if b.name.startswith("rocker_tap")]


def test_example_own_test_suite_passes():
    """The example package's own tests (run from its directory, as its author would) pass."""
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"],
                          cwd=EXAMPLE, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert " passed" in done.stdout
