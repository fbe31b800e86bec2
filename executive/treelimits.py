"""Limits on task-tree files, checked before the YAML is built into Python objects.

A tree file is written by a person (or generated): a few kilobytes, a few levels deep. A file
far beyond that is a mistake or an attack, and must end in one clear line — not in a
``RecursionError`` of the YAML constructor several thousand lines long, nor in minutes of
parsing. The nesting check reads the YAML *event stream*, which needs no recursion.
"""
from __future__ import annotations

from pathlib import Path

import yaml

from homeskills.errors import ConfigError

__all__ = ["MAX_TREE_BYTES", "MAX_NESTING", "MAX_INCLUDE_DEPTH", "check_tree_file"]

MAX_TREE_BYTES = 1_000_000
"""The largest tree file the loader reads (the shipped trees are under 1 kB)."""

MAX_NESTING = 200
"""The deepest nesting of YAML mappings and lists in a tree file (a tree node takes two or
three levels: the node, its parameters, its ``children`` list)."""

MAX_INCLUDE_DEPTH = 32
"""How many ``include:`` files deep a tree may reach."""


def check_tree_file(path: str | Path) -> None:
    """Raise a one-line ConfigError when ``path`` is too large or nested too deeply."""
    path = Path(path)
    try:
        size = path.stat().st_size
    except OSError:
        return                              # the loader reports a missing file itself
    if size > MAX_TREE_BYTES:
        raise ConfigError(f"the file is {size / 1e6:.1f} MB; a task tree may be at most "
                          f"{MAX_TREE_BYTES / 1e6:g} MB", path=str(path))
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return                              # reported by the loader with its reason
    depth = 0
    try:
        for event in yaml.parse(text, Loader=yaml.SafeLoader):
            if isinstance(event, yaml.CollectionStartEvent):
                depth += 1
                if depth > MAX_NESTING:
                    mark = event.start_mark
                    raise ConfigError(f"mappings and lists nested more than {MAX_NESTING} "
                                      f"levels deep; split the tree into files with "
                                      f"'include:'", path=str(path), line=mark.line + 1,
                                      column=mark.column + 1)
            elif isinstance(event, yaml.CollectionEndEvent):
                depth -= 1
    except yaml.YAMLError:
        return                              # the loader reports syntax errors with their line
