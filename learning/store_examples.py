"""The examples part of :class:`learning.store.DeviceStore`: one labelled try per row.

An example is ``ok`` (a classifier learns from it) or ``wrong_state``: a failure that happened
because the device was in the other state (the robot believed the light was off, a person had
switched it off already). Those are kept, for the record, and never trained on; the belief
queries (:meth:`~ExampleQueries.last_success`, :meth:`~ExampleQueries.failure_streak`) and the
counts agree with that marking.
"""
from __future__ import annotations

import zlib
from typing import Iterable, Sequence

import numpy as np

from learning.errors import StoreError
from learning.store_records import ORIGINS, STATUSES, Example, npy_bytes, npy_load

__all__ = ["ExampleQueries"]

_COLUMNS = ("id, features, label, x, y, z, frame_id, pose_id, origin, stamp, tag, status, "
            "rx, ry, rz")
_NAN = float("nan")


def _marks(values: Sequence) -> str:
    return ", ".join("?" * len(values))


class ExampleQueries:
    """Reading and writing examples; mixed into DeviceStore (which gives ``_read``,
    ``_write`` and ``_snapshot``)."""

    def append(self, device: str, skill: str, example: Example) -> int:
        """Add one example in its own committed transaction; returns its id."""
        if example.origin not in ORIGINS:
            raise StoreError(f"example origin {example.origin!r} is not one of {ORIGINS}")
        point = np.asarray(example.point, dtype=np.float64).reshape(3)
        if not np.all(np.isfinite(point)):
            raise StoreError(f"example point must be finite; got {point.tolist()}")
        if example.label not in (0, 1):
            raise StoreError(f"example label must be 0/1 or a bool; got {example.label!r}")
        if example.status not in STATUSES or (example.status != "ok" and example.label):
            raise StoreError(f"example status {example.status!r} is not one of {STATUSES} "
                             f"('wrong_state' only for a failure)")
        reference = (None, None, None)
        if example.reference is not None:
            reference = tuple(float(v) for v in np.asarray(example.reference, float).reshape(3))
            if not all(np.isfinite(reference)):
                raise StoreError(f"example reference must be finite; got {list(reference)}")
        features = npy_bytes(np.asarray(example.features, dtype=np.float32).reshape(-1))
        row = (device, skill, features, int(bool(example.label)), *point.tolist(),
               example.frame_id, None if example.pose_id is None else int(example.pose_id),
               example.origin, float(example.stamp), example.tag, example.status,
               zlib.crc32(features), *reference)
        return self._write(lambda conn: conn.execute(
            "INSERT INTO examples (device, skill, features, label, x, y, z, frame_id, pose_id, "
            "origin, stamp, tag, status, crc, rx, ry, rz) "
            "VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)", row).lastrowid)

    def examples(self, device: str, skill: str, origin: str | None = None,
                 tag: str | None = None, status: str | None = None) -> list[Example]:
        """The examples of (device, skill) in insertion order, optionally by origin, tag and
        status (``'ok'``: only those a classifier learns from)."""
        sql = f"SELECT {_COLUMNS} FROM examples WHERE device = ? AND skill = ?"
        args: list = [device, skill]
        for column, value in (("origin", origin), ("tag", tag), ("status", status)):
            if value is not None:
                sql += f" AND {column} = ?"
                args.append(value)
        return [Example(npy_load(f), bool(lab), np.array([x, y, z]), fid, pid, org, st, tg, i,
                        status_, None if rx is None else np.array([rx, ry, rz]))
                for i, f, lab, x, y, z, fid, pid, org, st, tg, status_, rx, ry, rz
                in self._read(sql + " ORDER BY id", args)]

    def counts(self, device: str, skill: str) -> tuple[int, int]:
        """(failures, successes) a classifier of (device, skill) learns from (wrong-state
        failures left out; :meth:`label_balance` counts them)."""
        balance = self.label_balance(device, skill)
        return balance["negative"], balance["positive"]

    def label_balance(self, device: str, skill: str) -> dict[str, int]:
        """Stored labels of (device, skill): ``positive``, ``negative`` (usable failures) and
        ``wrong_state`` (failures caused by the device being in the other state)."""
        rows = self._read("SELECT label, status, count(*) FROM examples WHERE device = ? AND "
                          "skill = ? GROUP BY label, status", (device, skill))
        balance = {"positive": 0, "negative": 0, "wrong_state": 0}
        for label, status, n in rows:
            key = "wrong_state" if status == "wrong_state" else (
                "positive" if label else "negative")
            balance[key] += int(n)
        return balance

    def last_success(self, device: str, skills: Iterable[str]) -> str | None:
        """Which of ``skills`` has the newest successful example on ``device`` (None if none)."""
        newest = self.newest_success(device, skills)
        return newest[1] if newest else None

    def newest_success(self, device: str, skills: Iterable[str],
                       before_id: int | None = None) -> tuple[int, str] | None:
        """(id, skill) of the newest success of any of ``skills`` on ``device`` (older than
        example ``before_id`` if given), or None."""
        skills = list(skills)
        if not skills:
            return None
        sql = (f"SELECT id, skill FROM examples WHERE device = ? AND label = 1 AND skill "
               f"IN ({_marks(skills)})")
        args: list = [device, *skills]
        if before_id is not None:
            sql, args = sql + " AND id < ?", args + [int(before_id)]
        rows = self._read(sql + " ORDER BY id DESC LIMIT 1", args)
        return (int(rows[0][0]), rows[0][1]) if rows else None

    def failure_streak(self, device: str, skill: str, pair: Iterable[str]) -> int:
        """Usable failures of ``skill`` on ``device`` since the robot last learned the device's
        state: after the newest success of any skill of ``pair``, and after the newest
        wrong-state example of them (a belief check)."""
        pair = list(pair)
        (since,) = self._read(
            f"SELECT coalesce(max(id), 0) FROM examples WHERE device = ? AND skill "
            f"IN ({_marks(pair)}) AND (label = 1 OR status = 'wrong_state')", (device, *pair))[0]
        return int(self._read("SELECT count(*) FROM examples WHERE device = ? AND skill = ? "
                              "AND label = 0 AND status = 'ok' AND id > ?",
                              (device, skill, since))[0][0])

    def failures_in_a_row(self, device: str, skill: str) -> int:
        """Failures of ``skill`` on ``device`` (of any status) since its newest success: two
        counts in SQL, however long the store has grown."""
        (since,) = self._read("SELECT coalesce(max(id), 0) FROM examples WHERE device = ? AND "
                              "skill = ? AND label = 1", (device, skill))[0]
        return int(self._read("SELECT count(*) FROM examples WHERE device = ? AND skill = ? "
                              "AND id > ?", (device, skill, since))[0][0])

    def mark_wrong_state(self, device: str, skill: str, *, after_id: int,
                         before_id: int | None = None) -> int:
        """Mark the usable failures of (device, skill) with ``after_id < id < before_id`` (no
        upper bound when None) as ``wrong_state``: kept, never trained on. Returns how many."""
        upper = (1 << 62) if before_id is None else int(before_id)
        return self._write(lambda conn: conn.execute(
            "UPDATE examples SET status = 'wrong_state' WHERE device = ? AND skill = ? AND "
            "label = 0 AND status = 'ok' AND id > ? AND id < ?",
            (device, skill, int(after_id), upper)).rowcount)

    def newest_id(self, device: str, skill: str) -> int:
        """The id of the newest example of (device, skill); 0 when there is none."""
        return int(self._read("SELECT coalesce(max(id), 0) FROM examples WHERE device = ? AND "
                              "skill = ?", (device, skill))[0][0])

    def delete_examples(self, ids: Iterable[int]) -> int:
        """Delete examples by id; returns how many were deleted."""
        ids = [int(i) for i in ids]
        return self._write(lambda conn: sum(
            conn.execute("DELETE FROM examples WHERE id = ?", (i,)).rowcount for i in ids))

    def discard(self, tag: str, device: str | None = None, skill: str | None = None) -> int:
        """Delete every example carrying ``tag`` (e.g. one evaluation trial's retry data)."""
        if not tag:
            raise StoreError("discard needs a non-empty tag (untagged examples are permanent)")
        sql, args = "DELETE FROM examples WHERE tag = ?", [tag]
        if device is not None:
            sql, args = sql + " AND device = ?", args + [device]
        if skill is not None:
            sql, args = sql + " AND skill = ?", args + [skill]
        return self._write(lambda conn: conn.execute(sql, args).rowcount)

    def example_arrays(self, device: str, skill: str, *,
                       usable_only: bool = True) -> dict[str, np.ndarray]:
        """What a classifier of (device, skill) is fitted on, read in one snapshot, in
        insertion order — by default only the usable examples (no wrong-state failures):
        ``features`` (n, D) float32 raw features, ``labels`` (n,), ``points`` (n, 3),
        ``references`` (n, 3; NaN where an example has none), ``ids`` and ``origins``."""
        sql = ("SELECT id, features, label, x, y, z, rx, ry, rz, origin FROM examples "
               "WHERE device = ? AND skill = ?")
        if usable_only:
            sql += " AND status = 'ok'"
        with self._snapshot():
            rows = self._read(sql + " ORDER BY id", (device, skill))
        if not rows:
            return {"features": np.zeros((0, 0), np.float32), "labels": np.zeros(0, np.int64),
                    "points": np.zeros((0, 3)), "references": np.zeros((0, 3)),
                    "ids": np.zeros(0, np.int64), "origins": np.zeros(0, dtype=object)}
        return {"features": np.stack([npy_load(r[1]) for r in rows]).astype(np.float32,
                                                                             copy=False),
                "labels": np.array([r[2] for r in rows], dtype=np.int64),
                "points": np.array([r[3:6] for r in rows], dtype=np.float64),
                "references": np.array([[_NAN if v is None else v for v in r[6:9]]
                                        for r in rows], dtype=np.float64),
                "ids": np.array([r[0] for r in rows], dtype=np.int64),
                "origins": np.array([r[9] for r in rows], dtype=object)}

    def example_positions(self, device: str, skill: str
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Where each usable example of (device, skill) was tried: points (n, 3), the located
        references (n, 3; NaN where none) and labels (n,), without loading the features."""
        points, references, labels, _ = self.example_places(device, skill)
        return points, references, labels

    def example_places(self, device: str, skill: str, *, newest_per_class: int = 0,
                       located_only: bool = False
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`example_positions` and each example's origin ('tour', 'practice', …), in
        insertion order. ``newest_per_class`` > 0: only the newest that many successes and
        that many failures (read from the end of the table, so a store that has grown for years
        costs no more); ``located_only``: only examples with a located reference."""
        sql = ("SELECT id, x, y, z, rx, ry, rz, label, origin FROM examples WHERE "
               "device = ? AND skill = ? AND status = 'ok'")
        if located_only:
            sql += " AND rx IS NOT NULL"
        if newest_per_class > 0:
            with self._snapshot():
                rows = [r for label in (0, 1) for r in self._read(
                    sql + " AND label = ? ORDER BY id DESC LIMIT ?",
                    (device, skill, label, int(newest_per_class)))]
            rows.sort(key=lambda r: r[0])
        else:
            rows = self._read(sql + " ORDER BY id", (device, skill))
        if not rows:
            return (np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0, np.int64),
                    np.zeros(0, dtype=object))
        a = np.array([[_NAN if v is None else v for v in r[1:8]] for r in rows],
                     dtype=np.float64)
        return (a[:, :3], a[:, 3:6], a[:, 6].astype(np.int64),
                np.array([r[8] for r in rows], dtype=object))

    def state_key(self, device: str, skill: str) -> tuple:
        """Changes whenever what a classifier of (device, skill) learns from changes:
        (usable count, newest usable id, usable positives, skill record version)."""
        with self._snapshot():
            count, max_id, n_pos = self._read(
                "SELECT count(*), coalesce(max(id), 0), coalesce(sum(label), 0) FROM examples "
                "WHERE device = ? AND skill = ? AND status = 'ok'", (device, skill))[0]
            version = self._read("SELECT version FROM skills WHERE device = ? AND skill = ?",
                                 (device, skill))
        return int(count), int(max_id), int(n_pos), int(version[0][0]) if version else -1
