"""Checking a store file before SQLite may write to it: its folder, the file, what is inside.

Everything here only reads. A file refused here is left byte-identical, and no ``-wal`` /
``-shm`` file is left beside it: the contents are inspected through an *immutable* SQLite
connection (which creates nothing) unless a ``-wal`` file is already there, whose committed
transactions must be read too.
"""
from __future__ import annotations

import os
import sqlite3
import zlib
from pathlib import Path

from learning.errors import StoreError
from learning.store_schema import APPLICATION_ID, MAGIC, schema_version

__all__ = ["SIDECAR_SUFFIXES", "sidecars", "existing_sidecars", "remove_new_sidecars", "folder_writable",
           "prepare_folder", "inspect", "check_writable", "sqlite_uri", "explain"]

SIDECAR_SUFFIXES = ("-wal", "-shm")
"""SQLite's WAL mode keeps the newest transactions in ``<store>-wal`` and an index in
``<store>-shm``, beside the store file. A copy of the store file alone misses the first."""

_HEADER = b"SQLite format 3\x00"


def sidecars(path: Path) -> list[Path]:
    """The ``-wal`` and ``-shm`` paths of the store at ``path``."""
    return [path.with_name(path.name + suffix) for suffix in SIDECAR_SUFFIXES]


def existing_sidecars(path: Path) -> set[Path]:
    return {p for p in sidecars(path) if p.exists()}


def remove_new_sidecars(path: Path, before: set[Path]) -> None:
    """Remove the ``-wal`` / ``-shm`` files that appeared since ``before`` (a refused open)."""
    for p in existing_sidecars(path) - before:
        try:
            p.unlink()
        except OSError:
            pass


def prepare_folder(path: Path, create: bool) -> None:
    """Make sure the folder of ``path`` exists (creating it when ``create``), or say why not."""
    parent = path.parent
    if parent.is_dir():
        return
    blocker = next((p for p in (parent, *parent.parents) if p.exists() and not p.is_dir()), None)
    if blocker is not None:
        raise StoreError(f"{path}: cannot put a store there: {blocker} is a file, not a folder")
    if not create:
        raise StoreError(f"{path}: no device store there (the folder {parent} does not exist)")
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except PermissionError:
        raise StoreError(f"{path}: cannot create the folder {parent} for the store: permission "
                         f"denied") from None
    except OSError as e:
        raise StoreError(f"{path}: cannot create the folder {parent} for the store: "
                         f"{e.strerror or e}") from None


def sqlite_uri(path: Path, *, immutable: bool = False) -> str:
    """A read-only SQLite URI of ``path`` (``immutable``: no locks, no ``-shm``, WAL ignored)."""
    return f"{path.resolve().as_uri()}?{'immutable=1' if immutable else 'mode=ro'}"


def inspect(path: Path) -> int:
    """The schema version of the store at ``path``; StoreError (file untouched) unless it is a
    homeskills store this code can read, undamaged."""
    with open(path, "rb") as f:
        header = f.read(len(_HEADER))
    if header != _HEADER:
        raise StoreError(f"{path}: not a homeskills device store (not an SQLite database); "
                         f"left untouched")
    immutable = not sidecars(path)[0].exists()
    try:
        conn = sqlite3.connect(sqlite_uri(path, immutable=immutable), uri=True,
                               isolation_level=None)
        try:
            app_id = conn.execute("PRAGMA application_id").fetchone()[0]
            version = conn.execute("PRAGMA user_version").fetchone()[0]
            magic = None
            if app_id == APPLICATION_ID:
                row = conn.execute("SELECT value FROM meta WHERE key = 'magic'").fetchone()
                magic = row[0] if row else None
            problems = [] if app_id != APPLICATION_ID else [
                r[0] for r in conn.execute("PRAGMA quick_check(1)")]
            if problems == ["ok"] and magic == MAGIC and version >= 2:
                problems = _checksum_problems(conn) or problems
        finally:
            conn.close()
    except sqlite3.DatabaseError as e:
        if getattr(e, "sqlite_errorname", "") in ("SQLITE_CORRUPT", "SQLITE_NOTADB"):
            raise _damaged(path, str(e)) from None
        raise StoreError(f"{path}: cannot read the device store: {explain(path, e)}; "
                         f"left untouched") from None
    if app_id != APPLICATION_ID or magic != MAGIC:
        raise StoreError(f"{path}: an SQLite database but not a homeskills device store "
                         f"(application id {app_id:#x}); left untouched")
    if version > schema_version():
        raise StoreError(f"{path}: written by a newer homeskills (store schema v{version}; "
                         f"this version reads up to v{schema_version()}); left untouched")
    if problems != ["ok"]:
        raise _damaged(path, "; ".join(problems))
    return version


def _checksum_problems(conn: sqlite3.Connection) -> list[str]:
    """The first example whose features do not match their CRC-32 (a zeroed overflow page)."""
    for i, device, skill, features, crc in conn.execute(
            "SELECT id, device, skill, features, crc FROM examples WHERE crc IS NOT NULL"):
        if zlib.crc32(features) != crc:
            return [f"the features of example {i} ({device}/{skill}) do not match their "
                    f"checksum"]
    return []


def _damaged(path: Path, detail: str) -> StoreError:
    detail = " ".join(detail.replace("*** in database main ***", "").split())
    return StoreError(f"{path}: the device store is damaged (SQLite: {detail}); left untouched "
                      f"— restore a backup, or salvage what is readable with "
                      f"`sqlite3 {path} .recover`")


def folder_writable(path: Path) -> bool:
    return os.access(path.parent, os.W_OK | os.X_OK)


def check_writable(path: Path, exists: bool) -> None:
    """StoreError unless SQLite can write the store at ``path`` in WAL mode: the file itself,
    and its folder (where ``-wal`` and ``-shm`` are created) unless both are already there."""
    if exists and not os.access(path, os.W_OK):
        raise StoreError(f"{path}: the store file is read-only; make it writable (chmod u+w) "
                         f"to learn into it, or open it read-only")
    if folder_writable(path):
        return
    if not exists:
        raise StoreError(f"{path}: cannot create the store: its folder {path.parent} is "
                         f"read-only")
    if not all(p.exists() and os.access(p, os.W_OK) for p in sidecars(path)):
        raise StoreError(f"{path}: a valid device store, but its folder {path.parent} is "
                         f"read-only and SQLite must create {path.name}-wal and "
                         f"{path.name}-shm beside it to write; make the folder writable, or "
                         f"move the store to a writable folder")


def explain(path: Path, e: sqlite3.Error) -> str:
    """SQLite's error in words that name what to fix."""
    name = getattr(e, "sqlite_errorname", "")
    if name.startswith("SQLITE_READONLY"):
        return f"the store file or its folder {path.parent} is read-only ({e})"
    if name.startswith("SQLITE_CANTOPEN"):
        if not folder_writable(path):
            return f"its folder {path.parent} is read-only ({e})"
        return f"SQLite cannot open it ({e})"
    if name.startswith("SQLITE_FULL"):
        return f"the disk is full ({e})"
    return str(e)
