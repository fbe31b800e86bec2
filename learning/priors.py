"""Starting a new device from what the robot learned on others of its kind.

A second toggle switch has its success band where the first one has it, relative to the
device: the robot's geometric examples (where each try was, relative to the device's located
reference) carry over. :class:`PriorSource` collects, for a device kind and a skill, the
examples of every *other* device of that kind in one or more stores, with where they came from.
:func:`prior_weights` says how much they count beside the device's own examples: fully at
first, less as the device's own labels come in, so that its own labels take over.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

import numpy as np

__all__ = ["PriorExamples", "PriorSource", "prior_weights", "PRIOR_MODES"]

PRIOR_MODES = ("auto", "none")


@dataclass(frozen=True, eq=False)
class PriorExamples:
    """Examples borrowed from other devices: geometry (n, 3) relative to each device's located
    reference, labels (n,), and ``sources`` (n,) 'home/device' of each."""

    geometry: np.ndarray
    labels: np.ndarray
    sources: np.ndarray

    def __len__(self) -> int:
        return len(self.labels)

    @property
    def devices(self) -> list[str]:
        """The devices the examples came from."""
        return sorted(set(self.sources.tolist()))

    @classmethod
    def empty(cls) -> "PriorExamples":
        return cls(np.zeros((0, 3)), np.zeros(0, np.int64), np.zeros(0, dtype=object))


@dataclass
class PriorSource:
    """The stores to borrow examples from: ``stores`` (open DeviceStores; the session's own
    store may be one of them) and ``paths`` (store files, opened read-only on first use).
    ``exclude`` holds 'home/device' names never to borrow from (an evaluation's held-out
    device)."""

    stores: list[Any] = field(default_factory=list)
    paths: list[Path] = field(default_factory=list)
    exclude: set[str] = field(default_factory=set)
    _opened: list[Any] | None = None
    _cache: dict = field(default_factory=dict)

    def _all_stores(self) -> list[Any]:
        if self._opened is None:
            from learning.store import DeviceStore
            self._opened = [DeviceStore.open(p, read_only=True) for p in self.paths]
        return list(self.stores) + self._opened

    def examples(self, kind: str, skill: str, *, home: str, device: str) -> PriorExamples:
        """Examples of ``skill`` on the other devices of ``kind`` (not ``home/device``)."""
        key = (kind, skill, home, device)
        if key in self._cache:
            return self._cache[key]
        geometry, labels, sources = [], [], []
        for store in self._all_stores():
            for record in store.devices():
                name = f"{record.home}/{record.name}"
                if record.kind != kind or name == f"{home}/{device}" or name in self.exclude:
                    continue
                if skill not in record.skills:
                    continue
                points, references, y = store.example_positions(record.name, skill)
                g = points - references
                usable = np.all(np.isfinite(g), axis=1)
                geometry.append(g[usable])
                labels.append(y[usable])
                sources.append(np.full(int(usable.sum()), name, dtype=object))
        found = PriorExamples.empty() if not labels else PriorExamples(
            np.vstack(geometry), np.concatenate(labels), np.concatenate(sources))
        # the store of the session grows while it learns: cache only the files' examples
        if not self.stores:
            self._cache[key] = found
        return found

    def close(self) -> None:
        for store in self._opened or []:
            store.close()
        self._opened = None

    @classmethod
    def from_paths(cls, paths: Iterable[str | Path], *, stores: Iterable[Any] = (),
                   exclude: Iterable[str] = ()) -> "PriorSource":
        return cls(list(stores), [Path(p) for p in paths], set(exclude))


def prior_weights(n_prior: int, n_own: int, *, weight: float, half: float) -> np.ndarray:
    """The weight of each borrowed example when the device has ``n_own`` labels of its own:
    ``weight`` · half / (half + n_own) — equal to ``weight`` before the first own label and
    halved once the device has ``half`` labels."""
    return np.full(n_prior, weight * half / (half + max(0, n_own)), dtype=np.float64)
