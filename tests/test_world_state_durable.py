"""The simulated home keeps its device states as durably as the store: kill -9 at any tick and
the world file holds the devices' true state of that tick (no roll back on the next session)."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap

import pytest

import worlds
from homeskills.errors import ConfigError

# The child opens a session like every command does, then presses the rocker on and off at a
# point that works, one tick at a time. After each tick it prints the true device states and
# waits for a line on stdin: the parent decides at which tick it dies.
CHILD = textwrap.dedent('''
    import json, sys
    import numpy as np
    from executive.wiring import open_session
    from skills.builtin.rocker import RockerOff, RockerOn

    session = open_session("hrl_lab", sys.argv[1], image_size=(64, 48))
    world = session.world
    stop = world.home.tour[0]
    spec = world.home.devices[stop.device]
    world.place_robot(stop.parking_pose)
    to_base = np.linalg.inv(world.true_pose().matrix())
    start_on = world.ground_truth(stop.device)["on"]
    tick = 0
    for cls, dz in ([(RockerOff, -0.02), (RockerOn, 0.02)] * 3)[0 if start_on else 1:]:
        point = (to_base @ np.append(spec.to_map([0.0, 0.0, dz]), 1.0))[:3]
        run = cls().execute(world.robot, point, safe_zone=spec.safe_zone)
        while True:
            try:
                next(run)
            except StopIteration:
                break
            tick += 1
            print(tick, json.dumps(world.device_states()), flush=True)
            sys.stdin.readline()
    print("done", flush=True)
''')


def _run_and_kill(store, kill_after_flips: int, extra_ticks: int):
    """Start the child, let it run until the rocker flipped ``kill_after_flips`` times plus
    ``extra_ticks`` ticks, SIGKILL it there; return the true states of its last tick."""
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(store)], stdin=subprocess.PIPE,
                             stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    flips, last, since_flip, previous = 0, None, None, None
    try:
        while True:
            line = child.stdout.readline()
            assert line and line.strip() != "done", "the child ended before the kill"
            _, states = line.split(" ", 1)
            last = json.loads(states)
            on = last["rocker_switch"]["on"]
            if previous is not None and on != previous:
                flips += 1
                since_flip = 0
            elif since_flip is not None:
                since_flip += 1
            previous = on
            if flips >= kill_after_flips and (since_flip or 0) >= extra_ticks:
                break
            child.stdin.write("\n")
            child.stdin.flush()
        os.kill(child.pid, signal.SIGKILL)           # it waits on stdin: mid-motion, mid-skill
        child.wait(timeout=30)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == -signal.SIGKILL
    return last


@pytest.mark.parametrize("flips, extra", [(1, 0), (2, 3)])
def test_kill_9_mid_skill_leaves_the_true_state_on_disk(tmp_path, flips, extra):
    """Killed right after the rocker flipped (the skill still pressing), or a few ticks into
    the return motion of the second flip: the world file holds that tick's true state, and the
    next session starts from it."""
    store = tmp_path / "store.sqlite"
    truth = _run_and_kill(store, flips, extra)
    saved = json.loads((tmp_path / "store.hrl_lab.world.json").read_text())
    assert saved["home"] == "hrl_lab"
    assert saved["devices"] == truth
    from executive.wiring import open_session
    session = open_session("hrl_lab", store, image_size=(32, 24))
    try:
        assert session.world.ground_truth("rocker_switch")["on"] is truth["rocker_switch"]["on"]
    finally:
        session.close()


def test_every_change_is_written_and_only_changes(tmp_path):
    """The file follows set_device_state at once and a drawer while it moves; a world at rest
    does not rewrite it."""
    path = tmp_path / "world.json"
    with worlds.SimWorld("aware_home", seed=0, image_size=(32, 24)) as world:
        world.keep_states_in(path)
        world.set_device_state("dark_brown_drawer", open=0.12)
        assert json.loads(path.read_text())["devices"]["dark_brown_drawer"] == {"open": 0.12}
        stamp = path.stat().st_mtime_ns
        world.step(80)                               # ten ticks of nothing happening
        assert path.stat().st_mtime_ns == stamp
        import pybullet as p
        body = world.devices["dark_brown_drawer"].body
        p.resetJointState(body, 0, 0.12, 0.3, physicsClientId=world.client)  # a shove
        world.step(8)
        moving = json.loads(path.read_text())["devices"]["dark_brown_drawer"]["open"]
        assert moving == pytest.approx(world.ground_truth("dark_brown_drawer")["open"], abs=1e-9)
        assert moving > 0.12


def test_a_damaged_world_file_is_refused_and_left_alone(tmp_path):
    """A world file that is not JSON is a one-line error naming it; it is not overwritten."""
    path = tmp_path / "world.json"
    path.write_text("{not json")
    with worlds.SimWorld("hrl_lab", seed=0, image_size=(32, 24)) as world:
        with pytest.raises(ConfigError, match=r"world.json: not a world-state file .*delete it"):
            world.keep_states_in(path)
    assert path.read_text() == "{not json"
