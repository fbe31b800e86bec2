"""Tests of opening files: foreign and newer files are refused untouched; migrations run."""
import sqlite3

import numpy as np
import pytest

import learning.store as store_module
from learning import DeviceStore, Example, store_schema
from learning.errors import StoreError
from learning.store_records import npy_bytes


def _assert_refused_untouched(path, match):
    before = path.read_bytes()
    with pytest.raises(StoreError, match=match) as e:
        DeviceStore.open(path)
    assert str(path) in str(e.value)
    assert path.read_bytes() == before
    return e.value


def test_text_file_is_refused_untouched(tmp_path):
    """A text file is not a store: StoreError naming the path, file byte-identical."""
    path = tmp_path / "notes.db"
    path.write_text("shopping list: milk\n" * 50)
    _assert_refused_untouched(path, "not a homeskills device store")


def test_foreign_sqlite_database_is_refused_untouched(tmp_path):
    """Another application's SQLite database is refused and left exactly as it was."""
    path = tmp_path / "other.db"
    conn = sqlite3.connect(path)
    conn.execute("CREATE TABLE meta (key TEXT, value TEXT)")
    conn.execute("INSERT INTO meta VALUES ('magic', 'something else')")
    conn.commit()
    conn.close()
    _assert_refused_untouched(path, "an SQLite database but not a homeskills")


def test_newer_schema_is_refused_untouched(tmp_path):
    """A store written by a newer schema version is refused and left exactly as it was."""
    path = tmp_path / "s.db"
    with DeviceStore.open(path) as store:
        store.append("sw", "up", Example(np.zeros(4), 1, np.zeros(3)))
    conn = sqlite3.connect(path)
    conn.execute("PRAGMA user_version = 99")
    conn.close()
    _assert_refused_untouched(path, "newer homeskills .*v99")


def test_new_store_is_marked_and_in_wal_mode(tmp_path):
    """A created store carries the application id, magic, current version and WAL journal."""
    path = tmp_path / "s.db"
    DeviceStore.open(path).close()
    conn = sqlite3.connect(path)
    assert conn.execute("PRAGMA application_id").fetchone()[0] == store_module.APPLICATION_ID
    assert conn.execute("PRAGMA user_version").fetchone()[0] == store_module.SCHEMA_VERSION
    assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    assert conn.execute("SELECT value FROM meta WHERE key = 'magic'").fetchone()[0] == \
        store_module.MAGIC
    conn.close()


def _v1_store(path):
    """A store file exactly as schema v1 wrote it, with one example."""
    conn = sqlite3.connect(path, isolation_level=None)
    conn.execute("PRAGMA journal_mode = WAL")
    conn.execute("BEGIN")
    conn.execute(f"PRAGMA application_id = {store_schema.APPLICATION_ID}")
    store_schema.MIGRATIONS[1](conn)
    conn.execute("PRAGMA user_version = 1")
    conn.execute("INSERT INTO examples (device, skill, features, label, x, y, z, origin, stamp) "
                 "VALUES ('sw', 'up', ?, 0, 0, 0, 0, 'practice', 0)",
                 (npy_bytes(np.arange(4.0, dtype=np.float32)),))
    conn.execute("INSERT INTO runs (device, skill, started, outcome, tries) "
                 "VALUES ('sw', 'up', 5.0, 'success', 2)")
    conn.execute("COMMIT")
    conn.close()


def test_a_v1_store_migrates_to_the_current_schema_keeping_its_data(tmp_path):
    """A v1 file (no example status, no visits) opens migrated: its example is usable, its run
    reads back with no tree and no duration."""
    path = tmp_path / "v1.db"
    _v1_store(path)
    with pytest.raises(StoreError, match="needs migrating"):
        DeviceStore.open(path, read_only=True)
    with DeviceStore.open(path) as store:
        (example,) = store.examples("sw", "up")
        assert example.status == "ok" and np.array_equal(example.features, np.arange(4.0))
        assert store.counts("sw", "up") == (1, 0)
        (run,) = store.runs()
        assert (run.outcome, run.tries, run.tree, run.duration) == ("success", 2, "", None)
        assert store.last_visit("sw") is None
    conn = sqlite3.connect(path)
    assert conn.execute("PRAGMA user_version").fetchone()[0] == store_schema.schema_version()
    conn.close()


def test_a_further_migration_upgrades_the_file_on_open(tmp_path, monkeypatch):
    """Adding a migration entry upgrades a current file on open; its examples survive."""
    path = tmp_path / "s.db"
    with DeviceStore.open(path) as store:
        store.append("sw", "up", Example(np.arange(4.0), 1, np.ones(3)))
    nxt = store_schema.schema_version() + 1

    def add_note(conn):
        conn.execute("ALTER TABLE examples ADD COLUMN note TEXT NOT NULL DEFAULT ''")

    monkeypatch.setitem(store_schema.MIGRATIONS, nxt, add_note)
    with pytest.raises(StoreError, match="needs migrating"):
        DeviceStore.open(path, read_only=True)
    with DeviceStore.open(path) as store:
        assert np.array_equal(store.examples("sw", "up")[0].features, np.arange(4.0))
    conn = sqlite3.connect(path)
    assert conn.execute("PRAGMA user_version").fetchone()[0] == nxt
    assert "note" in [r[1] for r in conn.execute("PRAGMA table_info(examples)")]
    conn.close()
