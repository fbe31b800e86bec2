"""Over 200 executions per pair at random points, verification agrees with the ground truth, and
the complement at ``next_point`` resets the device.

The executions run on the test bench (``_bench_scene``: one device, real 80×60 renders, the arm's
default execution noise) like a training session: the device's state decides which skill of the
pair runs; half the points are drawn near the region where the skill works, half broadly around
the device; after most verified successes (70 %) the complement runs once at the returned
``next_point`` (the reset), after the others at a random point. Run with ``-s`` to see the
confusion matrices and reset rates.
"""
from __future__ import annotations

import numpy as np
import pytest

from _bench_scene import DEVICE_SIZES, START_STATE, BenchWorld, really_changed, run_skill
from skills.builtin.drawer import DrawerClose, DrawerOpen
from skills.builtin.light_switch import LightSwitchDown, LightSwitchUp
from skills.builtin.rocker import RockerOff, RockerOn

EXECUTIONS = 200
RESET_SHARE = 0.7      # share of verified successes followed by the complement at next_point
PAIRS = {  # kind: (B, B*, where each works best (device y, z), broad σ (y, z))
    "toggle": (LightSwitchUp(), LightSwitchDown(),
               {"light_switch.up": (0.0, -0.025), "light_switch.down": (0.0, 0.025)},
               (0.03, 0.04)),
    "rocker": (RockerOn(), RockerOff(), {"rocker.on": (0.0, 0.022), "rocker.off": (0.0, -0.022)},
               (0.03, 0.04)),
    "drawer": (DrawerOpen(), DrawerClose(), {"drawer.open": (0.0, 0.0), "drawer.close": (0.0, 0.0)},
               (0.22, 0.12)),
}


def _pick_skill(kind, b, b_star, state):
    if kind == "drawer":
        return b if state["open"] < 0.12 else b_star
    return b_star if state["on"] else b


def _random_point(world, kind, skill, good, broad, rng):
    if rng.random() < 0.5:
        y, z = rng.normal(good[skill.name], 0.01)
    else:
        y, z = rng.normal(0.0, broad)
    x = 0.0
    width, height = DEVICE_SIZES[kind]
    if kind == "drawer" and abs(y) <= width / 2 and abs(z) <= height / 2:
        x = world.ground_truth()["open"]    # on the (possibly open) drawer front
    return world.device_point(y, z, x)


def _session(kind, seed):
    b, b_star, good, broad = PAIRS[kind]
    rng = np.random.default_rng(seed)
    world = BenchWorld(kind, seed=seed)
    world.reset(**START_STATE[b.name])
    confusion = {name: np.zeros((2, 2), int) for name in (b.name, b_star.name)}
    resets = {b.name: [0, 0], b_star.name: [0, 0]}     # per first skill: [tried, back]
    pending = None
    try:
        for _ in range(EXECUTIONS):
            before = world.ground_truth()
            skill = _pick_skill(kind, b, b_star, before)
            reset_of = None
            if pending is not None and pending[0] is skill:
                reset_of, point = pending[1], pending[2]
            else:
                point = _random_point(world, kind, skill, good, broad, rng)
            pending = None
            outcome, ticks = run_skill(world.robot, skill, point)
            assert ticks <= skill.max_ticks
            truth = really_changed(skill.name, before, world.ground_truth())
            confusion[skill.name][int(not truth), int(not outcome.success)] += 1
            if reset_of is not None:
                resets[reset_of][0] += 1
                resets[reset_of][1] += truth
            elif outcome.success and rng.random() < RESET_SHARE:
                other = b_star if skill is b else b
                pending = (other, skill.name, outcome.next_point)
    finally:
        world.close()
    return confusion, resets


def _report(kind, confusion, resets) -> str:
    lines = [f"{kind}: {EXECUTIONS} executions, rows = ground truth, columns = verification"]
    for name, m in confusion.items():
        lines.append(f"  {name:18s} changed:   verified ok {m[0, 0]:4d}  "
                     f"verified fail {m[0, 1]:4d}")
        lines.append(f"  {'':18s} unchanged: verified ok {m[1, 0]:4d}  verified fail {m[1, 1]:4d}")
    total = sum(confusion.values())
    lines.append(f"  agreement {np.trace(total) / total.sum():.1%}")
    for name, (tried, back) in resets.items():
        rate = f"{back / tried:.0%}" if tried else "n/a"
        lines.append(f"  reset after a successful {name}: {back}/{tried} = {rate}")
    return "\n".join(lines)


@pytest.mark.parametrize("kind", ["toggle", "rocker", "drawer"])
def test_verification_agrees_with_truth_and_resets_work(kind):
    """≥ 98 % agreement over 200 executions; B* at B's next_point resets most successful B runs.

    (The reverse, B at B*'s next_point, is printed too; for drawers it is low by design: the
    push ends wherever on the front it pushed, which is rarely on the handle.)"""
    confusion, resets = _session(kind, seed=7)
    print("\n" + _report(kind, confusion, resets))
    total = sum(confusion.values())
    assert total.sum() == EXECUTIONS
    assert np.trace(total) / total.sum() >= 0.98
    assert total[0, 0] >= 20 and total[1, 1] >= 20      # both outcomes well represented
    tried, back = resets[PAIRS[kind][0].name]       # B then B* at B's next_point
    assert tried >= 10
    assert back / tried >= 0.8
