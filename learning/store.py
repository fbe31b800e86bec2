"""The persistent per-device store: one SQLite file (WAL) holding what the robot has learned.

What is in it: devices (the home tour's output and per-pose convergence), skills (PCA basis,
SVM hyperparameters, feature settings), examples (one per tried point: features, label, 3D point,
where it came from) and runs (what was executed and how it went). The examples are the truth; a
classifier is fitted from them by :class:`learning.models.SkillModels` and only cached there.

Arrays are stored as ``.npy`` bytes and loaded with ``allow_pickle=False``, metadata as JSON, so a
store file from elsewhere cannot run code. Every write is its own transaction, committed (and, with
the default ``synchronous='FULL'``, synced) before the call returns.
"""
from __future__ import annotations

import contextlib
import io
import json
import sqlite3
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

import numpy as np

from learning.errors import StoreError
from learning.pca import PCABasis

__all__ = ["DeviceStore", "DeviceRecord", "SkillRecord", "Example", "RunRecord", "ORIGINS",
           "SCHEMA_VERSION", "MAGIC", "APPLICATION_ID"]

MAGIC = "homeskills device store"
APPLICATION_ID = 0x486F6D53                     # "HomS" in the SQLite header
ORIGINS = ("tour", "practice", "runtime", "evaluation", "dataset", "manual")

_SCHEMA_V1 = """
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE devices (
    name TEXT PRIMARY KEY, home TEXT NOT NULL, kind TEXT NOT NULL,
    skill TEXT NOT NULL, complement TEXT NOT NULL,
    parking_pose TEXT NOT NULL, hint TEXT NOT NULL, practice_poses TEXT NOT NULL,
    info TEXT NOT NULL DEFAULT '{}', created REAL NOT NULL);
CREATE TABLE pose_convergence (
    device TEXT NOT NULL, skill TEXT NOT NULL, pose_index INTEGER NOT NULL,
    converged INTEGER NOT NULL, stamp REAL NOT NULL,
    PRIMARY KEY (device, skill, pose_index));
CREATE TABLE skills (
    device TEXT NOT NULL, skill TEXT NOT NULL,
    hyperparams TEXT NOT NULL DEFAULT '{}', features TEXT NOT NULL DEFAULT '{}',
    version INTEGER NOT NULL DEFAULT 0, updated REAL NOT NULL,
    PRIMARY KEY (device, skill));
CREATE TABLE skill_arrays (
    device TEXT NOT NULL, skill TEXT NOT NULL, name TEXT NOT NULL, npy BLOB NOT NULL,
    PRIMARY KEY (device, skill, name));
CREATE TABLE examples (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    device TEXT NOT NULL, skill TEXT NOT NULL, features BLOB NOT NULL,
    label INTEGER NOT NULL CHECK (label IN (0, 1)),
    x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL,
    frame_id TEXT NOT NULL DEFAULT '', pose_id INTEGER, origin TEXT NOT NULL,
    stamp REAL NOT NULL, tag TEXT NOT NULL DEFAULT '');
CREATE INDEX examples_by_skill ON examples (device, skill, id);
CREATE INDEX examples_by_tag ON examples (tag);
CREATE TABLE runs (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    device TEXT NOT NULL, skill TEXT NOT NULL, started REAL NOT NULL,
    outcome TEXT NOT NULL, tries INTEGER NOT NULL, reason TEXT NOT NULL DEFAULT 'null',
    tag TEXT NOT NULL DEFAULT '');
CREATE INDEX runs_by_skill ON runs (device, skill, id);
"""


def _migrate_to_v1(conn: sqlite3.Connection) -> None:
    # statement by statement: executescript() would COMMIT the migration's transaction
    for statement in filter(str.strip, _SCHEMA_V1.split(";")):
        conn.execute(statement)
    conn.execute("INSERT INTO meta (key, value) VALUES ('magic', ?), ('created', ?)",
                 (MAGIC, repr(time.time())))


# target version -> function migrating a store of the previous version to it (inside one
# transaction). Add a schema change as a new entry; SCHEMA_VERSION follows.
def _migrate_to_v2(conn: sqlite3.Connection) -> None:
    # where the device's reference point was located in the capture an example came from
    for column in ("rx", "ry", "rz"):
        conn.execute(f"ALTER TABLE examples ADD COLUMN {column} REAL")


MIGRATIONS: dict[int, Callable[[sqlite3.Connection], None]] = {1: _migrate_to_v1,
                                                              2: _migrate_to_v2}
SCHEMA_VERSION = max(MIGRATIONS)


@dataclass(frozen=True, eq=False)
class Example:
    """One labelled try: the raw feature vector of a candidate and whether the skill succeeded."""

    features: np.ndarray             # (D,) raw patch features (projected by the skill's basis)
    label: bool                      # True / 1 = success
    point: np.ndarray                # (3,) base frame, where the skill acted
    frame_id: str = ""
    pose_id: int | None = None       # practice pose index, None when not practising
    origin: str = "practice"         # one of ORIGINS
    stamp: float = 0.0
    tag: str = ""                    # free label, e.g. an evaluation trial; see DeviceStore.discard
    id: int | None = None            # set when read back from the store
    reference: np.ndarray | None = None   # (3,) base frame: the device's located reference point


@dataclass(frozen=True, eq=False)
class DeviceRecord:
    """A device as the home tour left it. Poses are (x, y, theta) in the map frame."""

    name: str
    home: str
    kind: str
    skills: tuple[str, str]                         # (B, B*)
    parking_pose: tuple[float, float, float]
    hint: np.ndarray                                # (3,) map frame
    practice_poses: tuple[tuple[float, float, float], ...]
    created: float = 0.0
    info: Mapping[str, Any] = field(default_factory=dict)
    converged: Mapping[str, tuple[bool, ...]] = field(default_factory=dict)  # skill -> per pose


@dataclass(frozen=True, eq=False)
class SkillRecord:
    """What is stored per (device, skill) besides the examples."""

    device: str
    skill: str
    basis: PCABasis | None
    hyperparams: Mapping[str, Any]
    features: Mapping[str, Any]
    version: int
    updated: float


@dataclass(frozen=True, eq=False)
class RunRecord:
    """One execution of a skill on a device (possibly with retries)."""

    device: str
    skill: str
    started: float
    outcome: str                     # e.g. 'success', 'failure', 'aborted'
    tries: int = 1
    reason: Any = None               # JSON-able detail
    tag: str = ""
    id: int | None = None


def _npy_bytes(a: np.ndarray) -> bytes:
    buf = io.BytesIO()
    np.save(buf, np.asarray(a), allow_pickle=False)
    return buf.getvalue()


def _npy_load(b: bytes) -> np.ndarray:
    return np.load(io.BytesIO(b), allow_pickle=False)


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


class DeviceStore:
    """Read and write one store file. Open with :meth:`open`; use as a context manager."""

    def __init__(self, conn: sqlite3.Connection, path: Path, read_only: bool):
        self._conn = conn
        self.path = path
        self.read_only = read_only

    # ---------------------------------------------------------------- opening and closing
    @classmethod
    def open(cls, path, *, read_only: bool = False, timeout_s: float = 30.0,
             synchronous: str = "FULL") -> "DeviceStore":
        """Open the store at ``path``, creating it (or migrating an older schema) if needed.

        A missing or empty file becomes a new store. A file that is not a homeskills store, or
        one written by a newer schema, raises :class:`StoreError` and is left byte-identical.
        ``read_only=True`` never writes (and needs an existing, current store).
        """
        path = Path(path)
        if path.is_dir():
            raise StoreError(f"{path}: is a directory, not a device store file")
        exists = path.exists() and path.stat().st_size > 0
        if exists:
            cls._inspect(path)
        elif read_only:
            raise StoreError(f"{path}: no device store there to open read-only")
        try:
            if read_only:
                conn = sqlite3.connect(f"{path.resolve().as_uri()}?mode=ro", uri=True,
                                       timeout=timeout_s, isolation_level=None)
                conn.execute("PRAGMA query_only = 1")
            else:
                conn = sqlite3.connect(str(path), timeout=timeout_s, isolation_level=None)
                conn.execute(f"PRAGMA busy_timeout = {int(timeout_s * 1000)}")
                conn.execute("PRAGMA journal_mode = WAL")
                if synchronous.upper() not in ("FULL", "NORMAL", "EXTRA"):
                    raise StoreError(f"synchronous must be FULL, NORMAL or EXTRA; got "
                                     f"{synchronous!r}")
                conn.execute(f"PRAGMA synchronous = {synchronous.upper()}")
        except sqlite3.Error as e:
            raise StoreError(f"{path}: cannot open the device store: {e}") from e
        store = cls(conn, path, read_only)
        try:
            store._prepare_schema()
        except BaseException:
            conn.close()
            raise
        return store

    @staticmethod
    def _inspect(path: Path) -> None:
        """Raise StoreError unless ``path`` is a store this code can read; never writes to it."""
        with open(path, "rb") as f:
            header = f.read(16)
        if header != b"SQLite format 3\x00":
            raise StoreError(f"{path}: not a homeskills device store (not an SQLite database); "
                             f"left untouched")
        try:
            conn = sqlite3.connect(f"{path.resolve().as_uri()}?mode=ro", uri=True,
                                   isolation_level=None)
            try:
                app_id = conn.execute("PRAGMA application_id").fetchone()[0]
                version = conn.execute("PRAGMA user_version").fetchone()[0]
                magic = None
                if app_id == APPLICATION_ID:
                    row = conn.execute("SELECT value FROM meta WHERE key = 'magic'").fetchone()
                    magic = row[0] if row else None
            finally:
                conn.close()
        except sqlite3.Error as e:
            raise StoreError(f"{path}: not a readable homeskills device store ({e}); "
                             f"left untouched") from e
        if app_id != APPLICATION_ID or magic != MAGIC:
            raise StoreError(f"{path}: an SQLite database but not a homeskills device store "
                             f"(application id {app_id:#x}); left untouched")
        if version > SCHEMA_VERSION:
            raise StoreError(f"{path}: written by a newer homeskills (store schema v{version}; "
                             f"this version reads up to v{SCHEMA_VERSION}); left untouched")

    def _prepare_schema(self) -> None:
        version = self._conn.execute("PRAGMA user_version").fetchone()[0]
        if self.read_only:
            if version != SCHEMA_VERSION:
                raise StoreError(f"{self.path}: store schema v{version} needs migrating to "
                                 f"v{SCHEMA_VERSION}; open it once without read_only")
            return
        if version == SCHEMA_VERSION:
            return

        def migrate(conn):
            current = conn.execute("PRAGMA user_version").fetchone()[0]   # re-read under lock
            if current > SCHEMA_VERSION:
                raise StoreError(f"{self.path}: written by a newer homeskills (schema "
                                 f"v{current})")
            if current == 0:
                if conn.execute("SELECT count(*) FROM sqlite_master").fetchone()[0]:
                    raise StoreError(f"{self.path}: an SQLite database but not a homeskills "
                                     f"device store")
                conn.execute(f"PRAGMA application_id = {APPLICATION_ID}")
            for target in range(current + 1, SCHEMA_VERSION + 1):
                MIGRATIONS[target](conn)
                conn.execute(f"PRAGMA user_version = {target}")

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
                raise StoreError(f"{self.path}: write failed: {e}") from e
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

    # ---------------------------------------------------------------- skills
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
            if arrays is not None:      # the basis's arrays; grouped arrays ("a.b") stay
                conn.execute("DELETE FROM skill_arrays WHERE device = ? AND skill = ? AND "
                             "instr(name, '.') = 0", (device, skill))
                conn.executemany("INSERT INTO skill_arrays VALUES (?,?,?,?)",
                                 [(device, skill, k, _npy_bytes(v)) for k, v in arrays.items()])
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
        arrays = {k: _npy_load(b) for k, b in self._read(
            "SELECT name, npy FROM skill_arrays WHERE device = ? AND skill = ? AND "
            "instr(name, '.') = 0", (device, skill))}
        basis = PCABasis.from_arrays(arrays) if arrays else None
        return SkillRecord(device, skill, basis, json.loads(hyperparams), json.loads(features),
                           version, updated)

    def set_skill_arrays(self, device: str, skill: str, group: str,
                         arrays: Mapping[str, np.ndarray]) -> None:
        """Store named arrays of (device, skill) under ``group`` (e.g. the device's landmark),
        replacing that group's previous arrays; the skill record's version goes up."""
        if not group or "." in group:
            raise StoreError(f"an array group is a non-empty name without dots; got {group!r}")
        rows = [(device, skill, f"{group}.{k}", _npy_bytes(np.asarray(v)))
                for k, v in arrays.items()]

        def upsert(conn):
            conn.execute("INSERT OR IGNORE INTO skills (device, skill, updated) VALUES (?,?,?)",
                         (device, skill, time.time()))
            conn.execute("DELETE FROM skill_arrays WHERE device = ? AND skill = ? AND "
                         "name LIKE ?", (device, skill, f"{group}.%"))
            conn.executemany("INSERT INTO skill_arrays VALUES (?,?,?,?)", rows)
            conn.execute("UPDATE skills SET version = version + 1, updated = ? "
                         "WHERE device = ? AND skill = ?", (time.time(), device, skill))

        self._write(upsert)

    def skill_arrays(self, device: str, skill: str, group: str) -> dict[str, np.ndarray]:
        """The arrays stored under ``group`` for (device, skill); empty when none."""
        prefix = f"{group}."
        return {name[len(prefix):]: _npy_load(b) for name, b in self._read(
            "SELECT name, npy FROM skill_arrays WHERE device = ? AND skill = ? AND name LIKE ?",
            (device, skill, f"{prefix}%"))}

    # ---------------------------------------------------------------- examples
    def append(self, device: str, skill: str, example: Example) -> int:
        """Add one example in its own committed transaction; returns its id."""
        if example.origin not in ORIGINS:
            raise StoreError(f"example origin {example.origin!r} is not one of {ORIGINS}")
        point = np.asarray(example.point, dtype=np.float64).reshape(3)
        if not np.all(np.isfinite(point)):
            raise StoreError(f"example point must be finite; got {point.tolist()}")
        if example.label not in (0, 1):
            raise StoreError(f"example label must be 0/1 or a bool; got {example.label!r}")
        label = int(bool(example.label))
        ref = (None, None, None) if example.reference is None else \
            tuple(float(v) for v in np.asarray(example.reference, float).reshape(3))
        row = (device, skill,
               _npy_bytes(np.asarray(example.features, dtype=np.float32).reshape(-1)), label,
               *point.tolist(), example.frame_id,
               None if example.pose_id is None else int(example.pose_id), example.origin,
               float(example.stamp), example.tag, *ref)
        return self._write(lambda conn: conn.execute(
            "INSERT INTO examples (device, skill, features, label, x, y, z, frame_id, pose_id, "
            "origin, stamp, tag, rx, ry, rz) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
            row).lastrowid)

    def examples(self, device: str, skill: str, origin: str | None = None,
                 tag: str | None = None) -> list[Example]:
        """The examples of (device, skill) in insertion order, optionally by origin and tag."""
        sql = ("SELECT id, features, label, x, y, z, frame_id, pose_id, origin, stamp, tag, "
               "rx, ry, rz FROM examples WHERE device = ? AND skill = ?")
        args: list = [device, skill]
        if origin is not None:
            sql += " AND origin = ?"
            args.append(origin)
        if tag is not None:
            sql += " AND tag = ?"
            args.append(tag)
        return [Example(_npy_load(f), bool(lab), np.array([x, y, z]), fid, pid, org, st, tg, i,
                        None if rx is None else np.array([rx, ry, rz]))
                for i, f, lab, x, y, z, fid, pid, org, st, tg, rx, ry, rz
                in self._read(sql + " ORDER BY id", args)]

    def counts(self, device: str, skill: str) -> tuple[int, int]:
        """(failures, successes) stored for (device, skill)."""
        rows = self._read("SELECT label, count(*) FROM examples WHERE device = ? AND skill = ? "
                          "GROUP BY label", (device, skill))
        by_label = dict(rows)
        return int(by_label.get(0, 0)), int(by_label.get(1, 0))

    def last_success(self, device: str, skills: Iterable[str]) -> str | None:
        """Which of ``skills`` has the newest successful example on ``device`` (None if none)."""
        skills = list(skills)
        if not skills:
            return None
        marks = ", ".join("?" * len(skills))
        rows = self._read(f"SELECT skill FROM examples WHERE device = ? AND label = 1 AND skill "
                          f"IN ({marks}) ORDER BY id DESC LIMIT 1", (device, *skills))
        return rows[0][0] if rows else None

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

    def example_arrays(self, device: str, skill: str) -> dict[str, np.ndarray]:
        """What a classifier is fitted on, read in one snapshot, in insertion order:
        ``features`` (n, D) float32 raw features, ``labels`` (n,) int, ``points`` (n, 3) and
        ``references`` (n, 3; NaN where an example has none), ``ids`` (n,), ``origins`` (n,)."""
        with self._snapshot():
            rows = self._read("SELECT id, features, label, x, y, z, rx, ry, rz, origin FROM "
                              "examples WHERE device = ? AND skill = ? ORDER BY id",
                              (device, skill))
        if not rows:
            return {"features": np.zeros((0, 0), np.float32), "labels": np.zeros(0, np.int64),
                    "points": np.zeros((0, 3)), "references": np.zeros((0, 3)),
                    "ids": np.zeros(0, np.int64), "origins": np.zeros(0, dtype=object)}
        nan = float("nan")
        return {"features": np.stack([_npy_load(r[1]) for r in rows]).astype(np.float32,
                                                                              copy=False),
                "labels": np.array([r[2] for r in rows], dtype=np.int64),
                "points": np.array([r[3:6] for r in rows], dtype=np.float64),
                "references": np.array([[nan if v is None else v for v in r[6:9]]
                                        for r in rows], dtype=np.float64),
                "ids": np.array([r[0] for r in rows], dtype=np.int64),
                "origins": np.array([r[9] for r in rows], dtype=object)}

    def example_positions(self, device: str, skill: str
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Where each example of (device, skill) was tried: points (n, 3), the located
        references (n, 3; NaN where none) and labels (n,), without loading the features."""
        rows = self._read("SELECT x, y, z, rx, ry, rz, label FROM examples WHERE device = ? "
                          "AND skill = ? ORDER BY id", (device, skill))
        if not rows:
            return np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0, np.int64)
        a = np.array([[np.nan if v is None else v for v in r] for r in rows], dtype=np.float64)
        return a[:, :3], a[:, 3:6], a[:, 6].astype(np.int64)

    def state_key(self, device: str, skill: str) -> tuple:
        """Changes whenever the examples or the skill record of (device, skill) change:
        (count, newest id, positives, skill record version)."""
        with self._snapshot():
            count, max_id, n_pos = self._read(
                "SELECT count(*), coalesce(max(id), 0), coalesce(sum(label), 0) FROM examples "
                "WHERE device = ? AND skill = ?", (device, skill))[0]
            version = self._read("SELECT version FROM skills WHERE device = ? AND skill = ?",
                                 (device, skill))
        return int(count), int(max_id), int(n_pos), int(version[0][0]) if version else -1

    # ---------------------------------------------------------------- runs
    def add_run(self, run: RunRecord) -> int:
        """Record one execution; returns its id."""
        row = (run.device, run.skill, float(run.started), run.outcome, int(run.tries),
               json.dumps(run.reason), run.tag)
        return self._write(lambda conn: conn.execute(
            "INSERT INTO runs (device, skill, started, outcome, tries, reason, tag) "
            "VALUES (?,?,?,?,?,?,?)", row).lastrowid)

    def runs(self, device: str | None = None, skill: str | None = None,
             tag: str | None = None) -> list[RunRecord]:
        """Recorded runs in order, optionally filtered."""
        sql, args = "SELECT * FROM runs WHERE 1 = 1", []
        for column, value in (("device", device), ("skill", skill), ("tag", tag)):
            if value is not None:
                sql += f" AND {column} = ?"
                args.append(value)
        return [RunRecord(d, s, st, out, tries, json.loads(reason), tg, i)
                for i, d, s, st, out, tries, reason, tg in self._read(sql + " ORDER BY id", args)]

    def integrity_ok(self) -> bool:
        """True when SQLite's integrity check passes."""
        return self._read("PRAGMA integrity_check")[0][0] == "ok"
