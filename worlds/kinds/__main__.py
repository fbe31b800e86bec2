"""``python -m worlds.kinds list|show NAME``: the installed device kinds, and what is broken."""
from __future__ import annotations

import argparse
import sys
from typing import Sequence, TextIO

from homeskills.errors import HomeskillsError
from worlds.kinds.registry import DeviceKindRegistry


def _table(rows: list[list[str]]) -> list[str]:
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    return ["  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows]


def list_kinds(registry: DeviceKindRegistry, out: TextIO) -> None:
    """Every usable kind as a table, then every broken entry point with its reason."""
    rows = [["KIND", "DEFAULT SKILLS", "STATES", "LIGHT", "SOURCE"]]
    for name in registry.names():
        kind = registry.device_kind(name)
        rows.append([name, " / ".join(kind.default_skills), " / ".join(kind.state_names()),
                     "yes" if kind.controls_light else "-", str(registry.source(name))])
    if len(rows) > 1:
        print("\n".join(_table(rows)), file=out)
    else:
        print(f"no usable device kinds in entry-point group '{registry.group}'", file=out)
    if registry.broken:
        print(f"\nbroken device kinds ({len(registry.broken)}):", file=out)
        for b in registry.broken:
            print(f"  {b.entry_point}  [{b.dist}]", file=out)
            print(f"      expected {b.expected}", file=out)
            print(f"      found    {b.found}", file=out)


def show_kind(registry: DeviceKindRegistry, name: str, out: TextIO) -> None:
    """One kind: its summary, pair, states and every field a home file may set."""
    kind = registry.device_kind(name)
    print(f"{name}  ({kind.summary}; from {registry.source(name)})", file=out)
    print(f"  default skills: {' / '.join(kind.default_skills)}", file=out)
    states = "; ".join(f"{label} {dict(state)}" for label, state in kind.states.items())
    print(f"  states:         {states}", file=out)
    if kind.controls_light:
        print("  light:          switches a room's light (the device entry needs light: ROOM)",
              file=out)
    for title, schema in (("device keys of this kind", kind.placement),
                          ("state", kind.state), ("mechanics", kind.mechanics),
                          ("appearance", kind.appearance)):
        if len(schema):
            print(f"  {title}:", file=out)
            for line in schema.describe():
                print(f"    {line}", file=out)


def main(argv: Sequence[str] | None = None, *, registry: DeviceKindRegistry | None = None,
         out: TextIO | None = None) -> int:
    """Entry point; returns the exit status (``registry``/``out`` are for tests)."""
    parser = argparse.ArgumentParser(prog="python -m worlds.kinds",
                                     description="Inspect the installed device kinds.")
    commands = parser.add_subparsers(dest="command", required=True)
    listing = commands.add_parser("list", help="every device kind and every broken one")
    listing.add_argument("--strict", action="store_true", help="exit 1 when any is broken")
    show = commands.add_parser("show", help="one kind's states and fields")
    show.add_argument("name")
    args = parser.parse_args(argv)
    out = out or sys.stdout
    registry = registry or DeviceKindRegistry.discover()
    if args.command == "list":
        list_kinds(registry, out)
        return 1 if args.strict and registry.broken else 0
    try:
        show_kind(registry, args.name, out)
    except HomeskillsError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
