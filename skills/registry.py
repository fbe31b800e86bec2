"""Find the installed skills: the entry-point group ``homeskills.skills``.

Every skill — the built-ins as much as a third party's — is one entry point in that group, whose
name is the skill's name and whose value is ``module:ClassName``. :class:`SkillRegistry` loads
them all, checks each against the plugin contract, and keeps the good ones. A plugin that cannot
be used is recorded in :attr:`SkillRegistry.broken` with what was expected and what was found;
discovery itself never raises, so one broken plugin cannot take the executive down.

The registry is testable without installing anything: pass it any iterable of
``importlib.metadata.EntryPoint`` objects (or use :meth:`SkillRegistry.from_classes`).
"""
from __future__ import annotations

import inspect
import math
from typing import Any, Iterable, Mapping, NamedTuple, Sequence

from homeskills.plugins import (BrokenPlugin, PluginRegistry, PluginSource, describe_object,
                                did_you_mean)
from skills.api import Skill
from skills.params import Param, validate_params

__all__ = ["ENTRY_POINT_GROUP", "SkillRegistry", "BrokenPlugin", "PluginSource", "SkillPair",
           "skill_problems"]

ENTRY_POINT_GROUP = "homeskills.skills"


class SkillPair(NamedTuple):
    """A skill and its complement, by name: ``(skill, complement)``."""

    skill: str
    complement: str


def skill_problems(cls: Any) -> list[tuple[str, str]]:
    """What is wrong with ``cls`` as a skill class, on its own: ``[(expected, found), ...]``.

    Checks the class-level contract only (subclass of Skill, concrete, ``name``, ``complement``,
    ``search_sigma``, ``max_ticks``, ``parameters``); pairing is the registry's job.
    """
    if not (inspect.isclass(cls) and issubclass(cls, Skill)):
        return [("a subclass of skills.Skill", describe_object(cls))]
    problems: list[tuple[str, str]] = []
    if inspect.isabstract(cls):
        missing = ", ".join(sorted(getattr(cls, "__abstractmethods__", ())))
        problems.append(("run() and verify() implemented", f"abstract methods {missing}"))
    for attr in ("name", "complement"):
        value = getattr(cls, attr, None)
        if not isinstance(value, str) or not value.strip():
            problems.append((f"a non-empty string class attribute '{attr}'",
                             "none" if value is None else f"{value!r}"))
    sigma = getattr(cls, "search_sigma", None)
    if not _is_sigma(sigma):
        problems.append(("'search_sigma' as 3 positive finite numbers (metres)",
                         "none" if sigma is None else f"{sigma!r}"))
    max_ticks = getattr(cls, "max_ticks", None)
    if not (isinstance(max_ticks, int) and not isinstance(max_ticks, bool) and max_ticks > 0):
        problems.append(("'max_ticks' as a positive integer", f"{max_ticks!r}"))
    params = getattr(cls, "parameters", ())
    if not (isinstance(params, Sequence) and all(isinstance(p, Param) for p in params)):
        problems.append(("'parameters' as a sequence of skills.Param", f"{params!r}"[:120]))
    else:
        names = [p.name for p in params]
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            problems.append(("unique parameter names", f"duplicates {', '.join(dupes)}"))
    return problems


def _is_sigma(sigma: Any) -> bool:
    try:
        values = [float(v) for v in sigma]
    except (TypeError, ValueError):
        return False
    return len(values) == 3 and all(math.isfinite(v) and v > 0 for v in values)


class SkillRegistry(PluginRegistry[type[Skill]]):
    """The skills available to this process, by name.

    ``SkillRegistry.discover()`` reads the installed entry points; ``SkillRegistry(eps)`` uses the
    entry points given (for tests, or to restrict what a process may run). A skill whose
    complement is missing, broken or does not point back is reported broken too.
    """

    kind = "skill"
    group = ENTRY_POINT_GROUP

    def problems(self, obj: Any) -> list[tuple[str, str]]:
        return skill_problems(obj)

    @classmethod
    def from_classes(cls, skill_classes: Iterable[type[Skill]]) -> "SkillRegistry":
        """A registry of classes already in hand (scripted skills in tests), checked alike."""
        return cls.from_objects(skill_classes)

    def _after_loading(self) -> None:
        """Remove skills whose complement is missing or does not point back, until none is left."""
        changed = True
        while changed:
            changed = False
            for name, cls in self.items():
                problem = self._pairing_problem(name, cls.complement)
                if problem is not None:
                    self._remove(name, *problem)
                    changed = True

    def _pairing_problem(self, name: str, complement: str) -> tuple[str, str] | None:
        if complement not in self:
            broken = [b for b in self.broken if b.name == complement]
            if broken:
                found = f"'{complement}' is a broken plugin ({broken[0].reason})"
            else:
                found = (f"no skill '{complement}'{did_you_mean(complement, self.names())} "
                         f"(registered: {', '.join(self.names()) or 'none'})")
            return f"complement '{complement}' registered", found
        back = self.get(complement).complement
        if back != name:
            return (f"the complement of '{complement}' to be '{name}'",
                    f"'{complement}'.complement = '{back}'")
        return None

    def pair(self, name: str) -> SkillPair:
        """``(name, complement)`` for a registered skill."""
        return SkillPair(name, self.get(name).complement)

    def pairs(self) -> list[SkillPair]:
        """Every complementary pair once, each written with its alphabetically first member."""
        return sorted({SkillPair(*sorted((n, cls.complement))) for n, cls in self.items()})

    def create(self, name: str, **params: Any) -> Skill:
        """A new instance of skill ``name``; bad ``params`` raise ``ConfigError`` naming them."""
        return self.get(name)(**params)

    def validate(self, name: str, params: Mapping[str, Any], *, path: str | None = None,
                 lines: Mapping[str, int] | None = None, line: int | None = None
                 ) -> dict[str, Any]:
        """Check ``params`` for skill ``name`` without building it (a tree loader's whole-file
        check); returns every parameter's value. Errors carry ``path``/``lines`` as file:line."""
        cls = self.get(name)
        return validate_params(cls.parameters, params, owner=f"skill '{name}'", path=path,
                               lines=lines, line=line)
