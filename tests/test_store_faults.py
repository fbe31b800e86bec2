"""Store files a person or a crash got wrong: each is refused at open with one clear line, the
file byte-identical and no -wal/-shm left beside it.

Read-only files and folders are made with ``chattr +i`` when the tests run as root (root ignores
permission bits) and with ``chmod`` otherwise; the test is skipped where neither works."""
import os
import shutil
import sqlite3
import subprocess
import sys

import numpy as np
import pytest

from learning import DeviceStore, Example
from learning.errors import StoreError
from learning.store_file import sidecars


@pytest.fixture
def read_only():
    """``read_only(path)`` makes a file or folder unwritable (for root too) until the test ends."""
    undo = []

    def make(path):
        if os.geteuid() == 0:
            if shutil.which("chattr") is None:
                pytest.skip("running as root without chattr: cannot make a path read-only")
            done = subprocess.run(["chattr", "+i", str(path)], capture_output=True, text=True)
            if done.returncode != 0:
                pytest.skip(f"chattr +i does not work here: {done.stderr.strip()}")
            undo.append(lambda: subprocess.run(["chattr", "-i", str(path)], check=True))
        else:
            mode = path.stat().st_mode
            path.chmod(mode & ~0o222)
            undo.append(lambda: path.chmod(mode))

    yield make
    for step in reversed(undo):
        step()


def _store(path, n=30, dim=200):
    rng = np.random.default_rng(0)
    with DeviceStore.open(path) as store:
        for i in range(n):
            store.append("sw", "up", Example(rng.normal(size=dim).astype(np.float32), i % 2,
                                             np.zeros(3)))
    assert not any(p.exists() for p in sidecars(path))     # a clean close leaves one file
    return path


def _refused(path, match, **kw):
    """Open must raise one line matching ``match`` and leave the file and folder as they were."""
    before = path.read_bytes() if path.is_file() else None
    listing = sorted(os.listdir(path.parent)) if path.parent.is_dir() else None
    with pytest.raises(StoreError, match=match) as e:
        DeviceStore.open(path, **kw)
    message = str(e.value)
    assert "\n" not in message and str(path) in message
    if before is not None:
        assert path.read_bytes() == before
    if listing is not None:
        assert sorted(os.listdir(path.parent)) == listing     # no -wal / -shm appeared
    return message


def test_a_parent_that_is_a_file_is_named(tmp_path):
    """A store path under a file (directly or further up) names the file in the way."""
    (tmp_path / "notes.txt").write_text("not a folder")
    for path in (tmp_path / "notes.txt" / "store.sqlite",
                 tmp_path / "notes.txt" / "deeper" / "store.sqlite"):
        message = _refused(path, "is a file, not a folder")
        assert str(tmp_path / "notes.txt") in message


def test_a_missing_parent_is_created(tmp_path):
    """A store path in folders that do not exist yet creates them."""
    path = tmp_path / "a" / "b" / "store.sqlite"
    DeviceStore.open(path).close()
    assert path.is_file()


def test_a_parent_that_cannot_be_created_is_refused(tmp_path, read_only):
    """A folder that cannot be created (inside a read-only one) is one line, nothing created."""
    locked = tmp_path / "locked"
    locked.mkdir()
    read_only(locked)
    _refused(locked / "new" / "store.sqlite", "cannot create the folder .*permission denied")
    assert not (locked / "new").exists()


def test_a_damaged_store_is_refused_before_anything_is_written(tmp_path):
    """A zeroed b-tree page is found at open (SQLite's quick_check), not after a write."""
    path = _store(tmp_path / "s.db")
    with open(path, "r+b") as f:
        f.seek(4096 * 3)                       # page 4: one of the example table's pages
        f.write(b"\0" * 4096)
    message = _refused(path, "the device store is damaged")
    assert ".recover" in message


def test_zeroed_features_are_found_by_their_checksum(tmp_path):
    """A zeroed overflow page (invisible to SQLite) breaks an example's CRC: refused at open."""
    path = _store(tmp_path / "s.db", n=4, dim=3000)       # 12 KB features: overflow pages
    conn = sqlite3.connect(path)
    (features,) = conn.execute("SELECT features FROM examples WHERE id = 2").fetchone()
    conn.close()
    data = path.read_bytes()
    tail = data.index(features[-2000:])                   # the last overflow page of example 2
    path.write_bytes(data[:tail] + b"\0" * 2000 + data[tail + 2000:])
    _refused(path, r"damaged .*features of example 2 \(sw/up\) do not match their checksum")


def test_a_read_only_store_file_is_found_at_open(tmp_path, read_only):
    """A read-only store file is refused at open for writing and still opens read-only."""
    path = _store(tmp_path / "s.db")
    read_only(path)
    _refused(path, "the store file is read-only; make it writable")
    with DeviceStore.open(path, read_only=True) as store:
        assert store.counts("sw", "up") == (15, 15)


def test_a_valid_store_in_a_read_only_folder_says_so(tmp_path, read_only):
    """A good store in a read-only folder: the message says the store is valid and that SQLite
    needs to create -wal and -shm there; it still opens read-only."""
    folder = tmp_path / "shelf"
    folder.mkdir()
    path = _store(folder / "s.db")
    read_only(folder)
    message = _refused(path, "a valid device store, but its folder .* is read-only")
    assert "s.db-wal" in message and "not a readable" not in message
    with DeviceStore.open(path, read_only=True) as store:
        assert store.counts("sw", "up") == (15, 15)
    assert sorted(os.listdir(folder)) == ["s.db"]


def test_a_new_store_in_a_read_only_folder_is_refused(tmp_path, read_only):
    """Creating a store where nothing may be written says so; nothing appears."""
    folder = tmp_path / "shelf"
    folder.mkdir()
    read_only(folder)
    with pytest.raises(StoreError, match="cannot create the store: its folder .* is read-only"):
        DeviceStore.open(folder / "s.db")
    assert os.listdir(folder) == []


def test_a_foreign_database_with_a_wal_gets_no_new_files(tmp_path):
    """Inspecting a refused file that has a -wal (another program's, mid-session) adds nothing
    beside it and leaves both files byte-identical."""
    path = tmp_path / "other.db"
    conn = sqlite3.connect(path, isolation_level=None)
    conn.execute("PRAGMA journal_mode = WAL")
    conn.execute("CREATE TABLE t (x)")
    conn.execute("INSERT INTO t VALUES (1)")
    wal = sidecars(path)[0].read_bytes()
    try:
        _refused(path, "an SQLite database but not a homeskills")
        assert sidecars(path)[0].read_bytes() == wal
    finally:
        conn.close()


@pytest.mark.parametrize("fault", ["parent is a file", "damaged"])
def test_the_cli_prints_one_line_and_exits_non_zero(tmp_path, fault):
    """Through a command: `error: ...` on one line, exit 2, no traceback."""
    if fault == "parent is a file":
        (tmp_path / "f").write_text("x")
        path = tmp_path / "f" / "store.sqlite"
    else:
        path = _store(tmp_path / "s.db")
        with open(path, "r+b") as f:
            f.seek(4096 * 3)
            f.write(b"\0" * 4096)
    done = subprocess.run([sys.executable, "-m", "executive.train", "--world", "hrl_lab",
                           "--store", str(path)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and str(path) in lines[0]
    assert "Traceback" not in done.stderr
