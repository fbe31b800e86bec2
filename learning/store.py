"""The persistent per-device store: one SQLite file (WAL) holding what the robot has learned.

What is in it: devices (the home tour's output and per-pose convergence), skills (PCA basis,
SVM hyperparameters, feature settings), examples (one per tried point: features, label, 3D point,
where it came from, whether a classifier may learn from it), runs (every operation: tree,
device, skill, tries, outcome, reason, time) and practice visits (where training stands). The
examples are the truth; a classifier is fitted from them by :class:`learning.models.SkillModels`.

Arrays are stored as ``.npy`` bytes and loaded with ``allow_pickle=False``, metadata as JSON, so a
store file from elsewhere cannot run code. Every write is its own transaction, committed (and, with
the default ``synchronous='FULL'``, synced) before the call returns. The newest transactions
live in ``<store>-wal`` beside the file until SQLite copies them in: copy a store with
:meth:`DeviceStore.backup`, never the file alone.
"""
from __future__ import annotations

import contextlib
import json
import os
import sqlite3
import time
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from learning import store_file, store_schema
from learning.errors import StoreError
from learning.store_examples import ExampleQueries
from learning.store_skills import SkillQueries
from learning.store_records import (ORIGINS, RUN_OUTCOMES, STATUSES, DeviceRecord, Example,
                                    RunRecord, SkillRecord, Visit)
from learning.store_schema import APPLICATION_ID, MAGIC, MIGRATIONS

__all__ = ["DeviceStore", "DeviceRecord", "SkillRecord", "Example", "RunRecord", "Visit",
           "ORIGINS", "STATUSES", "RUN_OUTCOMES", "SCHEMA_VERSION", "MAGIC", "APPLICATION_ID",
           "MIGRATIONS"]

SCHEMA_VERSION = store_schema.schema_version()
"""The schema version this code writes (when it was imported)."""


def _pose_tuple(pose) -> tuple[float, float, float]:
    if all(hasattr(pose, a) for a in ("x", "y", "theta")):
        return float(pose.x), float(pose.y), float(pose.theta)
    values = tuple(float(v) for v in pose)
    if len(values) != 3:
        raise ValueError(f"a pose is (x, y, theta); got {pose!r}")
    return values


def _is_busy(e: sqlite3.OperationalError) -> bool:
    text = str(e).lower()
    return "locked" in text or "busy" in text


class DeviceStore(ExampleQueries, SkillQueries):
    """Read and write one store file. Open with :meth:`open`; use as a context manager.
    The example queries (append, examples, counts, ...) are in
    :class:`learning.store_examples.ExampleQueries`."""

    def __init__(self, conn: sqlite3.Connection, path: Path, read_only: bool):
        self._conn = conn
        self.path = path
        self.read_only = read_only

    # ---------------------------------------------------------------- opening and closing
    @classmethod
    def open(cls, path, *, read_only: bool = False, timeout_s: float = 30.0,
             synchronous: str = "FULL") -> "DeviceStore":
        """Open the store at ``path``, creating it (and its folder) or migrating an older
        schema if needed.

        Everything is checked before SQLite may write: the folder (created if missing; a file
        in its place is an error), the contents (a file that is not a homeskills store, one
        written by a newer schema, or a damaged one raises :class:`StoreError`), and whether the
        file and its folder are writable. A refused file is left byte-identical with no
        ``-wal`` / ``-shm`` beside it. ``read_only=True`` never writes (and needs an existing,
        current store; it also reads a store in a read-only folder).
        """
        path = Path(path)
        if synchronous.upper() not in ("FULL", "NORMAL", "EXTRA"):
            raise StoreError(f"synchronous must be FULL, NORMAL or EXTRA; got {synchronous!r}")
        if path.is_dir():
            raise StoreError(f"{path}: is a directory, not a device store file")
        store_file.prepare_folder(path, create=not read_only)
        before = store_file.existing_sidecars(path)
        try:
            exists = path.exists() and path.stat().st_size > 0
            if exists:
                store_file.inspect(path)
            elif read_only:
                raise StoreError(f"{path}: no device store there to open read-only")
            if not read_only:
                store_file.check_writable(path, exists)
            conn = cls._connect(path, read_only, timeout_s, synchronous.upper())
        except OSError as e:
            store_file.remove_new_sidecars(path, before)
            raise StoreError(f"{path}: cannot read the device store: {e.strerror or e}") from None
        except StoreError:
            store_file.remove_new_sidecars(path, before)
            raise
        store = cls(conn, path, read_only)
        try:
            store._prepare_schema()
        except BaseException:
            conn.close()
            raise
        return store

    @staticmethod
    def _connect(path: Path, read_only: bool, timeout_s: float,
                 synchronous: str) -> sqlite3.Connection:
        conn = None
        try:
            if read_only:
                # in a read-only folder SQLite cannot create -shm: read the file as it is
                immutable = (not store_file.sidecars(path)[0].exists()
                             and not store_file.folder_writable(path))
                conn = sqlite3.connect(store_file.sqlite_uri(path, immutable=immutable),
                                       uri=True, timeout=timeout_s, isolation_level=None)
                conn.execute("PRAGMA query_only = 1")
                conn.execute("PRAGMA user_version").fetchone()
            else:
                conn = sqlite3.connect(str(path), timeout=timeout_s, isolation_level=None)
                conn.execute(f"PRAGMA busy_timeout = {int(timeout_s * 1000)}")
                conn.execute("PRAGMA journal_mode = WAL")
                conn.execute(f"PRAGMA synchronous = {synchronous}")
            return conn
        except sqlite3.Error as e:
            if conn is not None:
                conn.close()
            raise StoreError(f"{path}: cannot open the device store: "
                             f"{store_file.explain(path, e)}") from None

    def _prepare_schema(self) -> None:
        target = store_schema.schema_version()
        version = self._read("PRAGMA user_version")[0][0]
        if self.read_only:
            if version != target:
                raise StoreError(f"{self.path}: store schema v{version} needs migrating to "
                                 f"v{target}; open it once without read_only")
            return
        if version == target:
            return

        def migrate(conn):
            current = conn.execute("PRAGMA user_version").fetchone()[0]   # re-read under lock
            if current > target:
                raise StoreError(f"{self.path}: written by a newer homeskills (schema "
                                 f"v{current})")
            if current == 0:
                if conn.execute("SELECT count(*) FROM sqlite_master").fetchone()[0]:
                    raise StoreError(f"{self.path}: an SQLite database but not a homeskills "
                                     f"device store")
                conn.execute(f"PRAGMA application_id = {APPLICATION_ID}")
            for version_ in range(current + 1, target + 1):
                store_schema.MIGRATIONS[version_](conn)
                conn.execute(f"PRAGMA user_version = {version_}")

        self._write(migrate)

    def close(self) -> None:
        """Close the file; the store object is unusable afterwards."""
        if self._conn is not None:
            self._conn.close()
            self._conn = None

    def __enter__(self) -> "DeviceStore":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def backup(self, target, *, overwrite: bool = False) -> Path:
        """Copy the whole store into one self-contained file at ``target`` with SQLite's online
        backup: it includes what ``-wal`` holds, and other processes may go on writing. Written
        beside ``target`` and renamed into place when complete and checked; an existing
        ``target`` is kept unless ``overwrite``. Returns ``target``."""
        target = Path(target)
        if target.exists() and target.resolve() == self.path.resolve():
            raise StoreError(f"{target}: is the store itself; back it up to another file")
        if target.exists() and not overwrite:
            raise StoreError(f"{target}: already exists; a backup never overwrites a file "
                             f"unless asked to (overwrite=True)")
        store_file.prepare_folder(target, create=True)
        partial = target.with_name(f".{target.name}.partial-{os.getpid()}")
        try:
            dst = sqlite3.connect(str(partial), isolation_level=None)
            try:
                self._connection().backup(dst)
                dst.execute("PRAGMA journal_mode = DELETE")     # one file, no -wal needed
                check = dst.execute("PRAGMA quick_check(1)").fetchone()[0]
            finally:
                dst.close()
            if check != "ok":
                raise StoreError(f"{target}: the backup does not check out ({check}); "
                                 f"nothing was written there")
            os.replace(partial, target)
        except sqlite3.Error as e:
            raise StoreError(f"{target}: backup failed: {store_file.explain(target, e)}") from None
        except OSError as e:
            raise StoreError(f"{target}: backup failed: {e.strerror or e}") from None
        finally:
            for leftover in (partial, partial.with_name(partial.name + "-journal")):
                if leftover.exists():
                    leftover.unlink()
        return target

    # ---------------------------------------------------------------- transactions
    def _write(self, fn: Callable[[sqlite3.Connection], Any], retries: int = 5) -> Any:
        if self.read_only:
            raise StoreError(f"{self.path}: opened read-only; cannot write")
        conn = self._connection()
        for attempt in range(retries + 1):
            try:
                conn.execute("BEGIN IMMEDIATE")
                try:
                    result = fn(conn)
                    conn.execute("COMMIT")
                    return result
                except BaseException:
                    if conn.in_transaction:
                        conn.execute("ROLLBACK")
                    raise
            except sqlite3.OperationalError as e:
                if _is_busy(e) and attempt < retries:
                    time.sleep(0.05 * (attempt + 1))
                    continue
                raise StoreError(f"{self.path}: write failed: "
                                 f"{store_file.explain(self.path, e)}") from e
            except sqlite3.Error as e:
                raise StoreError(f"{self.path}: write failed: {e}") from e

    def _read(self, sql: str, args: Sequence = ()) -> list[tuple]:
        try:
            return self._connection().execute(sql, args).fetchall()
        except sqlite3.Error as e:
            raise StoreError(f"{self.path}: read failed: {e}") from e

    @contextlib.contextmanager
    def _snapshot(self):
        """Reads inside see one consistent state of the file (a WAL read transaction)."""
        conn = self._connection()
        if conn.in_transaction:
            yield
            return
        conn.execute("BEGIN")
        try:
            yield
        finally:
            conn.execute("COMMIT")

    def _connection(self) -> sqlite3.Connection:
        if self._conn is None:
            raise StoreError(f"{self.path}: the store is closed")
        return self._conn

    # ---------------------------------------------------------------- devices
    def add_device(self, record: DeviceRecord, *, replace: bool = False) -> None:
        """Store a device from the home tour; an existing name needs ``replace=True``."""
        skill, complement = record.skills
        poses = [list(_pose_tuple(p)) for p in record.practice_poses]
        row = (record.name, record.home, record.kind, skill, complement,
               json.dumps(list(_pose_tuple(record.parking_pose))),
               json.dumps([float(v) for v in np.asarray(record.hint).reshape(3)]),
               json.dumps(poses), json.dumps(dict(record.info)),
               float(record.created or time.time()))

        def insert(conn):
            exists = conn.execute("SELECT 1 FROM devices WHERE name = ?",
                                  (record.name,)).fetchone()
            if exists and not replace:
                raise StoreError(f"{self.path}: device {record.name!r} is already stored "
                                 f"(pass replace=True to overwrite it)")
            conn.execute("INSERT OR REPLACE INTO devices VALUES (?,?,?,?,?,?,?,?,?,?)", row)
            for s, flags in record.converged.items():
                for i, flag in enumerate(flags):
                    self._set_converged(conn, record.name, s, i, bool(flag))

        self._write(insert)

    def device(self, name: str) -> DeviceRecord:
        """The stored device ``name``; StoreError listing the known names if absent."""
        rows = self._read("SELECT * FROM devices WHERE name = ?", (name,))
        if not rows:
            known = [r[0] for r in self._read("SELECT name FROM devices ORDER BY name")]
            raise StoreError(f"{self.path}: no device {name!r} (the home tour stores it); "
                             f"stored devices: {', '.join(known) or '(none)'}")
        return self._device_from_row(rows[0])

    def devices(self) -> list[DeviceRecord]:
        """All stored devices, by name."""
        return [self._device_from_row(r) for r in self._read("SELECT * FROM devices ORDER BY name")]

    def _device_from_row(self, row: tuple) -> DeviceRecord:
        name, home, kind, skill, complement, parking, hint, poses, info, created = row
        poses = tuple(tuple(p) for p in json.loads(poses))
        converged = {}
        for s in (skill, complement):
            flags = [False] * len(poses)
            for i, c in self._read("SELECT pose_index, converged FROM pose_convergence "
                                   "WHERE device = ? AND skill = ?", (name, s)):
                if 0 <= i < len(flags):
                    flags[i] = bool(c)
            converged[s] = tuple(flags)
        return DeviceRecord(name, home, kind, (skill, complement), tuple(json.loads(parking)),
                            np.array(json.loads(hint)), poses, created, json.loads(info),
                            converged)

    def set_pose_converged(self, device: str, skill: str, pose_index: int,
                           converged: bool = True) -> None:
        """Mark practice pose ``pose_index`` of ``device`` as converged (or not) for ``skill``."""
        self._write(lambda conn: self._set_converged(conn, device, skill, int(pose_index),
                                                     bool(converged)))

    @staticmethod
    def _set_converged(conn, device, skill, pose_index, converged) -> None:
        conn.execute("INSERT OR REPLACE INTO pose_convergence VALUES (?,?,?,?,?)",
                     (device, skill, pose_index, int(converged), time.time()))

    # ---------------------------------------------------------------- practice visits
    def add_visit(self, device: str, skill: str, pose_index: int) -> int:
        """Record that a practice visit of ``device`` for ``skill`` from ``pose_index``
        starts; returns its id. Training continues after the newest one."""
        return self._write(lambda conn: conn.execute(
            "INSERT INTO visits (device, skill, pose_index, started) VALUES (?,?,?,?)",
            (device, skill, int(pose_index), time.time())).lastrowid)

    def last_visit(self, device: str) -> Visit | None:
        """The newest practice visit of ``device``, or None before the first."""
        rows = self._read("SELECT id, device, skill, pose_index, started FROM visits "
                          "WHERE device = ? ORDER BY id DESC LIMIT 1", (device,))
        return Visit(*rows[0]) if rows else None

    def visit_counts(self, device: str) -> dict[tuple[str, int], int]:
        """How many practice visits each (skill, pose index) of ``device`` has had."""
        return {(skill, pose): n for skill, pose, n in self._read(
            "SELECT skill, pose_index, count(*) FROM visits WHERE device = ? "
            "GROUP BY skill, pose_index", (device,))}

    # ---------------------------------------------------------------- runs
    def add_run(self, run: RunRecord) -> int:
        """Record one operation; returns its id."""
        row = (run.device, run.skill, float(run.started), run.outcome, int(run.tries),
               json.dumps(run.reason), run.tag, run.tree,
               None if run.duration is None else float(run.duration))
        return self._write(lambda conn: conn.execute(
            "INSERT INTO runs (device, skill, started, outcome, tries, reason, tag, tree, "
            "duration) VALUES (?,?,?,?,?,?,?,?,?)", row).lastrowid)

    def runs(self, device: str | None = None, skill: str | None = None,
             tag: str | None = None) -> list[RunRecord]:
        """Recorded operations in order, optionally filtered."""
        sql = ("SELECT device, skill, started, outcome, tries, reason, tag, id, tree, duration "
               "FROM runs WHERE 1 = 1")
        args: list = []
        for column, value in (("device", device), ("skill", skill), ("tag", tag)):
            if value is not None:
                sql += f" AND {column} = ?"
                args.append(value)
        return [RunRecord(d, s, st, out, tries, json.loads(reason), tg, i, tree, duration)
                for d, s, st, out, tries, reason, tg, i, tree, duration
                in self._read(sql + " ORDER BY id", args)]

    def integrity_ok(self) -> bool:
        """True when SQLite's integrity check passes."""
        return self._read("PRAGMA integrity_check")[0][0] == "ok"
