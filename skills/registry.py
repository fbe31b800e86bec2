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

import importlib.metadata as metadata
import inspect
import math
from dataclasses import dataclass
from typing import Any, Iterable, Iterator, Mapping, NamedTuple, Sequence

from skills.errors import PluginError
from skills.api import Skill
from skills.params import Param, did_you_mean, validate_params

__all__ = ["ENTRY_POINT_GROUP", "SkillRegistry", "BrokenPlugin", "PluginSource", "SkillPair",
           "skill_problems"]

ENTRY_POINT_GROUP = "homeskills.skills"
_HOME_DISTRIBUTION = "homeskills"          # the built-ins win a name clash with a third party


class SkillPair(NamedTuple):
    """A skill and its complement, by name: ``(skill, complement)``."""

    skill: str
    complement: str


@dataclass(frozen=True)
class PluginSource:
    """Where a skill came from: its distribution, that distribution's version, its entry point."""

    distribution: str        # "homeskills", or "(not installed)" for a hand-made entry point
    version: str             # "" when unknown
    entry_point: str         # "rocker.on = skills.builtin.rocker:RockerOn"

    def __str__(self) -> str:
        return f"{self.distribution} {self.version}".strip()


@dataclass(frozen=True)
class BrokenPlugin:
    """An entry point that could not be used, and why."""

    entry_point: str         # "name = module:attr"
    dist: str                # "homeskills 0.1.0"
    expected: str            # what the contract asks for
    found: str               # what the plugin had instead

    @property
    def name(self) -> str:
        """The entry point's name (the skill name it claimed)."""
        return self.entry_point.split("=", 1)[0].strip()

    @property
    def reason(self) -> str:
        return f"expected {self.expected}; found {self.found}"

    def __str__(self) -> str:
        return f"{self.entry_point} [{self.dist}]: {self.reason}"


@dataclass(frozen=True)
class _Loaded:
    cls: type[Skill]
    source: PluginSource


def _describe(obj: Any) -> str:
    if inspect.isclass(obj):
        return f"class {obj.__module__}.{obj.__qualname__}"
    if inspect.ismodule(obj):
        return f"module {obj.__name__}"
    return f"{type(obj).__name__} {obj!r}"[:120]


def skill_problems(cls: Any) -> list[tuple[str, str]]:
    """What is wrong with ``cls`` as a skill class, on its own: ``[(expected, found), ...]``.

    Checks the class-level contract only (subclass of Skill, concrete, ``name``, ``complement``,
    ``search_sigma``, ``max_ticks``, ``parameters``); pairing is the registry's job.
    """
    if not (inspect.isclass(cls) and issubclass(cls, Skill)):
        return [("a subclass of skills.Skill", _describe(cls))]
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


def _entry_point_text(ep: metadata.EntryPoint) -> str:
    return f"{ep.name} = {ep.value}"


def _source_of(ep: metadata.EntryPoint) -> PluginSource:
    dist = getattr(ep, "dist", None)
    if dist is None:
        return PluginSource("(not installed)", "", _entry_point_text(ep))
    try:                                  # a damaged METADATA file must not stop discovery
        name, version = dist.metadata["Name"], dist.version
    except Exception:
        name, version = None, None
    return PluginSource(name or "(unknown distribution)", version or "", _entry_point_text(ep))


def _discovery_order(ep: metadata.EntryPoint) -> tuple[int, str, str]:
    """Built-ins first, then third parties by distribution and name: stable across installs."""
    dist = _source_of(ep).distribution
    return (0 if dist == _HOME_DISTRIBUTION else 1, dist, ep.name)


class SkillRegistry:
    """The skills available to this process, by name.

    ``SkillRegistry.discover()`` reads the installed entry points; ``SkillRegistry(eps)`` uses the
    entry points given (for tests, or to restrict what a process may run).
    """

    def __init__(self, entry_points: Iterable[metadata.EntryPoint] = ()):
        self._skills: dict[str, _Loaded] = {}
        self._broken: list[BrokenPlugin] = []
        self._load_all(sorted(entry_points, key=_discovery_order))
        self._drop_unpaired()

    @classmethod
    def discover(cls, group: str = ENTRY_POINT_GROUP) -> "SkillRegistry":
        """Load every skill installed in the entry-point ``group``."""
        return cls(metadata.entry_points(group=group))

    @classmethod
    def from_classes(cls, skill_classes: Iterable[type[Skill]]) -> "SkillRegistry":
        """A registry of classes already in hand (scripted skills in tests), checked alike."""
        registry = cls(())
        for skill_cls in skill_classes:
            name = getattr(skill_cls, "name", None)
            where = f"{getattr(skill_cls, '__module__', '?')}:{getattr(skill_cls, '__qualname__', '?')}"
            source = PluginSource("(in process)", "", f"{name} = {where}")
            registry._add(str(name), skill_cls, source)
        registry._drop_unpaired()
        return registry

    # --- loading --------------------------------------------------------------------------------
    def _load_all(self, entry_points: Sequence[metadata.EntryPoint]) -> None:
        seen: set[tuple[str, str, str]] = set()
        for ep in entry_points:
            source = _source_of(ep)
            key = (ep.name, ep.value, source.distribution)
            if key in seen:          # the same distribution found twice on sys.path
                continue
            seen.add(key)
            try:
                obj = ep.load()
            except (Exception, SystemExit) as exc:   # a plugin's import must not end the process
                self._report(source, f"'{ep.value}' importable",
                             f"{type(exc).__name__}: {exc}".strip().rstrip(":"))
                continue
            self._add(ep.name, obj, source)

    def _add(self, claimed_name: str, obj: Any, source: PluginSource) -> None:
        problems = skill_problems(obj)
        if problems:
            for expected, found in problems:
                self._report(source, expected, found)
            return
        if obj.name != claimed_name:
            self._report(source, f"class attribute name == entry-point name '{claimed_name}'",
                         f"name = {obj.name!r}")
            return
        if obj.name in self._skills:
            first = self._skills[obj.name].source
            self._report(source, f"a unique skill name '{obj.name}'",
                         f"'{obj.name}' already registered by {first.entry_point} [{first}]")
            return
        self._skills[obj.name] = _Loaded(obj, source)

    def _drop_unpaired(self) -> None:
        """Remove skills whose complement is missing or does not point back, until none is left."""
        changed = True
        while changed:
            changed = False
            for name, loaded in list(self._skills.items()):
                complement = loaded.cls.complement
                problem = self._pairing_problem(name, complement)
                if problem is not None:
                    del self._skills[name]
                    self._report(loaded.source, *problem)
                    changed = True

    def _pairing_problem(self, name: str, complement: str) -> tuple[str, str] | None:
        if complement not in self._skills:
            broken = [b for b in self._broken if b.name == complement]
            if broken:
                found = f"'{complement}' is a broken plugin ({broken[0].reason})"
            else:
                found = (f"no skill '{complement}'{did_you_mean(complement, self._skills)} "
                         f"(registered: {', '.join(sorted(self._skills)) or 'none'})")
            return f"complement '{complement}' registered", found
        back = self._skills[complement].cls.complement
        if back != name:
            return (f"the complement of '{complement}' to be '{name}'",
                    f"'{complement}'.complement = '{back}'")
        return None

    def _report(self, source: PluginSource, expected: str, found: str) -> None:
        self._broken.append(BrokenPlugin(source.entry_point, str(source) or source.distribution,
                                         expected, found))

    # --- queries --------------------------------------------------------------------------------
    @property
    def broken(self) -> list[BrokenPlugin]:
        """The plugins that could not be used, one entry per problem, in discovery order."""
        return list(self._broken)

    def names(self) -> list[str]:
        """Every usable skill name, sorted."""
        return sorted(self._skills)

    def __contains__(self, name: object) -> bool:
        return name in self._skills

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __len__(self) -> int:
        return len(self._skills)

    def __repr__(self) -> str:
        return f"SkillRegistry({len(self._skills)} skills, {len(self._broken)} broken)"

    def get(self, name: str) -> type[Skill]:
        """The skill class registered as ``name``; ``PluginError`` saying what exists if none."""
        loaded = self._skills.get(name)
        if loaded is not None:
            return loaded.cls
        reasons = [b.reason for b in self._broken if b.name == name]
        if reasons:
            raise PluginError(f"skill '{name}' is installed but broken: {'; '.join(reasons)}")
        valid = ", ".join(self.names()) or "none"
        known = set(self._skills) | {b.name for b in self._broken}
        raise PluginError(f"no skill named '{name}'{did_you_mean(name, known)} "
                          f"(registered skills: {valid})")

    def pair(self, name: str) -> SkillPair:
        """``(name, complement)`` for a registered skill."""
        return SkillPair(name, self.get(name).complement)

    def pairs(self) -> list[SkillPair]:
        """Every complementary pair once, each written with its alphabetically first member."""
        return sorted({SkillPair(*sorted((n, self._skills[n].cls.complement))) for n in self._skills})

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

    def source(self, name: str) -> PluginSource:
        """Which distribution (and version, and entry point) provided skill ``name``."""
        self.get(name)
        return self._skills[name].source
