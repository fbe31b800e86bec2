"""``python -m executive.plugins``: every extension point from one place.

One section per entry-point group of :data:`homeskills.plugins.GROUPS` — skills, device kinds,
query strategies, tree nodes, robots: what is registered, by which distribution, and every
broken plugin with what was expected and what was found. A group is read through its layer's
registry class (which checks the plugin contract); a group whose registry does not exist in
this installation is listed from its plain entry points.
"""
from __future__ import annotations

import importlib
import importlib.metadata as metadata
import sys
from dataclasses import dataclass, field
from typing import TextIO

from executive.cli import _ArgumentParser, add_logging_options, guard
from homeskills.plugins import GROUPS, PluginRegistry, source_of

__all__ = ["main", "REGISTRIES", "GroupListing", "list_group", "render"]

REGISTRIES = {
    "skills": "skills.registry:SkillRegistry",
    "devices": "worlds.kinds.registry:DeviceKindRegistry",
    "strategies": "learning.strategies:StrategyRegistry",
    "nodes": "executive.noderegistry:NodeRegistry",
    "robots": "executive.robots:RobotRegistry",
}
"""Where each group's registry class lives (loaded by name: this listing is the one place that
looks at every layer's plugins at once)."""


@dataclass
class GroupListing:
    """What one group holds: (name, source, entry point) rows, broken plugins, how it was read."""

    group: str
    what: str
    rows: list[tuple[str, str, str]] = field(default_factory=list)
    broken: list = field(default_factory=list)
    checked: bool = True          # read through the layer's registry (contract checked)


def _registry_class(what: str) -> type[PluginRegistry] | None:
    module, _, name = REGISTRIES.get(what, ":").partition(":")
    try:
        cls = getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError):
        return None
    return cls if isinstance(cls, type) and issubclass(cls, PluginRegistry) else None


def list_group(what: str, registry: PluginRegistry | None = None) -> GroupListing:
    """The listing of group ``what`` (a key of GROUPS)."""
    group = GROUPS[what]
    if registry is None:
        cls = _registry_class(what)
        registry = cls.discover() if cls is not None else None
    if registry is None:
        listing = GroupListing(group, what, checked=False)
        for ep in sorted(metadata.entry_points(group=group), key=lambda e: e.name):
            src = source_of(ep)
            listing.rows.append((ep.name, str(src), src.entry_point.split("=", 1)[1].strip()))
        return listing
    listing = GroupListing(group, what)
    for name in registry.names():
        src = registry.source(name)
        listing.rows.append((name, str(src), src.entry_point.split("=", 1)[1].strip()))
    listing.broken = registry.broken
    return listing


def render(listings: list[GroupListing], out: TextIO) -> None:
    for i, listing in enumerate(listings):
        how = "" if listing.checked else "  (entry points only: no registry class here)"
        print(f"{'' if i == 0 else chr(10)}{listing.what} — {listing.group}: "
              f"{len(listing.rows)} registered{how}", file=out)
        width = max((len(r[0]) for r in listing.rows), default=0)
        src_width = max((len(r[1]) for r in listing.rows), default=0)
        for name, src, target in listing.rows:
            print(f"  {name:<{width}}  {src:<{src_width}}  {target}", file=out)
        for b in listing.broken:
            print(f"  BROKEN {b.entry_point}  [{b.dist}]", file=out)
            print(f"      expected {b.expected}", file=out)
            print(f"      found    {b.found}", file=out)


@guard
def main(argv: list[str] | None = None) -> int:
    p = _ArgumentParser(prog="python -m executive.plugins",
                        description="List every registered plugin of every extension point "
                                    "(skills, device kinds, strategies, tree nodes, robots) and "
                                    "every broken one.")
    add_logging_options(p)
    p.add_argument("group", nargs="?", choices=sorted(GROUPS), help="only this group")
    p.add_argument("--strict", action="store_true", help="exit 1 when any plugin is broken")
    args = p.parse_args(argv)
    listings = [list_group(w) for w in GROUPS if args.group in (None, w)]
    render(listings, sys.stdout)
    return 1 if args.strict and any(listing.broken for listing in listings) else 0


if __name__ == "__main__":
    sys.exit(main())
