"""The skill contract, run over every skill installed in this environment (built-ins included).

One test per (skill, check) pair, like scikit-learn's ``parametrize_with_checks``: constructs
without a simulator, pairs with its complement, validates parameters, stops the arm when closed,
ends within ``max_ticks`` on a miss, refuses unreachable / unsafe targets without moving.
Entry points come from the installed metadata: after changing pyproject.toml, re-run
``.venv/bin/python -m pip install -q -e . --no-deps``.
"""
from __future__ import annotations

import pytest

from skills.registry import SkillRegistry
from skills.testing import skill_checks

REGISTRY = SkillRegistry.discover()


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


def test_installed_plugins_all_load():
    """Every installed homeskills.skills entry point loads and pairs (nothing is broken)."""
    assert REGISTRY.broken == [], "\n".join(map(str, REGISTRY.broken))


def test_builtins_are_three_pairs_from_homeskills():
    """The six built-ins form the paper's three complementary pairs, registered by homeskills."""
    assert {("drawer.close", "drawer.open"), ("light_switch.down", "light_switch.up"),
            ("rocker.off", "rocker.on")} <= set(REGISTRY.pairs())
    assert all(str(REGISTRY.source(n)).startswith("homeskills ") for n in
               ("drawer.open", "light_switch.up", "rocker.on"))
