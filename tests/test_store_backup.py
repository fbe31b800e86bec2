"""DeviceStore.backup: SQLite's online backup into one self-contained file, never over a file."""
import shutil
import sqlite3

import numpy as np
import pytest

from learning import DeviceStore, Example
from learning.errors import StoreError
from learning.store_file import sidecars


def _example(i):
    return Example(np.full(8, float(i), np.float32), i % 2, np.zeros(3))


def test_backup_holds_what_the_wal_holds_while_a_copy_of_the_file_does_not(tmp_path):
    """With the store open (its newest transactions still in -wal), a backup has every example;
    copying the store file alone loses them — why the docs say to use backup."""
    path = tmp_path / "s.db"
    with DeviceStore.open(path) as store:
        for i in range(5):
            store.append("sw", "up", _example(i))
        assert sidecars(path)[0].stat().st_size > 0          # the examples are in -wal
        shutil.copy(path, tmp_path / "copy.db")
        target = store.backup(tmp_path / "backups" / "b.db")
        assert target == tmp_path / "backups" / "b.db"
    assert not any(p.exists() for p in sidecars(target))
    with DeviceStore.open(target, read_only=True) as copy:
        assert [float(e.features[0]) for e in copy.examples("sw", "up")] == [0, 1, 2, 3, 4]
        assert copy.integrity_ok()
    conn = sqlite3.connect(tmp_path / "copy.db")
    try:
        tables = conn.execute("SELECT count(*) FROM sqlite_master").fetchone()[0]
    finally:
        conn.close()
    assert tables == 0                                       # the copy lost the whole store


def test_backup_never_overwrites_unless_asked(tmp_path):
    """An existing target is kept byte-identical unless overwrite=True; the store itself is
    never a target."""
    path = tmp_path / "s.db"
    target = tmp_path / "b.db"
    target.write_bytes(b"precious")
    with DeviceStore.open(path) as store:
        store.append("sw", "up", _example(1))
        with pytest.raises(StoreError, match="already exists; a backup never overwrites"):
            store.backup(target)
        assert target.read_bytes() == b"precious"
        with pytest.raises(StoreError, match="is the store itself"):
            store.backup(path, overwrite=True)
        store.backup(target, overwrite=True)
    with DeviceStore.open(target, read_only=True) as copy:
        assert len(copy.examples("sw", "up")) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b.db", "s.db"]   # no partial file


def test_a_read_only_store_can_be_backed_up(tmp_path):
    """Backing up needs only reading: a store opened read-only is copied too."""
    path = tmp_path / "s.db"
    with DeviceStore.open(path) as store:
        store.append("sw", "up", _example(3))
    with DeviceStore.open(path, read_only=True) as store:
        store.backup(tmp_path / "b.db")
    with DeviceStore.open(tmp_path / "b.db") as copy:
        assert copy.counts("sw", "up") == (0, 1)
