"""Scripted probes over each device's face: success comes from physics, in a compact region.

Each probe runs a built-in skill (sensors only, no learning) at every point of a grid on the
device face, from the skill's start state, with the arm's execution noise off so the map shows
the mechanics. Run with ``-s`` to see the maps: '#' success, '.' failure, '!' where the skill's
verification disagreed with the simulator's ground truth.
"""
from __future__ import annotations

import numpy as np
from scipy import ndimage

from _bench_scene import BenchWorld, format_map, probe, run_skill
from skills.builtin.drawer import DrawerClose, DrawerOpen
from skills.builtin.light_switch import LightSwitchUp
from skills.builtin.rocker import RockerOn

CM = 0.01


def _cell(ys, zs, y, z):
    return int(np.argmin(np.abs(np.asarray(zs) - z))), int(np.argmin(np.abs(np.asarray(ys) - y)))


def _run_probe(kind, skill, ys, zs):
    world = BenchWorld(kind, execution_noise=0.0)
    try:
        verified, truth = probe(world, skill, ys, zs)
    finally:
        world.close()
    print("\n" + format_map(verified, truth, ys, zs, f"{skill.name} on a {kind}"))
    return verified, truth


def _assert_compact(verified, truth):
    """Verification matches the truth, and the successes form one connected region."""
    assert np.mean(verified == truth) >= 0.98
    _, regions = ndimage.label(truth)
    assert regions == 1, f"success split into {regions} regions"


def _successes_within(truth, ys, zs, y_range, z_range):
    rows, cols = np.nonzero(truth)
    zs_hit, ys_hit = np.asarray(zs)[rows], np.asarray(ys)[cols]
    return (ys_hit.min() >= y_range[0] - 1e-9 and ys_hit.max() <= y_range[1] + 1e-9
            and zs_hit.min() >= z_range[0] - 1e-9 and zs_hit.max() <= z_range[1] + 1e-9)


def test_toggle_up_succeeds_only_on_a_band_below_the_pivot():
    """Slide-up flips the toggle from 1–4 cm below the pivot within ~1 cm sideways; it fails
    at the pivot, above it, far left/right, on the wall beside the plate and below it."""
    ys = np.array([-5, -3, -2, -1.5, -1, -0.5, 0, 0.5, 1, 1.5, 2, 3, 5]) * CM
    zs = np.array([-8, -6.5, -5, -4, -3, -2, -1, 0, 1, 2]) * CM
    verified, truth = _run_probe("toggle", LightSwitchUp(), ys, zs)
    _assert_compact(verified, truth)
    assert _successes_within(truth, ys, zs, (-1.5 * CM, 1.5 * CM), (-4.5 * CM, -0.5 * CM))
    assert 6 <= truth.sum() <= 30
    assert truth[_cell(ys, zs, 0, -2 * CM)]
    for y, z in ((0, 0), (0, 1 * CM), (-3 * CM, -2 * CM), (3 * CM, -2 * CM), (5 * CM, -2 * CM),
                 (-5 * CM, -2 * CM), (0, -8 * CM),
                 (0, -6.5 * CM)):
        assert not truth[_cell(ys, zs, y, z)], f"succeeded at y={y}, z={z}"


def test_rocker_on_succeeds_on_the_upper_half():
    """Pressing turns the rocker on on its upper half; the lower half and the plate fail."""
    ys = np.array([-4, -3, -2, -1, 0, 1, 2, 3, 4]) * CM
    zs = np.array([-4, -3, -2, -1, 0, 0.5, 1, 2, 3, 4]) * CM
    verified, truth = _run_probe("rocker", RockerOn(), ys, zs)
    _assert_compact(verified, truth)
    assert _successes_within(truth, ys, zs, (-3 * CM, 3 * CM), (0.5 * CM, 4.5 * CM))
    assert truth[_cell(ys, zs, 0, 2 * CM)] and truth[_cell(ys, zs, 1 * CM, 3 * CM)]
    assert not truth[_cell(ys, zs, 0, -2 * CM)]
    assert not truth[_cell(ys, zs, -4 * CM, 2 * CM)] and not truth[_cell(ys, zs, 4 * CM, 2 * CM)]


def test_drawer_pull_succeeds_only_around_the_handle():
    """Pulling opens the drawer only when the gripper closes around the handle bar."""
    ys = np.array([-14, -10, -6, -3, 0, 3, 6, 10, 14]) * CM
    zs = np.array([-6, -3, -1, 0, 1, 3, 6]) * CM
    verified, truth = _run_probe("drawer", DrawerOpen(), ys, zs)
    _assert_compact(verified, truth)
    assert _successes_within(truth, ys, zs, (-7 * CM, 7 * CM), (-1.5 * CM, 1.5 * CM))
    assert truth[_cell(ys, zs, 0, 0)] and truth[_cell(ys, zs, 3 * CM, 0)]
    for y, z in ((0, 3 * CM), (0, -3 * CM), (-10 * CM, 0), (10 * CM, 0)):
        assert not truth[_cell(ys, zs, y, z)], f"pulled open from y={y}, z={z}"


def test_drawer_push_succeeds_over_the_front_not_the_frame():
    """Pushing closes an open drawer anywhere on its front; on the cabinet frame it fails."""
    ys = np.array([-30, -20, -10, 0, 10, 20, 30]) * CM
    zs = np.array([-16, -8, -4, 0, 4, 8, 16]) * CM
    verified, truth = _run_probe("drawer", DrawerClose(), ys, zs)
    _assert_compact(verified, truth)
    front = (np.abs(ys)[None, :] <= 0.2) & (np.abs(zs)[:, None] <= 0.08)
    assert truth[front].all()
    frame = (np.abs(ys)[None, :] >= 0.3) | (np.abs(zs)[:, None] >= 0.16)
    assert not truth[frame].any()


def test_rocker_middle_is_unreliable_with_execution_noise():
    """With a few mm of execution noise, somewhere in the rocker's middle band the press works
    only sometimes, while the upper half works and the lower half fails reliably."""
    world = BenchWorld("rocker", seed=3)            # default execution noise
    skill, trials = RockerOn(), 12
    heights = (-2.5 * CM, -1.0 * CM, -0.5 * CM, 0.0, 2.5 * CM)
    rates = {}
    try:
        for z in heights:
            wins = 0
            for _ in range(trials):
                world.reset(on=False)
                run_skill(world.robot, skill, world.device_point(0.0, z))
                wins += world.ground_truth()["on"]
            rates[z] = wins / trials
    finally:
        world.close()
    print("\nrocker.on success rate by height (cm):",
          {round(z * 100, 1): r for z, r in rates.items()})
    assert rates[2.5 * CM] >= 0.9
    assert rates[-2.5 * CM] <= 0.1
    middle = [rates[z] for z in heights[1:4]]
    assert any(0.15 <= r <= 0.85 for r in middle), "no unreliable height in the middle band"
    assert rates[-2.5 * CM] <= min(middle) and max(middle) <= rates[2.5 * CM]
