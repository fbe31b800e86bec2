"""The out-of-tree robot plugin (examples/homeskills-rosbridge): its own test suite, which
drives the adapter against a stand-in rosbridge server over a real websocket, passes."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "homeskills-rosbridge"


def test_the_rosbridge_adapter_suite_passes():
    """Runs examples/homeskills-rosbridge/tests (needs roslibpy and websockets, in [test])."""
    pytest.importorskip("roslibpy")
    pytest.importorskip("websockets")
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                          str(EXAMPLE / "tests")], cwd=EXAMPLE, capture_output=True, text=True,
                         timeout=600)
    tail = run.stdout.strip().splitlines()[-1] if run.stdout.strip() else run.stderr[-2000:]
    assert run.returncode == 0, run.stdout[-4000:] + run.stderr[-2000:]
    assert " passed" in tail and "failed" not in tail and "skipped" not in tail
