"""The device store's SQL schema and its migrations, one entry per schema version.

A store file carries ``PRAGMA application_id`` = :data:`APPLICATION_ID`, a ``meta`` row
``magic`` = :data:`MAGIC` and ``PRAGMA user_version`` = its schema version. Opening an older
file runs the migrations from its version up to :func:`schema_version` in one transaction, so a
file is either migrated completely or left as it was.
"""
from __future__ import annotations

import sqlite3
import time
import zlib
from typing import Callable

__all__ = ["MAGIC", "APPLICATION_ID", "MIGRATIONS", "schema_version"]

MAGIC = "homeskills device store"
APPLICATION_ID = 0x486F6D53                     # "HomS" in the SQLite header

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

# v2: an example's status ('ok', or 'wrong_state': a failure caused by the device being in the
# other state, kept but never trained on) and the CRC-32 of its features (SQLite cannot tell a
# zeroed overflow page from data); which tree ran a run and how long it took; the log of
# practice visits (where a resumed training continues).
_SCHEMA_V2 = """
ALTER TABLE examples ADD COLUMN status TEXT NOT NULL DEFAULT 'ok'
    CHECK (status IN ('ok', 'wrong_state'));
ALTER TABLE examples ADD COLUMN crc INTEGER;
ALTER TABLE runs ADD COLUMN tree TEXT NOT NULL DEFAULT '';
ALTER TABLE runs ADD COLUMN duration REAL;
CREATE TABLE visits (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    device TEXT NOT NULL, skill TEXT NOT NULL, pose_index INTEGER NOT NULL,
    started REAL NOT NULL);
CREATE INDEX visits_by_device ON visits (device, id);
"""


def _run_script(conn: sqlite3.Connection, script: str) -> None:
    # statement by statement: executescript() would COMMIT the migration's transaction
    for statement in filter(str.strip, script.split(";")):
        conn.execute(statement)


def _migrate_to_v1(conn: sqlite3.Connection) -> None:
    _run_script(conn, _SCHEMA_V1)
    conn.execute("INSERT INTO meta (key, value) VALUES ('magic', ?), ('created', ?)",
                 (MAGIC, repr(time.time())))


def _migrate_to_v2(conn: sqlite3.Connection) -> None:
    _run_script(conn, _SCHEMA_V2)
    rows = conn.execute("SELECT id, features FROM examples").fetchall()
    conn.executemany("UPDATE examples SET crc = ? WHERE id = ?",
                     [(zlib.crc32(features), i) for i, features in rows])


# v3: where the device's reference point was located in the capture an example came from (an
# example's geometry is its point relative to it; NULL for examples from before localisation).
_SCHEMA_V3 = """
ALTER TABLE examples ADD COLUMN rx REAL;
ALTER TABLE examples ADD COLUMN ry REAL;
ALTER TABLE examples ADD COLUMN rz REAL;
"""


def _migrate_to_v3(conn: sqlite3.Connection) -> None:
    _run_script(conn, _SCHEMA_V3)


MIGRATIONS: dict[int, Callable[[sqlite3.Connection], None]] = {1: _migrate_to_v1,
                                                                 2: _migrate_to_v2,
                                                                 3: _migrate_to_v3}
"""Target version -> the function migrating a store of the previous version to it (inside one
transaction). A schema change is a new entry; :func:`schema_version` follows."""


def schema_version() -> int:
    """The schema version this code writes (the newest migration)."""
    return max(MIGRATIONS)
