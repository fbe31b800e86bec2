"""``python -m skills list|show NAME``: what skills this installation has, and what is broken."""
from __future__ import annotations

import argparse
import inspect
import sys
from typing import Sequence, TextIO

from homeskills.errors import HomeskillsError
from skills.registry import ENTRY_POINT_GROUP, SkillRegistry


def _table(rows: list[list[str]]) -> list[str]:
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    return ["  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows]


def list_skills(registry: SkillRegistry, out: TextIO) -> None:
    """Print every usable skill as a table, then every broken plugin with its reason."""
    rows = [["NAME", "COMPLEMENT", "SEARCH SIGMA (m)", "SOURCE", "PARAMS"]]
    for name in registry.names():
        cls = registry.get(name)
        sigma = ", ".join(f"{s:.3f}" for s in cls.search_sigma)
        rows.append([name, cls.complement, sigma, str(registry.source(name)),
                     str(len(cls.parameters))])
    if len(rows) > 1:
        print("\n".join(_table(rows)), file=out)
    else:
        print(f"no usable skills in entry-point group '{ENTRY_POINT_GROUP}'", file=out)
    broken = registry.broken
    if broken:
        print(f"\nbroken plugins ({len(broken)}):", file=out)
        for b in broken:
            print(f"  {b.entry_point}  [{b.dist}]", file=out)
            print(f"      expected {b.expected}", file=out)
            print(f"      found    {b.found}", file=out)


def list_other_groups(out: TextIO) -> None:
    """Every other extension point's entry points, as installed (not loaded: the skills layer
    does not import the layers above it)."""
    import importlib.metadata as metadata
    from homeskills.plugins import GROUPS, source_of
    for what, group in GROUPS.items():
        if group == ENTRY_POINT_GROUP:
            continue
        eps = sorted(metadata.entry_points(group=group), key=lambda e: e.name)
        print(f"\n{what} ({group}): {len(eps)} entry points", file=out)
        rows = [[ep.name, str(source_of(ep)), ep.value] for ep in eps]
        for line in (_table(rows) if rows else []):
            print(f"  {line}", file=out)


def show_skill(registry: SkillRegistry, name: str, out: TextIO) -> None:
    """Print one skill's description, pair, prior and declared parameters."""
    cls = registry.get(name)
    description = (cls.description or inspect.getdoc(cls) or "").strip()
    print(f"{name}  (complement: {cls.complement}; from {registry.source(name)})", file=out)
    if description:
        print(f"  {description}", file=out)
    print(f"  class:        {cls.__module__}.{cls.__qualname__}", file=out)
    print(f"  search sigma: {', '.join(f'{s:.3f}' for s in cls.search_sigma)} m (x, y, z base)",
          file=out)
    print(f"  max ticks:    {cls.max_ticks}", file=out)
    print(f"  parameters ({len(cls.parameters)}):", file=out)
    for p in cls.parameters:
        print(f"    {p.describe()}", file=out)


def main(argv: Sequence[str] | None = None, *, registry: SkillRegistry | None = None,
         out: TextIO | None = None) -> int:
    """Entry point; returns the exit status (``registry``/``out`` are for tests)."""
    parser = argparse.ArgumentParser(prog="python -m skills",
                                     description="Inspect the installed homeskills skill plugins.")
    commands = parser.add_subparsers(dest="command", required=True)
    listing = commands.add_parser("list", help="every skill and every broken plugin")
    listing.add_argument("--strict", action="store_true",
                         help="exit 1 when any plugin is broken")
    listing.add_argument("--all", action="store_true",
                         help="also every other extension point's entry points (device kinds, "
                              "strategies, tree nodes, robots); 'python -m executive plugins' "
                              "checks them too")
    show = commands.add_parser("show", help="one skill's description and parameters")
    show.add_argument("name")
    args = parser.parse_args(argv)
    out = out or sys.stdout
    registry = registry or SkillRegistry.discover()
    if args.command == "list":
        list_skills(registry, out)
        if args.all:
            list_other_groups(out)
        return 1 if args.strict and registry.broken else 0
    try:
        show_skill(registry, args.name, out)
    except HomeskillsError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
