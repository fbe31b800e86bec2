"""Declared fields, and the one validator for everything a person writes.

A :class:`Field` declares one setting: its name, type, default (or :data:`REQUIRED`), a one-line
description and its valid range or choices. A :class:`Schema` is a set of fields;
``schema.validate(data, at)`` checks a mapping that came from YAML (or from code), fills in the
defaults and returns :class:`Values`. Home files, device kinds' mechanics and appearance, skill
and tree-node parameters and robot settings are all declared and checked this way, so every
mistake reads the same — one line, located::

    aware_home.yaml:93:5: devices/orange_switch: unknown key 'facng' — did you mean 'facing'? (valid: ...)
    aware_home.yaml:90:5: devices/orange_switch: 'facing' must be a number, got string 'north'

Types: ``float`` (a number; integers are accepted), ``int``, ``bool``, ``str``, ``list``,
``dict``, any other class (an ``isinstance`` check), and the structured types :class:`Vector`
(n numbers), :class:`ListOf` (a list of one type) and :class:`Section` (a nested mapping with
its own schema). Messages never name internal classes: a value is a "number", a "string", a
"mapping", a "list".
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable, Iterator, Mapping, Sequence

from homeskills.fieldtypes import (At, Invalid, ListOf, Section, Structured, Vector,
                                   number_text, read_scalar, shown_value, type_label, type_name)
from homeskills.plugins import did_you_mean
from homeskills.values import Values

__all__ = ["REQUIRED", "Field", "Schema", "Values", "At", "Invalid", "Vector", "ListOf",
           "Section", "type_name"]


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED: Any = _Required()
"""Default of a field that has none: the author must give it."""

# --------------------------------------------------------------------------------------------
# Fields and schemas
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Field:
    """One declared setting: name, type, default, one-line description and its valid range.

    ``low``/``high`` are inclusive bounds for numbers (for a :class:`Vector`, of every item);
    ``choices`` the allowed values. ``skills.Param`` is this class.
    """

    name: str
    type: Any
    default: Any = REQUIRED
    description: str = ""
    low: float | None = None
    high: float | None = None
    choices: Sequence[Any] | None = None

    @property
    def required(self) -> bool:
        return self.default is REQUIRED

    @property
    def type_name(self) -> str:
        return type_label(self.type)

    def read(self, value: Any, at: At | None, label: str | None = None,
             item_ats: list | None = None) -> Any:
        """``value`` converted to this field's type; a ConfigError located at ``at`` (or an
        :class:`Invalid` when ``at`` is None) says what would be valid."""
        label = f"'{self.name}'" if label is None else label
        if isinstance(self.type, Structured):
            return self.type.read(value, self, at, label, item_ats)
        return read_scalar(self.type, value, self, at, label)

    def check(self, value: Any) -> Any:
        """``value`` converted to this field's type, or :class:`Invalid` (a ``ValueError``)
        whose message says what would be valid (``must be >= 0.0, got -1.0``)."""
        return self.read(value, None, "")

    def describe(self) -> str:
        """One line for docs and ``--help``: ``name (type, default ...): description``."""
        default = "required" if self.required else f"default {self.default!r}"
        rng = ""
        if self.low is not None or self.high is not None:
            low = "" if self.low is None else number_text(self.low)
            high = "" if self.high is None else number_text(self.high)
            rng = f", range [{low}, {high}]"
        if self.choices is not None:
            rng = f", one of {', '.join(map(repr, self.choices))}"
        return f"{self.name} ({self.type_name}, {default}{rng}): {self.description}"


class Schema:
    """The fields of one mapping, and :meth:`validate` that checks a mapping against them.

    ``noun`` and ``owner`` word the messages: a home file section says ``unknown key 'x'``;
    parameters (``noun='parameter'``, ``owner="skill 'rocker.on'"``) say ``parameter 'x' is not
    known to skill 'rocker.on'``. ``name_key`` names the field that names an item of a list of
    such mappings in error paths.
    """

    def __init__(self, fields: Iterable[Field] = (), *, noun: str = "key",
                 owner: str | None = None, name_key: str | None = None):
        self.fields: tuple[Field, ...] = tuple(fields)
        self.by_name = {f.name: f for f in self.fields}
        if len(self.by_name) != len(self.fields):
            names = [f.name for f in self.fields]
            dupes = sorted({n for n in names if names.count(n) > 1})
            raise ValueError(f"a schema declares each field once; twice: {', '.join(dupes)}")
        self.noun, self.owner, self.name_key = noun, owner, name_key

    def __iter__(self) -> Iterator[Field]:
        return iter(self.fields)

    def __len__(self) -> int:
        return len(self.fields)

    def __contains__(self, name: object) -> bool:
        return name in self.by_name

    def __repr__(self) -> str:
        return f"Schema({', '.join(self.by_name)})"

    @property
    def names(self) -> list[str]:
        return list(self.by_name)

    def extended(self, fields: Iterable[Field]) -> "Schema":
        """This schema plus ``fields`` (same wording)."""
        return Schema((*self.fields, *fields), noun=self.noun, owner=self.owner,
                      name_key=self.name_key)

    def describe(self) -> list[str]:
        """One :meth:`Field.describe` line per field."""
        return [f.describe() for f in self.fields]

    def defaults(self) -> "Values":
        """Every field at its default (an error if a field is required)."""
        return self.validate({})

    # --- validation -------------------------------------------------------------------------
    def validate(self, data: Any, at: At = At(),
                 positions: Mapping[str, Any] | None = None) -> "Values":
        """Check ``data`` (a mapping, or None for an empty one) and return :class:`Values` with
        every field, defaults filled in. ``at`` is the section's place; keys are located from
        ``data`` itself when it came from YAML, else from ``positions`` (key → line or
        (line, column)). Raises one located ConfigError for the first problem."""
        if isinstance(data, Values) and data.schema is self:
            return data
        if data is None:
            data = {}
        if not isinstance(data, Mapping):
            raise at.error(f"must be a mapping of {self.noun}: value, got {shown_value(data)}")
        at = at.of(data)

        def key_at(key: str) -> At:
            if positions and key in positions:
                where = positions[key]
                line, column = where if isinstance(where, tuple) else (where, None)
                return At(at.file, at.path, line, column)
            return at.of(data, key)

        for key in data:
            if key not in self.by_name:
                raise key_at(str(key)).error(self._unknown(str(key)), str(key))
        values: dict[str, Any] = {}
        places: dict[str, At] = {}
        items: dict[str, list] = {}
        for f in self.fields:
            if f.name in data:
                where = key_at(f.name)
                items[f.name] = []
                values[f.name] = f.read(data[f.name], where, self._label(f.name),
                                        items[f.name])
                places[f.name] = where
            elif f.required:
                raise at.error(self._missing(f), f.name)
            else:
                places[f.name] = at
                values[f.name] = (f.read(f.default, at, self._label(f.name))
                                  if isinstance(f.type, Structured) and f.default is not None
                                  else f.default)
        return Values(values, self, at, places, items)

    def _label(self, name: str) -> str:
        if self.owner:
            return f"{self.noun} '{name}' of {self.owner}"
        return f"'{name}'"

    def _unknown(self, key: str) -> str:
        valid = ", ".join(self.by_name) or "none"
        if self.owner:
            return (f"{self.noun} '{key}' is not known to {self.owner}"
                    f"{did_you_mean(key, self.by_name)} (valid: {valid})")
        return f"unknown {self.noun} '{key}'{did_you_mean(key, self.by_name)} (valid: {valid})"

    def _missing(self, f: Field) -> str:
        if self.owner:
            return f"{self.owner} needs {self.noun} '{f.name}' ({f.describe()})"
        what = f": {f.description}" if f.description else ""
        return f"missing {self.noun} '{f.name}' ({f.type_name}{what})"
