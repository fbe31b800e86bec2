"""Validated settings: what :meth:`homeskills.schema.Schema.validate` returns."""
from __future__ import annotations

from typing import Any, Iterator, Mapping

from homeskills.errors import ConfigError
from homeskills.fieldtypes import At
from homeskills.plugins import did_you_mean

__all__ = ["Values"]

_OWN = ("_data", "schema", "_at", "_places", "_items")


class Values(Mapping):
    """Validated settings: a read-only mapping that also reads as attributes
    (``mechanics.throw``), and remembers where each value was written (:meth:`at`), so checks
    that span several fields can still point at the right line (:meth:`error`)."""

    def __init__(self, data: dict[str, Any], schema: Any, at: At = At(),
                 places: Mapping[str, At] | None = None,
                 items: Mapping[str, list] | None = None):
        own = self.__dict__
        own.update(_data=dict(data), schema=schema, _at=at, _places=dict(places or {}),
                   _items=dict(items or {}))
        # Fields are plain instance attributes too: read in every physics step, they must be
        # as fast as a dataclass's (a name the mapping API uses stays reachable as values[name]).
        for name, value in own["_data"].items():
            if isinstance(name, str) and name.isidentifier() and not hasattr(Values, name) \
                    and name not in _OWN:
                own[name] = value

    def __getitem__(self, key: str) -> Any:
        return self._data[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__") or name in _OWN:
            raise AttributeError(name)
        data = self.__dict__.get("_data", {})
        raise AttributeError(f"no field '{name}'{did_you_mean(name, data)} "
                             f"(fields: {', '.join(data)})")

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("validated values are read-only; use replace()")

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Mapping) and dict(self) == dict(other)

    __hash__ = None   # type: ignore[assignment]

    def __repr__(self) -> str:
        return "{" + ", ".join(f"{k}: {v!r}" for k, v in self._data.items()) + "}"

    def __reduce__(self):
        return (Values, (self._data, self.schema, self._at, self._places, self._items))

    def __copy__(self) -> "Values":
        return self

    def __deepcopy__(self, memo: dict) -> "Values":
        return self

    def at(self, key: str | None = None, index: int | None = None) -> At:
        """Where the section (or its ``key``, or item ``index`` of that key's list) was written."""
        if key is None:
            return self._at
        if index is not None:
            items = self._items.get(key) or []
            if 0 <= index < len(items) and items[index] is not None:
                return items[index]
        return self._places.get(key, self._at)

    def section_at(self, key: str) -> At:
        """The place of the nested mapping under ``key``: its path below this section's, its
        position where the mapping was written (for validating it with another schema)."""
        return self.at(key).inside(key).of(self._data.get(key))

    def error(self, key: str | None, message: str, index: int | None = None) -> ConfigError:
        """A ConfigError about ``key`` (or item ``index`` of it), located where it was written."""
        return self.at(key, index).error(message, key)

    def replace(self, **changes: Any) -> "Values":
        """A copy with some values changed (not re-validated)."""
        return Values({**self._data, **changes}, self.schema, self._at, self._places,
                      self._items)
