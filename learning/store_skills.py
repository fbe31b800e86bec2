"""The skills part of :class:`learning.store.DeviceStore`: per (device, skill), the PCA
basis, hyperparameters and feature settings, and named groups of arrays (e.g. the device's
landmark) — everything but the examples."""
from __future__ import annotations

import json
import time
from typing import Any, Mapping

import numpy as np

from learning.errors import StoreError
from learning.pca import PCABasis
from learning.store_records import SkillRecord, npy_bytes, npy_load

__all__ = ["SkillQueries"]


class SkillQueries:
    """Reading and writing skill records; mixed into DeviceStore (which gives ``_read`` and
    ``_write``). The basis's arrays are stored under plain names, a group's arrays under
    ``group.name``."""

    def set_skill(self, device: str, skill: str, *, basis: PCABasis | None = None,
                  hyperparams: Mapping[str, Any] | None = None,
                  features: Mapping[str, Any] | None = None) -> None:
        """Create or update the skill record; only the given parts change."""
        arrays = basis.to_arrays() if basis is not None else None

        def upsert(conn):
            conn.execute("INSERT OR IGNORE INTO skills (device, skill, updated) VALUES (?,?,?)",
                         (device, skill, time.time()))
            if hyperparams is not None:
                conn.execute("UPDATE skills SET hyperparams = ? WHERE device = ? AND skill = ?",
                             (json.dumps(dict(hyperparams)), device, skill))
            if features is not None:
                conn.execute("UPDATE skills SET features = ? WHERE device = ? AND skill = ?",
                             (json.dumps(dict(features)), device, skill))
            if arrays is not None:
                conn.execute("DELETE FROM skill_arrays WHERE device = ? AND skill = ? AND "
                             "instr(name, '.') = 0", (device, skill))
                conn.executemany("INSERT INTO skill_arrays VALUES (?,?,?,?)",
                                 [(device, skill, k, npy_bytes(v)) for k, v in arrays.items()])
            conn.execute("UPDATE skills SET version = version + 1, updated = ? "
                         "WHERE device = ? AND skill = ?", (time.time(), device, skill))

        self._write(upsert)

    def skill_record(self, device: str, skill: str) -> SkillRecord | None:
        """The stored basis, hyperparameters and feature settings, or None if never set."""
        rows = self._read("SELECT hyperparams, features, version, updated FROM skills "
                          "WHERE device = ? AND skill = ?", (device, skill))
        if not rows:
            return None
        hyperparams, features, version, updated = rows[0]
        arrays = {k: npy_load(b) for k, b in self._read(
            "SELECT name, npy FROM skill_arrays WHERE device = ? AND skill = ? AND "
            "instr(name, '.') = 0", (device, skill))}
        basis = PCABasis.from_arrays(arrays) if arrays else None
        return SkillRecord(device, skill, basis, json.loads(hyperparams), json.loads(features),
                           version, updated)

    def set_skill_arrays(self, device: str, skill: str, group: str,
                         arrays: Mapping[str, np.ndarray], *, refit: bool = True) -> None:
        """Store named arrays of (device, skill) under ``group`` (e.g. its landmark), replacing
        that group's previous arrays; the skill record's version goes up (its classifiers are
        refitted) unless ``refit`` is False — for arrays no classifier learns from, written at
        every capture (where the device was seen)."""
        if not group or "." in group:
            raise StoreError(f"an array group is a non-empty name without dots; got {group!r}")
        rows = [(device, skill, f"{group}.{k}", npy_bytes(np.asarray(v)))
                for k, v in arrays.items()]

        def upsert(conn):
            conn.execute("INSERT OR IGNORE INTO skills (device, skill, updated) VALUES (?,?,?)",
                         (device, skill, time.time()))
            conn.execute("DELETE FROM skill_arrays WHERE device = ? AND skill = ? AND "
                         "substr(name, 1, ?) = ?", (device, skill, len(group) + 1, f"{group}."))
            conn.executemany("INSERT INTO skill_arrays VALUES (?,?,?,?)", rows)
            if refit:
                conn.execute("UPDATE skills SET version = version + 1, updated = ? "
                             "WHERE device = ? AND skill = ?", (time.time(), device, skill))

        self._write(upsert)

    def skill_arrays(self, device: str, skill: str, group: str) -> dict[str, np.ndarray]:
        """The arrays stored under ``group`` for (device, skill); empty when none."""
        prefix = f"{group}."
        return {name[len(prefix):]: npy_load(b) for name, b in self._read(
            "SELECT name, npy FROM skill_arrays WHERE device = ? AND skill = ? AND "
            "substr(name, 1, ?) = ?", (device, skill, len(prefix), prefix))}
