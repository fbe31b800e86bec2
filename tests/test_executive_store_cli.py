"""`python -m executive.store`: show, export, backup, forget — on a small store made here."""
import csv
import subprocess
import sys

import numpy as np
import pytest

from learning.store import DeviceRecord, DeviceStore, Example


@pytest.fixture
def store_path(tmp_path):
    path = tmp_path / "store.sqlite"
    with DeviceStore.open(path) as store:
        for name, pair in (("lamp", ("light_switch.up", "light_switch.down")),
                           ("drawer", ("drawer.open", "drawer.close"))):
            store.add_device(DeviceRecord(name, "test_home", "toggle", pair, (0.0, 0.0, 0.0),
                                          np.zeros(3), ((1.0, 0.0, 0.0), (2.0, 0.0, 0.0))))
        rng = np.random.default_rng(0)
        for i in range(7):
            store.append("lamp", "light_switch.up", Example(
                rng.normal(size=12).astype(np.float32), label=i % 3 == 0,
                point=np.array([0.5, 0.01 * i, 1.0]), frame_id=f"f{i}",
                origin="tour" if i < 2 else "practice", stamp=1000.0 + i))
        store.append("drawer", "drawer.open", Example(np.ones(12, np.float32), True,
                                                      np.array([0.6, 0.0, 0.5]),
                                                      origin="runtime"))
        store.set_pose_converged("lamp", "light_switch.up", 1)
    return path


def store_cli(path, *args):
    return subprocess.run([sys.executable, "-m", "executive.store", "--store", str(path), *args],
                          capture_output=True, text=True, timeout=120)


def test_show_lists_devices_skills_labels_origins_convergence_and_size(store_path):
    proc = store_cli(store_path)
    assert proc.returncode == 0, proc.stderr
    rows = {tuple(line.split()[:4]): line.split() for line in proc.stdout.splitlines()
            if line.startswith(("lamp", "drawer"))}
    lamp = rows[("lamp", "test_home", "toggle", "light_switch.up")]
    assert lamp[4:7] == ["3", "4", "0"]                        # positives, negatives, wrong
    assert "practice 5, tour 2" in " ".join(lamp) and lamp[-2] == "1/2"
    assert rows[("drawer", "test_home", "toggle", "drawer.open")][4:6] == ["1", "0"]
    assert proc.stdout.startswith(f"store {store_path}  (") and " MB on disk)" in proc.stdout


def test_export_csv_and_npz_hold_every_example(store_path, tmp_path):
    csv_path, npz_path = tmp_path / "lamp.csv", tmp_path / "lamp.npz"
    assert store_cli(store_path, "export", "lamp", "--out", str(csv_path)).returncode == 0
    with csv_path.open() as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 7 and [r["label"] for r in rows] == ["1", "0", "0", "1", "0", "0", "1"]
    assert rows[0]["origin"] == "tour" and rows[6]["frame_id"] == "f6"
    assert store_cli(store_path, "export", "lamp", "--out", str(npz_path)).returncode == 0
    data = np.load(npz_path, allow_pickle=False)
    assert data["features"].shape == (7, 12) and data["label"].sum() == 3
    assert list(data["origin"][:2]) == ["tour", "tour"]
    again = store_cli(store_path, "export", "lamp", "--out", str(csv_path))
    assert again.returncode == 2 and "already exists" in again.stderr


def test_export_of_an_unknown_device_is_one_line_naming_the_known_ones(store_path, tmp_path):
    proc = store_cli(store_path, "export", "lam", "--out", str(tmp_path / "x.csv"))
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "drawer, lamp" in proc.stderr


def test_backup_is_one_consistent_file_and_never_overwrites(store_path, tmp_path):
    target = tmp_path / "copy.sqlite"
    assert store_cli(store_path, "backup", str(target)).returncode == 0
    with DeviceStore.open(target, read_only=True) as copy:
        assert len(copy.examples("lamp", "light_switch.up")) == 7
    before = target.read_bytes()
    again = store_cli(store_path, "backup", str(target))
    assert again.returncode == 2 and "--overwrite" in again.stderr
    assert target.read_bytes() == before


def test_forget_asks_first_then_backs_up_and_deletes_one_device(store_path):
    dry = store_cli(store_path, "forget", "lamp")
    assert dry.returncode == 1 and "run again with --yes" in dry.stdout
    with DeviceStore.open(store_path, read_only=True) as store:
        assert len(store.devices()) == 2
    done = store_cli(store_path, "forget", "lamp", "--yes")
    assert done.returncode == 0, done.stderr
    assert "7 examples" in done.stdout and "backup of the store" in done.stderr
    with DeviceStore.open(store_path, read_only=True) as store:
        assert [d.name for d in store.devices()] == ["drawer"]
        assert store.examples("lamp", "light_switch.up") == []
        assert len(store.examples("drawer", "drawer.open")) == 1
    backups = list(store_path.parent.glob("store.before-forget-lamp-*.sqlite"))
    assert len(backups) == 1
    with DeviceStore.open(backups[0], read_only=True) as old:
        assert len(old.examples("lamp", "light_switch.up")) == 7
    quiet = store_cli(store_path, "-q", "forget", "drawer", "--yes")
    assert quiet.returncode == 0 and quiet.stderr == ""          # -q: no info lines
