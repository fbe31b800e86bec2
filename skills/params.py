"""Declared parameters: what a skill or a tree node accepts, checked before anything runs."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Sequence

from homeskills.errors import ConfigError
from homeskills.plugins import did_you_mean

__all__ = ["Param", "REQUIRED", "validate_params", "did_you_mean"]


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED: Any = _Required()
"""Default of a parameter that has none: the author must give it."""

_TYPE_NAMES = {float: "number", int: "integer", bool: "boolean", str: "string",
               list: "list", dict: "mapping"}


@dataclass(frozen=True)
class Param:
    """One declared parameter: name, type, default, one-line description and its valid range."""

    name: str
    type: type
    default: Any
    description: str
    low: float | None = None          # inclusive bounds for numbers
    high: float | None = None
    choices: Sequence[Any] | None = None

    @property
    def required(self) -> bool:
        return self.default is REQUIRED

    @property
    def type_name(self) -> str:
        return _TYPE_NAMES.get(self.type, self.type.__name__)

    def check(self, value: Any) -> Any:
        """Return ``value`` converted to this parameter's type, or raise ``ValueError`` with a
        message that says what would be valid."""
        t = self.type
        if t is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        ok = isinstance(value, t) and not (t in (int, float) and isinstance(value, bool))
        if not ok:
            raise ValueError(f"must be a {self.type_name}, got {type(value).__name__} {value!r}")
        if self.choices is not None and value not in self.choices:
            raise ValueError(f"must be one of {', '.join(map(repr, self.choices))}, got {value!r}")
        if self.low is not None and value < self.low:
            raise ValueError(f"must be >= {self.low}, got {value!r}")
        if self.high is not None and value > self.high:
            raise ValueError(f"must be <= {self.high}, got {value!r}")
        return value

    def describe(self) -> str:
        """One line for docs and ``--help``: ``name (type, default ...): description``."""
        default = "required" if self.required else f"default {self.default!r}"
        rng = ""
        if self.low is not None or self.high is not None:
            rng = f", range [{'' if self.low is None else self.low}, {'' if self.high is None else self.high}]"
        if self.choices is not None:
            rng = f", one of {', '.join(map(repr, self.choices))}"
        return f"{self.name} ({self.type_name}, {default}{rng}): {self.description}"


def validate_params(declared: Sequence[Param], given: Mapping[str, Any], *, owner: str,
                    path: str | None = None, lines: Mapping[str, int] | None = None,
                    line: int | None = None) -> dict[str, Any]:
    """Check ``given`` against ``declared``; return every parameter's value (defaults filled in).

    Errors name the owner, the key and what would be valid; ``path``/``lines`` add file:line.
    """
    by_name = {p.name: p for p in declared}
    lines = lines or {}
    for key in given:
        if key not in by_name:
            valid = ", ".join(by_name) or "none"
            raise ConfigError(f"parameter '{key}' is not known to {owner}{did_you_mean(key, by_name)}"
                              f" (valid: {valid})", path=path, line=lines.get(key, line), key=key)
    values: dict[str, Any] = {}
    for p in declared:
        if p.name in given:
            try:
                values[p.name] = p.check(given[p.name])
            except ValueError as exc:
                raise ConfigError(f"parameter '{p.name}' of {owner} {exc}", path=path,
                                  line=lines.get(p.name, line), key=p.name) from None
        elif p.required:
            raise ConfigError(f"{owner} needs parameter '{p.name}' ({p.describe()})", path=path,
                              line=line, key=p.name)
        else:
            values[p.name] = p.default
    return values
