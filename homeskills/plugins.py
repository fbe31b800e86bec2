"""One way to extend every part: a registry of entry points, built-ins registered the same way.

Each extension point is an entry-point group (``homeskills.skills``, ``homeskills.devices``,
``homeskills.strategies``, ``homeskills.nodes``, ``homeskills.robots``); homeskills registers its
own built-ins in those groups exactly as a third-party package does. A layer subclasses
:class:`PluginRegistry`, says what a valid plugin is (:meth:`PluginRegistry.problems`), and gets
discovery, broken-plugin reports and lookups with "did you mean" for free. Discovery never raises:
a plugin that fails to import, or breaks the contract, is kept in :attr:`PluginRegistry.broken`
with what was expected and what was found.

Testable without installing anything: pass any iterable of ``importlib.metadata.EntryPoint``, or
use :meth:`PluginRegistry.from_objects`.
"""
from __future__ import annotations

import difflib
import importlib.metadata as metadata
import inspect
from dataclasses import dataclass
from typing import Any, ClassVar, Generic, Iterable, Iterator, Sequence, TypeVar

from homeskills.errors import HomeskillsError

__all__ = ["GROUPS", "PluginRegistry", "PluginSource", "BrokenPlugin", "PluginError",
           "did_you_mean", "describe_object"]

GROUPS = {
    "skills": "homeskills.skills",
    "devices": "homeskills.devices",
    "strategies": "homeskills.strategies",
    "nodes": "homeskills.nodes",
    "robots": "homeskills.robots",
}
"""Every extension point, by what it extends: its entry-point group."""

HOME_DISTRIBUTION = "homeskills"     # the built-ins win a name clash with a third party

T = TypeVar("T")


class PluginError(HomeskillsError):
    """A plugin is missing, broken or malformed (``skills.errors.PluginError`` is this class)."""


def did_you_mean(word: str, valid: Iterable[str]) -> str:
    """`` — did you mean 'x'?`` for the closest valid name, or an empty string."""
    close = difflib.get_close_matches(str(word), [str(v) for v in valid], n=1, cutoff=0.6)
    return f" — did you mean '{close[0]}'?" if close else ""


def describe_object(obj: Any) -> str:
    """A short description of what a plugin entry point pointed at (for 'found ...')."""
    if inspect.isclass(obj):
        return f"class {obj.__module__}.{obj.__qualname__}"
    if inspect.ismodule(obj):
        return f"module {obj.__name__}"
    return f"{type(obj).__name__} {obj!r}"[:120]


@dataclass(frozen=True)
class PluginSource:
    """Where a plugin came from: its distribution, that distribution's version, its entry point."""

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
        """The entry point's name (the name the plugin claimed)."""
        return self.entry_point.split("=", 1)[0].strip()

    @property
    def reason(self) -> str:
        return f"expected {self.expected}; found {self.found}"

    def __str__(self) -> str:
        return f"{self.entry_point} [{self.dist}]: {self.reason}"


def _entry_point_text(ep: metadata.EntryPoint) -> str:
    return f"{ep.name} = {ep.value}"


def source_of(ep: metadata.EntryPoint) -> PluginSource:
    """The distribution (name, version) that declared ``ep``."""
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
    dist = source_of(ep).distribution
    return (0 if dist == HOME_DISTRIBUTION else 1, dist, ep.name)


@dataclass(frozen=True)
class _Loaded(Generic[T]):
    obj: T
    source: PluginSource


class PluginRegistry(Generic[T]):
    """The plugins of one entry-point group available to this process, by name.

    Subclasses set ``kind`` (what one plugin is called in messages: "skill", "device kind") and
    ``group``, and override :meth:`problems` (the contract) and, when a plugin's name is not its
    ``name`` attribute, :meth:`name_of`. ``Registry.discover()`` reads the installed entry points;
    ``Registry(eps)`` uses the entry points given.
    """

    kind: ClassVar[str] = "plugin"
    group: ClassVar[str] = ""

    def __init__(self, entry_points: Iterable[metadata.EntryPoint] = ()):
        self._plugins: dict[str, _Loaded[T]] = {}
        self._broken: list[BrokenPlugin] = []
        self._load_all(sorted(entry_points, key=_discovery_order))
        self._after_loading()

    @classmethod
    def discover(cls, group: str | None = None):
        """Load every plugin installed in the entry-point ``group`` (default: the class's)."""
        return cls(metadata.entry_points(group=group or cls.group))

    @classmethod
    def from_objects(cls, objects: Iterable[T]):
        """A registry of plugins already in hand (scripted stand-ins in tests), checked alike."""
        registry = cls(())
        for obj in objects:
            name = registry.name_of(obj)
            where = f"{getattr(obj, '__module__', '?')}:{getattr(obj, '__qualname__', '?')}"
            registry._add(str(name), obj, PluginSource("(in process)", "", f"{name} = {where}"))
        registry._after_loading()
        return registry

    # --- what subclasses say ----------------------------------------------------------------
    def problems(self, obj: Any) -> list[tuple[str, str]]:
        """What is wrong with ``obj`` as a plugin of this group: ``[(expected, found), ...]``."""
        return []

    def name_of(self, obj: Any) -> str | None:
        """The name a loaded plugin gives itself (checked against its entry point's name)."""
        return getattr(obj, "name", None)

    def _after_loading(self) -> None:
        """Checks that need every plugin at once (a skill's complement); default: none."""

    # --- loading ----------------------------------------------------------------------------
    def _load_all(self, entry_points: Sequence[metadata.EntryPoint]) -> None:
        seen: set[tuple[str, str, str]] = set()
        for ep in entry_points:
            source = source_of(ep)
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
        try:
            problems = self.problems(obj)
        except Exception as exc:          # a contract check that trips over the plugin
            problems = [(f"a valid {self.kind}", f"{type(exc).__name__}: {exc}")]
        if problems:
            for expected, found in problems:
                self._report(source, expected, found)
            return
        name = self.name_of(obj)
        if name != claimed_name:
            self._report(source, f"class attribute name == entry-point name '{claimed_name}'",
                         f"name = {name!r}")
            return
        if name in self._plugins:
            first = self._plugins[name].source
            self._report(source, f"a unique {self.kind} name '{name}'",
                         f"'{name}' already registered by {first.entry_point} [{first}]")
            return
        self._plugins[name] = _Loaded(obj, source)

    def _remove(self, name: str, expected: str, found: str) -> None:
        """Withdraw a loaded plugin that a whole-registry check rejected."""
        loaded = self._plugins.pop(name)
        self._report(loaded.source, expected, found)

    def _report(self, source: PluginSource, expected: str, found: str) -> None:
        self._broken.append(BrokenPlugin(source.entry_point, str(source) or source.distribution,
                                         expected, found))

    # --- queries ----------------------------------------------------------------------------
    @property
    def broken(self) -> list[BrokenPlugin]:
        """The plugins that could not be used, one entry per problem, in discovery order."""
        return list(self._broken)

    def names(self) -> list[str]:
        """Every usable plugin name, sorted."""
        return sorted(self._plugins)

    def items(self) -> list[tuple[str, T]]:
        """``(name, plugin)`` for every usable plugin, by name."""
        return [(n, self._plugins[n].obj) for n in self.names()]

    def __contains__(self, name: object) -> bool:
        return name in self._plugins

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __len__(self) -> int:
        return len(self._plugins)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({len(self._plugins)} {self.kind}s, {len(self._broken)} broken)"

    def get(self, name: str) -> T:
        """The plugin registered as ``name``; ``PluginError`` saying what exists if none, or
        that it is installed but broken."""
        loaded = self._plugins.get(name)
        if loaded is not None:
            return loaded.obj
        reasons = [b.reason for b in self._broken if b.name == name]
        if reasons:
            raise PluginError(f"{self.kind} '{name}' is installed but broken: "
                              f"{'; '.join(reasons)}")
        valid = ", ".join(self.names()) or "none"
        known = set(self._plugins) | {b.name for b in self._broken}
        raise PluginError(f"no {self.kind} named '{name}'{did_you_mean(name, known)} "
                          f"(registered: {valid})")

    def source(self, name: str) -> PluginSource:
        """Which distribution (and version, and entry point) provided ``name``."""
        self.get(name)
        return self._plugins[name].source

    def is_broken(self, name: str) -> bool:
        """True when ``name`` is not usable but an installed entry point claimed it."""
        return name not in self._plugins and any(b.name == name for b in self._broken)
