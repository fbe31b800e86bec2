"""Trace v2 (header, tree definition, unique ids, decisions), the live view, the trace CLI."""
import io
import json
import re
import subprocess
import sys
import time

import numpy as np
import py_trees
import pytest
from py_trees.common import Status

from executive.context import Context
from executive.live import LiveView
from executive.loader import TREES_DIR, load_tree
from executive.runner import run_tree
from executive.subtrees import BuildEnv, operate, tour
from executive.testing import DEVICE, scripted_pair, stand_in_handles
from executive.trace import read_trace, timeline
from executive.tracing import TRACE_SCHEMA, Tracer, node_path, tree_definition
from executive.wiring import load_home
from skills.registry import SkillRegistry

ON = "scripted.on"


@pytest.fixture
def handles(tmp_path):
    h = stand_in_handles(tmp_path / "s.db", seed=3, skills=scripted_pair(lambda p: p[2] > 1.0))
    yield h
    h["store"].close()


def _tour_then_operate(handles, tracer):
    """Tour the stand-in device (so a classifier exists), then operate it, traced."""
    env = BuildEnv(handles["home"], handles["registry"])
    run_tree(tour(env, DEVICE), context=Context(origin="tour"), tracer=tracer, **handles)
    return run_tree(operate(env, DEVICE, ON, tries=4, skip_if_done=False),
                    context=Context(origin="runtime"), tracer=tracer, **handles)


def test_siblings_with_one_name_get_distinct_paths_and_ids():
    """evening_routine has two 'force success' children: their paths and ids differ."""
    root = load_tree(TREES_DIR / "evening_routine.yaml", home=load_home("aware_home"),
                     registry=SkillRegistry.discover())
    nodes = tree_definition(root)
    twins = [n for n in nodes if n["parent"] == nodes[0]["id"] and n["name"] == "force success"]
    assert [n["path"] for n in twins] == ["evening routine/force success[1]",
                                          "evening routine/force success[2]"]
    assert len({n["id"] for n in nodes}) == len(nodes) == len(list(root.iterate()))
    assert len({n["path"] for n in nodes}) == len(nodes)
    operate_node = next(n for n in nodes if n["kind"] == "select_point")
    assert operate_node["params"]["strategy"] == "mode"


def test_a_trace_file_has_header_trees_statuses_and_decisions(handles, tmp_path):
    """The file: one header (schema, versions, meta), a tree record per run, status records
    from the post-tick hook, decision records of perceive / select / act, an end record."""
    path = tmp_path / "t.jsonl"
    tracer = Tracer(path, meta={"home": "stand_in_home", "seed": 3, "command": "test"})
    result = _tour_then_operate(handles, tracer)
    tracer.close()
    records = [json.loads(line) for line in path.read_text().splitlines()]
    header = records[0]
    assert header["type"] == "header" and header["schema"] == TRACE_SCHEMA
    assert header["seed"] == 3 and header["home"] == "stand_in_home"
    assert set(header["versions"]) == {"homeskills", "py_trees", "python"}
    assert {"python", "numpy", "scikit-learn", "pybullet", "processor"} <= \
        set(header["environment"])
    trees = [r for r in records if r["type"] == "tree"]
    assert [t["run"] for t in trees] == [1, 2]
    ids = {n["id"] for t in trees for n in t["nodes"]}
    assert len(ids) == sum(len(t["nodes"]) for t in trees)        # unique across the file
    statuses = [r for r in records if r["type"] == "status"]
    assert statuses and all(r["id"] in ids for r in statuses)
    assert records[-1]["type"] == "end"
    decisions = [r for r in records if r["type"] == "decision" and r["run"] == 2]
    steps = [d["step"] for d in decisions]
    assert steps[0] == "perceive" and "select" in steps and "act" in steps
    seen = next(d for d in decisions if d["step"] == "perceive")
    assert len(seen["candidates"]) == len(seen["pixels"]) == 40
    chosen = next(d for d in decisions if d["step"] == "select")
    assert chosen["decisions"] is not None and len(chosen["decisions"]) == 40
    assert chosen["value"] == pytest.approx(chosen["decisions"][chosen["candidate"]], abs=1e-4)
    assert chosen["point"] == pytest.approx(seen["candidates"][chosen["candidate"]], abs=1e-4)
    acts = [d for d in decisions if d["step"] == "act"]
    assert acts[-1]["success"] == result.ok and acts[-1]["reason"]


def test_trace_reads_version_1_files(tmp_path):
    """A v1 trace (bare status events, no header) still reads and prints."""
    path = tmp_path / "v1.jsonl"
    path.write_text('{"time": 1.0, "tick": 1, "node": "root/act(d, s)", "status": "RUNNING", '
                    '"message": "acting"}\n{"time": 2.0, "tick": 9, "node": "root", '
                    '"status": "SUCCESS", "message": ""}\n')
    trace = read_trace(path)
    assert trace.version == 1 and len(trace.events) == 2
    lines = timeline(trace.records, leaves_only=True)
    assert len(lines) == 1 and "act(d, s)" in lines[0]


def test_an_unknown_trace_schema_is_one_located_line(tmp_path):
    path = tmp_path / "t.jsonl"
    path.write_text('{"type": "header", "schema": "homeskills.trace/9"}\n')
    proc = subprocess.run([sys.executable, "-m", "executive.trace", str(path)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert f"{path}:1: trace schema 'homeskills.trace/9'" in proc.stderr


def test_trace_cli_leaves_only_and_decisions(handles, tmp_path):
    """`trace --leaves-only` prints leaves flush left, with the decision lines under them."""
    path = tmp_path / "t.jsonl"
    tracer = Tracer(path)
    _tour_then_operate(handles, tracer)
    tracer.close()
    proc = subprocess.run([sys.executable, "-m", "executive.trace", str(path), "--leaves-only"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("# ")                                 # the header line
    assert not any("attempt " in line and "↳" not in line for line in lines)   # no composites
    assert any("↳ chose candidate" in line and "decision" in line for line in lines)
    assert any("↳ outcome:" in line for line in lines)


def test_trace_follow_prints_a_growing_file_and_stops_at_its_end(handles, tmp_path):
    """`trace --follow` prints records as they are written and exits at the end record."""
    path = tmp_path / "t.jsonl"
    tracer = Tracer(path)
    proc = subprocess.Popen([sys.executable, "-m", "executive.trace", str(path), "--follow"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)                              # the follower is waiting on a partial file
    _tour_then_operate(handles, tracer)
    assert proc.poll() is None                   # no end record yet: still following
    tracer.close()
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    assert "act(" in out and "↳ outcome:" in out


def _scripted_tree():
    root = py_trees.composites.Sequence("routine", memory=True)
    root.add_children([py_trees.behaviours.StatusQueue("first", [Status.RUNNING, Status.RUNNING],
                                                       Status.SUCCESS),
                       py_trees.behaviours.Success("second")])
    return root


def test_live_view_lines_mode_prints_every_status_change():
    """Not on a terminal: one plain line per status change, no escape codes."""
    out = io.StringIO()
    tracer = Tracer(sinks=[LiveView(out, mode="auto")])
    run_tree(_scripted_tree(), tracer=tracer)
    tracer.close()
    lines = out.getvalue().splitlines()
    assert "\x1b" not in out.getvalue()
    assert [line.split()[1:3] for line in lines if "first" in line] == [
        ["#1", "RUNNING"], ["#3", "SUCCESS"]]
    assert [line.split()[1:4] for line in lines if line.split()[3] == "routine"] == [
        ["#1", "RUNNING", "routine"], ["#3", "SUCCESS", "routine"]]


def test_live_view_tree_mode_redraws_py_trees_display_in_place():
    """On a terminal: py_trees' unicode tree with statuses, each frame over the last."""
    out = io.StringIO()
    view = LiveView(out, mode="tree", fps=0)           # fps 0: draw every tick
    tracer = Tracer(sinks=[view])
    root = _scripted_tree()
    run_tree(root, tracer=tracer)
    tracer.close()
    text = out.getvalue()
    parts = re.split(r"(?:\x1b\[(\d+)F)?\x1b\[J", text)      # [before, up, frame, up, ...]
    ups, frames = parts[1::2], parts[2::2]
    assert len(frames) >= 3 and ups[0] is None                    # the first frame: no move
    for up, previous in zip(ups[1:], frames):
        assert int(up) == len(previous.splitlines())              # back over the last frame
    last = frames[-1]
    assert last.splitlines()[0] == "tick 3  routine: SUCCESS"
    assert py_trees.display.unicode_tree(root, show_status=True).strip() in last


def test_node_path_without_twins_is_the_plain_name_chain():
    root = _scripted_tree()
    assert node_path(root.children[1]) == "routine/second"


def test_same_seed_same_trace(tmp_path):
    """Two stand-in runs with one seed write the same records (times and creation aside)."""
    def records(run):
        h = stand_in_handles(tmp_path / f"{run}.db", seed=5)
        tracer = Tracer(tmp_path / f"{run}.jsonl")
        try:
            _tour_then_operate(h, tracer)
        finally:
            tracer.close()
            h["store"].close()
        out = []
        for line in (tmp_path / f"{run}.jsonl").read_text().splitlines():
            r = json.loads(line)
            for key in ("time", "created", "ended", "message"):
                r.pop(key, None)
            out.append(r)
        return out
    assert records("a") == records("b")
