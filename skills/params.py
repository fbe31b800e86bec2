"""Declared parameters: what a skill or a tree node accepts, checked before anything runs.

A thin layer over the one schema mechanism (:mod:`homeskills.schema`): a :class:`Param` is a
``homeskills.schema.Field``, and :func:`validate_params` is a :class:`~homeskills.schema.Schema`
worded for parameters (``parameter 'x' of skill 'y' must be ...``).
"""
from __future__ import annotations

from typing import Any, Mapping, Sequence

from homeskills.plugins import did_you_mean
from homeskills.schema import REQUIRED, At, Field, Schema

__all__ = ["Param", "REQUIRED", "validate_params", "did_you_mean"]

Param = Field
"""One declared parameter: ``Param(name, type, default, description, low=, high=, choices=)``;
``default`` :data:`REQUIRED` when the author must give it. ``check(value)`` converts or raises
``ValueError``; ``describe()`` is its line in docs and ``--help``."""


def validate_params(declared: Sequence[Param], given: Mapping[str, Any], *, owner: str,
                    path: str | None = None, lines: Mapping[str, Any] | None = None,
                    line: int | None = None) -> dict[str, Any]:
    """Check ``given`` against ``declared``; return every parameter's value (defaults filled in).

    Errors name the owner, the key and what would be valid; ``path`` adds the file, ``lines``
    (key → line or (line, column)) and ``line`` (the owner's own line) the position.
    """
    schema = Schema(declared, noun="parameter", owner=owner)
    return dict(schema.validate(given, At(file=path, line=line), positions=lines or {}))
