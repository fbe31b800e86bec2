"""benchmarks.bench_lifelong's and bench_arm_check's bookkeeping: the trained copy, the drifts and
the tables (the draws and the checks themselves are benchmarks, not tests)."""
import sqlite3

import numpy as np

from benchmarks.bench_lifelong import trained_copy, to_markdown
from learning import DeviceStore, Example


def test_the_trained_copy_drops_the_trial_examples_and_leaves_the_store(tmp_path):
    source = tmp_path / "eval" / "home__dev.sqlite"
    source.parent.mkdir()
    with DeviceStore.open(source) as store:
        for tag in ("", "", "trial:dev:up:1000"):
            store.append("dev", "up", Example(np.zeros(4), True, np.zeros(3), tag=tag))
    copy_dir = tmp_path / "copy"
    copy_dir.mkdir()
    copy = trained_copy(source, copy_dir)
    count = lambda p: sqlite3.connect(p).execute("SELECT COUNT(*) FROM examples").fetchone()[0]
    assert (count(source), count(copy)) == (3, 2)


def test_the_table_counts_devices_back_within_ten_per_seed_and_condition():
    rows = [{"device": "h/a", "seed": 0, "condition": "default", "first": [True] * 20,
             "recovered": 0},
            {"device": "h/b", "seed": 0, "condition": "default", "first": [False] * 20,
             "recovered": None},
            {"device": "h/a", "seed": 0, "condition": "x=1", "first": [True] * 20,
             "recovered": 3},
            {"device": "h/b", "seed": 0, "condition": "x=1", "first": [True] * 20,
             "recovered": 11}]
    page = to_markdown(rows)
    assert "| default | 0 | 1 of 2 | 0, – | 20/40 |" in page
    assert "| x=1 | 0 | 1 of 2 | 3, 11 | 40/40 |" in page
    assert "| x=1 | all | 1 of 2 | median 7 | 40/40 |" in page


def test_the_arm_check_bench_draws_the_same_drifts_and_counts_what_it_corrected():
    from benchmarks.bench_arm_check import drifts, to_markdown
    first, again = drifts(3, seed=4), drifts(3, seed=4)
    assert all(np.array_equal(a, b) for a, b in zip(first, again))
    assert np.allclose(first[0], [0, 0, -0.02]) and not np.any(first[-1])
    assert all(0.01 <= np.linalg.norm(d) <= 0.03 for d in first[1:-1])
    rows = [{"home": "h", "device": "a", "drift": np.array([0, 0, -0.02]), "corrected": True,
             "correction": np.array([0, 0, -0.019]), "error": 0.001, "message": ""},
            {"home": "h", "device": "b", "drift": np.array([0, 0, -0.02]), "corrected": False,
             "correction": np.zeros(3), "error": 0.02, "message": "arm check: not seen"},
            {"home": "h", "device": "a", "drift": np.zeros(3), "corrected": False,
             "correction": np.zeros(3), "error": 0.0, "message": ""}]
    page = to_markdown(rows)
    assert "| 2 | 1 | 1.0 / 1.0 | 1 of 1 |" in page
    assert "- h/b: arm check: not seen" in page
