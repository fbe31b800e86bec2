"""The types a :class:`~homeskills.schema.Field` can have, and where a value was written.

Plain Python types (``float``, ``int``, ``bool``, ``str``, ``list``, ``dict``, any class) are read
by :func:`read_scalar`; the structured types :class:`Vector`, :class:`ListOf` and
:class:`Section` read their parts and locate a bad part where it was written. :class:`At` is a
place in a file and makes the one error template
(``file:line:col: path: message``). Part of :mod:`homeskills.schema`, which re-exports all of it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping

from homeskills.errors import ConfigError
from homeskills.located import position_of
from homeskills.plugins import did_you_mean

if TYPE_CHECKING:  # pragma: no cover
    from homeskills.schema import Field, Schema

__all__ = ["At", "Invalid", "Vector", "ListOf", "Section", "Structured", "type_name",
           "type_label", "read_scalar", "shown_value", "number_text"]

_TYPE_NAMES = {float: "number", int: "integer", bool: "boolean", str: "string", list: "list",
               dict: "mapping"}


def type_name(value: Any) -> str:
    """What a value is, in the words of a YAML author: number, string, list, mapping, ..."""
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, int):
        return "integer"
    if isinstance(value, float):
        return "number"
    if isinstance(value, str):
        return "string"
    if isinstance(value, (list, tuple)):
        return "list"
    if isinstance(value, Mapping):
        return "mapping"
    return type(value).__name__


def shown_value(value: Any) -> str:
    """``string 'north'``, ``list [1, 2]``: the value as an error message quotes it."""
    if isinstance(value, Mapping):
        text = "{" + ", ".join(f"{k}: {v!r}" for k, v in value.items()) + "}"
    elif isinstance(value, (list, tuple)):
        text = repr(list(value))
    else:
        text = repr(value)
    return f"{type_name(value)} {text if len(text) <= 60 else text[:57] + '...'}"


def number_text(x: float) -> str:
    return repr(x) if isinstance(x, float) else str(x)


def _join(path: str, part: str) -> str:
    return f"{path}/{part}" if path else part


class Invalid(ValueError):
    """A value broke its field's rule (raised by :meth:`Field.check`, where there is no file)."""


@dataclass(frozen=True)
class At:
    """A place: the file, the path of the section inside it (``devices/orange_switch``) and
    the line and column. ``error`` makes the one located message template."""

    file: str | None = None
    path: str = ""
    line: int | None = None
    column: int | None = None

    def error(self, message: str, key: str | None = None) -> ConfigError:
        text = f"{self.path}: {message}" if self.path else message
        return ConfigError(text, path=self.file, line=self.line, column=self.column, key=key)

    def of(self, container: Any, key: Any = None) -> "At":
        """The same section, positioned at ``container`` (or its key / item ``key``) when that
        is located; otherwise here."""
        line, column = position_of(container, key)
        if line is None:
            return self
        return At(self.file, self.path, line, column)

    def inside(self, part: str) -> "At":
        """The section ``part`` below this one (same position until :meth:`of` moves it)."""
        return At(self.file, _join(self.path, part), self.line, self.column)


def _fail(at: At | None, label: str, message: str, key: str | None) -> None:
    if at is None:
        raise Invalid(message)
    raise at.error(f"{label} {message}" if label else message, key)


# --------------------------------------------------------------------------------------------
# Structured types
# --------------------------------------------------------------------------------------------

class Structured:
    """A type with parts: reads a value into Python, raising located errors."""

    name = "value"

    def read(self, value: Any, field: "Field", at: At | None, label: str,
             item_ats: list | None) -> Any:
        raise NotImplementedError


@dataclass(frozen=True)
class Vector(Structured):
    """``n`` numbers, e.g. a position ``[x, y, z]``; read as a tuple of floats. The field's
    ``low``/``high`` bound every item."""

    n: int

    @property
    def name(self) -> str:
        return f"list of {self.n} numbers"

    def read(self, value, field, at, label, item_ats):
        if not isinstance(value, (list, tuple)) or len(value) != self.n:
            got = f"{len(value)} items" if isinstance(value, (list, tuple)) else shown_value(value)
            _fail(at, label, f"must be a list of {self.n} numbers, got {got}", field.name)
        out = []
        part = "value" if " item " in f"{label} " else "item"   # inside a list: 'item 2, value 3'
        for i, item in enumerate(value):
            where = at.of(value, i) if at is not None else None
            name = f"{label}, {part} {i + 1}" if part == "value" else f"{label} item {i + 1}"
            out.append(read_scalar(float, item, field, where, name.strip(" ,"),
                                    f"{part} {i + 1} "))
        return tuple(out)


@dataclass(frozen=True)
class ListOf(Structured):
    """A list whose items are all of ``item`` (a type, a :class:`Vector` or a
    :class:`Section`), with ``min_items`` to ``max_items`` of them; read as a tuple."""

    item: Any
    min_items: int = 0
    max_items: int | None = None

    @property
    def name(self) -> str:
        return f"list of {type_label(self.item)}s"

    def read(self, value, field, at, label, item_ats):
        if not isinstance(value, (list, tuple)):
            _fail(at, label, f"must be a {self.name}, got {shown_value(value)}", field.name)
        n = len(value)
        if n < self.min_items or (self.max_items is not None and n > self.max_items):
            want = (f"{self.min_items}" if self.max_items == self.min_items else
                    f"{self.min_items} to {self.max_items}" if self.max_items is not None else
                    f"at least {self.min_items}")
            _fail(at, label, f"must hold {want} items, got {n}", field.name)
        out = []
        for i, item in enumerate(value):
            where = at.of(value, i) if at is not None else None
            if isinstance(self.item, Section):
                out.append(self.item.read_item(item, field, where, i))
            elif isinstance(self.item, Structured):
                out.append(self.item.read(item, field, where, f"{label} item {i + 1}".strip(),
                                          None))
            else:
                out.append(read_scalar(self.item, item, field, where,
                                        f"{label} item {i + 1}".strip(), f"item {i + 1} "))
            if item_ats is not None:
                item_ats.append(where)
        return tuple(out)


@dataclass(frozen=True)
class Section(Structured):
    """A nested mapping checked by its own ``schema``; read as :class:`Values`. In a
    :class:`ListOf`, items are named by their ``schema.name_key`` field in paths
    (``devices/orange_switch``), else by position (``walls[3]``)."""

    schema: "Schema"
    name = "mapping"

    def read(self, value, field, at, label, item_ats):
        where = (at or At()).inside(field.name).of(value)
        return self.schema.validate(value, where)

    def read_item(self, value, field, at, index):
        key = self.schema.name_key
        name = value.get(key) if key and isinstance(value, Mapping) else None
        part = f"{field.name}/{name}" if isinstance(name, str) and name else \
            f"{field.name}[{index + 1}]"
        base = at or At()
        return self.schema.validate(value, At(base.file, _join(base.path, part), base.line,
                                              base.column))


def type_label(t: Any) -> str:
    if isinstance(t, Structured):
        return t.name
    return _TYPE_NAMES.get(t, getattr(t, "__name__", str(t)))


def read_scalar(t: Any, value: Any, field: "Field", at: At | None, label: str,
                 prefix: str = "") -> Any:
    """``value`` as type ``t`` within the field's range and choices (the rules of one value)."""
    def bad(message: str) -> None:
        _fail(at, label, message if at is not None else prefix + message, field.name)

    if t is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            bad(f"must be a number, got {shown_value(value)}")
        value = float(value)
        if not math.isfinite(value):
            bad(f"must be a finite number, got {value!r}")
    elif t is int:
        if isinstance(value, bool) or not isinstance(value, int):
            bad(f"must be an integer, got {shown_value(value)}")
    elif t is bool:
        if not isinstance(value, bool):
            bad(f"must be a boolean (true or false), got {shown_value(value)}")
    elif t is not Any and t is not object and isinstance(t, type):
        if not isinstance(value, t) or (t in (int, float) and isinstance(value, bool)):
            bad(f"must be a {type_label(t)}, got {shown_value(value)}")
    if field.choices is not None and value not in field.choices:
        hint = did_you_mean(value, [str(c) for c in field.choices]) if isinstance(value, str) \
            else ""
        bad(f"must be one of {', '.join(map(repr, field.choices))}, got {value!r}{hint}")
    if field.low is not None or field.high is not None:
        low, high = field.low, field.high
        if (low is not None and value < low) or (high is not None and value > high):
            if low is not None and high is not None:
                bad(f"must be between {number_text(low)} and {number_text(high)}, got {value!r}")
            elif low is not None:
                bad(f"must be >= {number_text(low)}, got {value!r}")
            else:
                bad(f"must be <= {number_text(high)}, got {value!r}")
    return value
