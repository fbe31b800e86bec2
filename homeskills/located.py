"""YAML with positions: load a file so that every mapping and list knows where it was written.

Home files, task trees and settings are written by people; their errors must say
``file:line:column``. :func:`load_located` returns plain Python values (dict / list / scalars)
where every dict is a :class:`LocatedDict` that remembers the position of itself and of each of
its keys, and every list a :class:`LocatedList` that remembers the position of each item.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from homeskills.errors import ConfigError

__all__ = ["LocatedDict", "LocatedList", "load_located", "line_of", "position_of"]


class LocatedDict(dict):
    """A dict that knows the (line, column) of itself and of each key (1-based)."""

    line: int = 0
    column: int = 0
    key_lines: dict[str, tuple[int, int]]

    def where(self, key: str | None = None) -> tuple[int, int]:
        if key is not None and key in getattr(self, "key_lines", {}):
            return self.key_lines[key]
        return self.line, self.column


class LocatedList(list):
    """A list that knows the (line, column) of itself and of each item (1-based)."""

    line: int = 0
    column: int = 0
    item_lines: list[tuple[int, int]]


def line_of(value: Any, key: str | None = None) -> int | None:
    """The 1-based line of ``value`` (or of ``key`` inside it), when it is located."""
    return position_of(value, key)[0]


def position_of(value: Any, key: Any = None) -> tuple[int | None, int | None]:
    """(line, column) of ``value`` — of its key ``key`` (a mapping) or item ``key`` (a list,
    by index) when given and known — or (None, None) for a value that came from code."""
    if isinstance(value, LocatedDict):
        return value.where(key if isinstance(key, str) or key is None else str(key))
    if isinstance(value, LocatedList):
        items = getattr(value, "item_lines", [])
        if isinstance(key, int) and 0 <= key < len(items):
            return items[key]
        return value.line, value.column
    return None, None


class _Loader(yaml.SafeLoader):
    pass


def _mark(node: yaml.Node) -> tuple[int, int]:
    return node.start_mark.line + 1, node.start_mark.column + 1


def _construct_mapping(loader: _Loader, node: yaml.MappingNode) -> LocatedDict:
    loader.flatten_mapping(node)
    out = LocatedDict()
    out.line, out.column = _mark(node)
    out.key_lines = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if not isinstance(key, (str, int, float, bool)):
            raise ConfigError("mapping keys must be plain names", path=loader.name,
                              line=_mark(key_node)[0], column=_mark(key_node)[1])
        if key in out:
            raise ConfigError(f"key '{key}' appears twice in the same mapping", path=loader.name,
                              line=_mark(key_node)[0], column=_mark(key_node)[1], key=str(key))
        out[key] = loader.construct_object(value_node, deep=True)
        out.key_lines[key] = _mark(key_node)
    return out


def _construct_sequence(loader: _Loader, node: yaml.SequenceNode) -> LocatedList:
    out = LocatedList(loader.construct_object(child, deep=True) for child in node.value)
    out.line, out.column = _mark(node)
    out.item_lines = [_mark(child) for child in node.value]
    return out


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)


def load_located(path: str | Path) -> Any:
    """Parse a YAML file; a syntax error becomes a one-line ``ConfigError`` with file:line:col."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError("file not found", path=str(path)) from None
    except IsADirectoryError:
        raise ConfigError("is a directory, not a YAML file", path=str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"cannot read file: {exc}", path=str(path)) from None
    loader = _Loader(text)
    loader.name = str(path)
    try:
        return loader.get_single_data()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or exc.context or "invalid YAML"
        raise ConfigError(f"YAML syntax error: {problem}", path=str(path),
                          line=mark.line + 1 if mark else None,
                          column=mark.column + 1 if mark else None) from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"YAML error: {exc}", path=str(path)) from None
    finally:
        loader.dispose()
