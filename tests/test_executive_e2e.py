"""End to end in the simulated hrl_lab with small images: tour, practice, run, run again."""
import json
import re
import subprocess
import sys

import pytest

from learning import DeviceStore


def cli(verb, *args, store, tmp_path):
    env = {"HOMESKILLS_STORE": str(store), "PATH": "/usr/bin:/bin"}
    quiet = ["--view", "off"] if verb in ("tour", "train", "run") else []   # no live view
    return subprocess.run([sys.executable, "-m", f"executive.{verb}", "--world", "hrl_lab",
                           "--image-size", "160x120", "--candidates", "120", *quiet, *args],
                          capture_output=True, text=True, timeout=300, env=env, cwd=tmp_path)


def _examples(store):
    return store.examples("rocker_switch", "rocker.on") + store.examples("rocker_switch",
                                                                         "rocker.off")


def assert_exit_matches_tree_status(proc):
    """`run` ended without a fault, printed the tree's status, and exits 0 exactly when the
    tree succeeded (1 when a skill failed every try)."""
    assert "Traceback" not in proc.stderr, proc.stderr
    assert not re.search(r"^error: ", proc.stderr, re.MULTILINE), proc.stderr    # no fault
    status = re.search(r"^op\.yaml: (SUCCESS|FAILURE) after \d+ ticks$", proc.stdout, re.MULTILINE)
    assert status, proc.stdout
    assert proc.returncode == (0 if status.group(1) == "SUCCESS" else 1)


def test_tour_practice_and_two_runs_learn_into_the_store(tmp_path):
    """Tour → 2 practice visits → run → run: every outcome is in the store, runs add to it."""
    store = tmp_path / "store.sqlite"
    tour = cli("tour", store=store, tmp_path=tmp_path)
    assert tour.returncode == 0, tour.stderr
    assert "stored rocker_switch" in tour.stdout
    train = cli("train", "--max-visits", "2", store=store, tmp_path=tmp_path)
    poses = [tuple(map(int, m)) for m in
             re.findall(r"^rocker_switch\s+rocker\.o\w+\s+\d+\s+\d+\s+(\d+)/(\d+)$",
                        train.stdout, re.MULTILINE)]
    assert len(poses) == 2, train.stdout + train.stderr      # one table row per skill
    converged = all(done == total for done, total in poses)
    assert train.returncode == (0 if converged else 1), train.stderr   # 1: resumable, no error
    assert "error" not in train.stderr
    tree = tmp_path / "op.yaml"
    # off then on: whatever state practice left the switch in, each run acts at least once
    # (an operate whose skill's own last success already left the device in its end state
    # is skipped)
    tree.write_text("tree:\n  sequence:\n    memory: true\n    children:\n"
                    "      - operate: {device: rocker_switch, skill: rocker.off, tries: 3}\n"
                    "      - operate: {device: rocker_switch, skill: rocker.on, tries: 3}\n")
    with DeviceStore.open(store) as s:
        before = len(_examples(s))
    first = cli("run", str(tree), "--trace", str(tmp_path / "t.jsonl"), store=store,
                tmp_path=tmp_path)
    assert_exit_matches_tree_status(first)
    with DeviceStore.open(store) as s:
        after_first = _examples(s)
        runtime = [e for e in after_first if e.origin == "runtime"]
        assert len(after_first) > before and len(runtime) == first.stdout.count("recorded ")
    second = cli("run", str(tree), store=store, tmp_path=tmp_path)
    assert_exit_matches_tree_status(second)
    with DeviceStore.open(store) as s:
        assert len(_examples(s)) > len(after_first)
    events = [json.loads(l) for l in (tmp_path / "t.jsonl").read_text().splitlines()]
    assert any("act(rocker_switch, rocker." in e.get("node", "") for e in events)
    shown = subprocess.run([sys.executable, "-m", "executive.trace", str(tmp_path / "t.jsonl")],
                           capture_output=True, text=True, timeout=60)
    assert shown.returncode == 0 and "act(rocker_switch, rocker." in shown.stdout


def test_unknown_device_exits_with_one_line(tmp_path):
    """`tour --device` with a wrong name: exit non-zero, one line, a suggestion."""
    proc = cli("tour", "--device", "rocker_swich", store=tmp_path / "s.db", tmp_path=tmp_path)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode != 0 and len(lines) == 1 and "did you mean 'rocker_switch'" in lines[0]
