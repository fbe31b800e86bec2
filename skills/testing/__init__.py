"""Test skills without a simulator.

- :mod:`skills.testing.scripted`: :class:`ScriptedRobot`, a ``skills.Robot`` with straight-line
  motion and scripted sensors (``never``, ``always``, ``wall``, ``Latch``), that records every
  call;
- :mod:`skills.testing.reference`: the reference pair :class:`TouchOn` / :class:`TouchOff`;
- :mod:`skills.testing.contract`: :func:`check_skill` and :func:`skill_checks`, the contract
  every skill plugin must meet.

Everything is importable from ``skills.testing`` itself.
"""
from skills.testing.contract import SkillContractError, check_skill, skill_checks
from skills.testing.reference import TouchOff, TouchOn
from skills.testing.scripted import (DEFAULT_POINT, Call, Latch, ScriptedRobot, always, never,
                                     wall)

__all__ = ["ScriptedRobot", "Call", "Latch", "wall", "never", "always", "TouchOn", "TouchOff",
           "check_skill", "skill_checks", "SkillContractError", "DEFAULT_POINT"]
