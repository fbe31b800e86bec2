"""Tests of durability under SIGKILL and of two processes appending at once."""
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np

from learning import DeviceStore

REPO = Path(__file__).resolve().parents[1]

_WRITER = textwrap.dedent("""
    import sys
    import numpy as np
    from learning.store import DeviceStore, Example
    path, worker, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
    with DeviceStore.open(path) as store:
        print("ready", flush=True)
        for i in range(n):
            ex = Example(np.full(16, i, np.float32), i % 2, np.zeros(3), frame_id=worker,
                         stamp=float(i))
            print(store.append("sw", "up", ex), flush=True)
""")


def _writer(path, worker, n):
    env = dict(os.environ, PYTHONPATH=str(REPO))
    return subprocess.Popen([sys.executable, "-c", _WRITER, str(path), worker, str(n)],
                            stdout=subprocess.PIPE, text=True, env=env, cwd=REPO)


def test_two_processes_appending_lose_nothing(tmp_path):
    """Two processes × 500 appends at the same time leave exactly 1,000 distinct rows."""
    path = tmp_path / "s.db"
    DeviceStore.open(path).close()
    writers = [_writer(path, f"w{k}", 500) for k in range(2)]
    outputs = [w.communicate(timeout=120)[0].split() for w in writers]
    assert all(w.returncode == 0 for w in writers)
    with DeviceStore.open(path) as store:
        rows = store.examples("sw", "up")
        assert len(rows) == 1000 and len({e.id for e in rows}) == 1000
        for k in range(2):
            mine = [e for e in rows if e.frame_id == f"w{k}"]
            assert [int(e.features[0]) for e in mine] == list(range(500))
        assert store.integrity_ok()
    assert sum(len(o) - 1 for o in outputs) == 1000


def test_sigkill_loses_no_committed_example(tmp_path):
    """A writer killed at a random moment loses none of the examples it reported committed."""
    rng = np.random.default_rng(1234)
    path = tmp_path / "s.db"
    DeviceStore.open(path).close()
    for trial in range(2):
        child = _writer(path, f"t{trial}", 100_000)
        assert child.stdout.readline().strip() == "ready"
        reported = []
        stop_after = int(rng.integers(20, 200))
        while len(reported) < stop_after:
            reported.append(int(child.stdout.readline()))
        time.sleep(float(rng.uniform(0, 0.02)))                # land inside a later append
        child.send_signal(signal.SIGKILL)
        child.wait(timeout=30)
        child.stdout.close()
        with DeviceStore.open(path) as store:
            stored = {e.id for e in store.examples("sw", "up") if e.frame_id == f"t{trial}"}
            assert set(reported) <= stored
            assert store.integrity_ok()
