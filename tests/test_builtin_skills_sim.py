"""The built-in skills in the simulated home (``worlds.SimWorld``, small images).

From each tour stop's parking pose in ``aware_home`` and in the held-out ``canal_flat``, every
skill of the stop's pair succeeds at a good point on its device and fails at a bad one, as the
ground truth confirms.
"""
from __future__ import annotations

import numpy as np
import pytest

from _bench_scene import really_changed, run_skill
from skills.builtin.drawer import DrawerClose, DrawerOpen
from skills.builtin.light_switch import LightSwitchDown, LightSwitchUp
from skills.builtin.rocker import RockerOff, RockerOn

CM = 0.01
SKILLS = {s.name: s for s in (LightSwitchUp(), LightSwitchDown(), RockerOn(), RockerOff(),
                              DrawerOpen(), DrawerClose())}
START = {"light_switch.up": {"on": False}, "light_switch.down": {"on": True},
         "rocker.on": {"on": False}, "rocker.off": {"on": True},
         "drawer.open": {"open": 0.0}, "drawer.close": {"open": 0.22}}
GOOD = {"light_switch.up": (0, -2.5 * CM), "light_switch.down": (0, 2.5 * CM),
        "rocker.on": (0, 2.2 * CM), "rocker.off": (0, -2.2 * CM),
        "drawer.open": (0, 0), "drawer.close": (3 * CM, 3 * CM)}
BAD = {"light_switch.up": (0, 1.5 * CM), "light_switch.down": (0, -1.5 * CM),
       "rocker.on": (0, -2.2 * CM), "rocker.off": (0, 2.2 * CM),
       "drawer.open": (0, 4 * CM), "drawer.close": (0, 0)}   # close: the drawer is shut


HOMES = ("aware_home", "canal_flat")


@pytest.fixture(scope="module")
def worlds_by_home():
    from worlds.sim import SimWorld
    opened = {}

    def world(home):
        if home not in opened:
            opened[home] = SimWorld(home, seed=4, image_size=(80, 60))
        return opened[home]
    yield world
    for sim in opened.values():
        sim.close()


def _point(world, stop, name, y, z):
    """A point on the device's face (on the open front for a drawer), in the true base frame."""
    spec = world.home.devices[stop.device]
    x = world.ground_truth(stop.device).get("open", 0.0)
    T_base_map = np.linalg.inv(world.true_pose().matrix())
    return (T_base_map @ spec.T_map_device @ np.array([x, y, z, 1.0]))[:3]


def _stops():
    from worlds.home import load_home
    return [(home, stop.device, name) for home in HOMES for stop in load_home(home).tour
            for name in stop.skills]


@pytest.mark.parametrize("home, device, name", _stops())
def test_skill_works_in_the_simulated_home(worlds_by_home, home, device, name):
    """Good point: the device changes and the skill says so; bad point: neither."""
    world = worlds_by_home(home)
    stop = next(s for s in world.home.tour if s.device == device)
    for where, expected in ((GOOD[name], True), (BAD[name], False)):
        start = dict(START[name])
        if name == "drawer.close" and not expected:
            start = {"open": 0.0}
        world.place_robot(stop.parking_pose)     # stow the tool before the device jumps
        world.set_device_state(device, **start)
        before = world.ground_truth(device)
        outcome, ticks = run_skill(world.robot, SKILLS[name], _point(world, stop, name, *where))
        changed = really_changed(name, before, world.ground_truth(device))
        assert changed is expected, f"{name} at {where}: device changed={changed}"
        assert outcome.success is expected, outcome.reason
        assert not outcome.moved, outcome.reason     # a failure here moved nothing
        assert ticks <= SKILLS[name].max_ticks


def test_drawer_close_sees_a_front_left_standing_proud():
    """Pushed 1.5 cm above the front's top edge, the palm (4.5 cm behind the fingertips) closes the drawer until the fingers
    meet the cabinet frame — a finger's length (4 cm) short. The tool was blocked in contact,
    so touch alone says closed; the look after the push sees the front standing proud, and the
    failed push says it moved the drawer."""
    from worlds.sim import SimWorld
    with SimWorld("aware_home", seed=4, image_size=(160, 120)) as world:
        device = "white_ikea_drawer"
        stop = next(s for s in world.home.tour if s.device == device)
        top = world.home.devices[device].size[1] / 2
        verdicts = {}
        for margin in (0.0, DrawerClose().config["flush_margin"]):
            world.place_robot(stop.parking_pose)
            world.set_device_state(device, open=0.2)
            skill = DrawerClose(flush_margin=margin)
            # a point 3 cm behind the front (on the frame above it, as the cloud had it when
            # the drawer was shut): the reach's overshoot brings the palm onto the front's edge
            point = _point(world, stop, "drawer.close", 0.0, top + 1.5 * CM) + [0.03, 0, 0]
            outcome, ticks = run_skill(world.robot, skill, point)
            left_open = world.ground_truth(device)["open"]
            assert 0.03 < left_open < 0.06, (left_open, outcome.reason)
            assert ticks <= skill.max_ticks
            verdicts[margin] = outcome
        assert verdicts[0.0].success, verdicts[0.0].reason          # touch alone is fooled
        checked = verdicts[DrawerClose().config["flush_margin"]]
        assert not checked.success and "proud" in checked.reason, checked.reason
        assert checked.moved and not verdicts[0.0].moved    # it moved the drawer: look again
