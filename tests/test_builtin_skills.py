"""The six built-in skills: each succeeds at a good point and fails at a bad one, decides from
sensors only, stops cleanly when closed, and ends within its tick budget on a miss."""
from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

from _bench_scene import START_STATE, BenchWorld, really_changed, run_skill
from skills.builtin.drawer import DrawerClose, DrawerOpen
from skills.builtin.light_switch import LightSwitchDown, LightSwitchUp
from skills.builtin.rocker import RockerOff, RockerOn

CM = 0.01
SKILLS = {s.name: s for s in (LightSwitchUp(), LightSwitchDown(), RockerOn(), RockerOff(),
                              DrawerOpen(), DrawerClose())}
KIND = {"light_switch.up": "toggle", "light_switch.down": "toggle", "rocker.on": "rocker",
        "rocker.off": "rocker", "drawer.open": "drawer", "drawer.close": "drawer"}
# (device y, device x, z) of a point where the skill works, and one where it does not
GOOD = {"light_switch.up": (0, 0, -2.5 * CM), "light_switch.down": (0, 0, 2.5 * CM),
        "rocker.on": (0, 0, 2.2 * CM), "rocker.off": (0, 0, -2.2 * CM),
        "drawer.open": (0, 0, 0), "drawer.close": (5 * CM, 0.25, 4 * CM)}
BAD = {"light_switch.up": (0, 0, 1.5 * CM), "light_switch.down": (0, 0, -1.5 * CM),
       "rocker.on": (0, 0, -2.2 * CM), "rocker.off": (0, 0, 2.2 * CM),
       "drawer.open": (0, 0, 4 * CM), "drawer.close": (30 * CM, 0, 0)}


@pytest.fixture(scope="module")
def benches():
    worlds = {kind: BenchWorld(kind, seed=2) for kind in ("toggle", "rocker", "drawer")}
    yield worlds
    for world in worlds.values():
        world.close()


def _attempt(world, name, where):
    y, x, z = where
    world.reset(**START_STATE[name])
    before = world.ground_truth()
    outcome, ticks = run_skill(world.robot, SKILLS[name], world.device_point(y, z, x))
    return outcome, ticks, really_changed(name, before, world.ground_truth())


@pytest.mark.parametrize("name", list(SKILLS))
def test_succeeds_at_a_good_point_and_fails_at_a_bad_one(benches, name):
    """At a good point the device changes and the skill says so; at a bad one neither."""
    world = benches[KIND[name]]
    outcome, ticks, changed = _attempt(world, name, GOOD[name])
    assert changed and outcome.success, outcome.reason
    assert outcome.next_point is not None and ticks <= SKILLS[name].max_ticks
    outcome, _, changed = _attempt(world, name, BAD[name])
    assert not changed and not outcome.success, outcome.reason


@pytest.mark.parametrize("name", ["light_switch.up", "rocker.on", "drawer.open", "drawer.close"])
def test_a_miss_in_free_air_ends_within_the_budget(benches, name):
    """Aimed at empty air beside the device, the skill fails within max_ticks."""
    world = benches[KIND[name]]
    outcome, ticks, changed = _attempt(world, name, (0.35, 0, 0.0))
    assert not outcome.success and not changed
    assert 0 < ticks <= SKILLS[name].max_ticks


def test_closing_a_skill_mid_run_stops_the_arm_and_opens_the_gripper(benches):
    """Closing the generator mid-motion leaves the tool still and the gripper open."""
    world = benches["toggle"]
    world.reset(on=False)
    run = SKILLS["light_switch.up"].execute(world.robot, world.device_point(0, -2.5 * CM))
    for _ in range(40):
        next(run)
    run.close()
    here = world.arm.tool_position()
    world.step(60)
    assert np.linalg.norm(world.arm.tool_position() - here) < 0.003
    assert world.arm.gripper_opening() > 0.03


@pytest.mark.parametrize("name, offset", [("light_switch.up", 0.05), ("light_switch.down", -0.05),
                                          ("rocker.on", -0.04), ("rocker.off", 0.04)])
def test_switches_hand_on_the_point_shifted_vertically(benches, name, offset):
    """A switch skill's next_point is its point moved up or down by the declared offset."""
    world = benches[KIND[name]]
    y, x, z = GOOD[name]
    world.reset(**START_STATE[name])
    point = world.device_point(y, z, x)
    outcome, _ = run_skill(world.robot, SKILLS[name], point)
    assert np.allclose(outcome.next_point, point + [0, 0, offset])


def test_drawer_open_hands_on_the_tool_tip_at_the_pulled_handle(benches):
    """drawer.open's next_point is where the gripper ended: at the handle of the open drawer."""
    world = benches["drawer"]
    outcome, _, changed = _attempt(world, "drawer.open", GOOD["drawer.open"])
    assert changed and outcome.success
    opening = world.ground_truth()["open"]
    handle = world.device_point(0.0, 0.0, opening + world.device.mechanics.handle_standoff)
    assert np.linalg.norm(outcome.next_point - handle) < 0.03


def test_built_in_skills_import_no_simulator():
    """No built-in skill module imports pybullet or worlds (sensors only, via skills.Robot)."""
    folder = Path(__file__).resolve().parents[1] / "skills" / "builtin"
    for path in folder.glob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            for name in names:
                assert not name.startswith(("pybullet", "worlds")), f"{path.name} imports {name}"


def test_same_seed_same_outcome_different_seed_different_noise():
    """Two benches with one seed give identical outcomes and tool paths; another seed's
    execution noise moves the tool differently."""
    ends = []
    for seed in (5, 5, 6):
        world = BenchWorld("toggle", seed=seed)
        world.reset(on=False)
        outcome, ticks = run_skill(world.robot, SKILLS["light_switch.up"],
                                   world.device_point(0, -2.5 * CM))
        ends.append((outcome.success, outcome.reason, ticks, tuple(world.arm.tool_position())))
        world.close()
    assert ends[0] == ends[1]
    assert ends[0][3] != ends[2][3]
