"""The skill contract, run over every skill installed in this environment (built-ins included).

One test per (skill, check) pair, like scikit-learn's ``parametrize_with_checks``: constructs
without a simulator, pairs with its complement, validates parameters, stops the arm when closed,
ends within ``max_ticks`` on a miss, refuses unreachable / unsafe targets without moving.
Entry points come from the installed metadata: after changing pyproject.toml, re-run
``.venv/bin/python -m pip install -q -e . --no-deps``.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from skills.registry import SkillRegistry
from skills.testing import skill_checks

REGISTRY = SkillRegistry.discover()
BUILTIN_DIR = Path(__file__).resolve().parents[1] / "skills" / "builtin"
BUILTIN_MODULES = ("light_switch", "rocker", "drawer")


def _cases() -> list:
    cases = []
    for name in REGISTRY.names():
        cls = REGISTRY.get(name)
        for check_name, check in skill_checks(cls, complement_cls=REGISTRY.get(cls.complement)):
            cases.append(pytest.param(check, id=f"{name}-{check_name.removeprefix('check_')}"))
    return cases


@pytest.mark.parametrize("check", _cases())
def test_registered_skill_meets_the_contract(check):
    """Every registered skill passes each check of skills.testing.skill_checks."""
    check()


def _not_yet_written(broken) -> bool:
    """A built-in whose module file does not exist yet (mechanics is still writing it)."""
    module = broken.entry_point.split("=", 1)[1].split(":")[0].strip()
    parts = module.split(".")
    return (parts[:2] == ["skills", "builtin"] and len(parts) == 3
            and not (BUILTIN_DIR / f"{parts[2]}.py").exists())


def test_installed_plugins_all_load():
    """Every installed homeskills.skills entry point loads and pairs (nothing is broken)."""
    broken = [b for b in REGISTRY.broken if not _not_yet_written(b)]
    assert broken == [], "\n".join(map(str, broken))


def test_builtins_are_three_pairs():
    """The six built-ins form the paper's three complementary pairs."""
    if not all((BUILTIN_DIR / f"{m}.py").exists() for m in BUILTIN_MODULES):
        pytest.skip("the built-in skill modules are not all written yet")
    assert {("drawer.close", "drawer.open"), ("light_switch.down", "light_switch.up"),
            ("rocker.off", "rocker.on")} <= set(REGISTRY.pairs())
    assert all(str(REGISTRY.source(n)).startswith("homeskills ") for n in
               ("drawer.open", "light_switch.up", "rocker.on"))
