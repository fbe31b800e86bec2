"""Safety along the whole motion in the simulated home: a few fuzz targets (the fast version of
benchmarks/bench_safety.py), measured from the simulator's ground truth."""
import re

import numpy as np
import pytest

from benchmarks.bench_safety import fuzz, run_one
from skills.registry import SkillRegistry
from worlds.sim import SimWorld

LIMIT = 0.005     # metres outside the zone that no run may exceed


@pytest.fixture(scope="module")
def world():
    with SimWorld("aware_home", seed=0, image_size=(80, 60)) as w:
        yield w


def test_a_slide_up_from_the_zones_top_face_stops_at_its_edge(world):
    """light_switch.up at a target on the top face of the orange switch's zone: without the
    guard the slide carries the tool centimetres out of the zone; with it the tool stays within
    5 mm and the run is a failure that says where the guard stopped it."""
    stop = world.home.tour_stop("orange_switch")
    zone = world.home.devices["orange_switch"].safe_zone
    top = np.asarray(zone.center) + [0.0, 0.0, zone.half_extents[2]]      # at the plate front
    skill = SkillRegistry.discover().create("light_switch.up")
    worst = {}
    for guard in (False, True):
        world.place_robot(stop.parking_pose)
        world.set_device_state("orange_switch", on=False)
        outcome, ticks, worst[guard] = run_one(world, skill, zone, top, guard=guard)
        assert ticks > 0 and not outcome.success
    assert worst[False] > 0.015                        # the measurement sees the old leak
    assert worst[True] <= LIMIT
    # the tool is on the face already (execution noise decides by a millimetre): cut or refused
    assert re.match(r"safe zone: (stopped at the safe zone's edge|refused): the move to \[",
                    outcome.reason), outcome.reason


def test_fuzzed_targets_never_leave_the_zone_and_bad_ones_are_refused():
    """Border, outside and non-finite targets for a switch and a drawer: no run goes more than
    5 mm out; outside and non-finite targets are refused without a tick."""
    runs = fuzz(devices=["orange_switch", "white_ikea_drawer"], per_pair=4, seed=3,
                image_size=(80, 60), kinds=("border", "border", "outside", "nonfinite"))
    assert len(runs) == 16
    assert max(r.max_out for r in runs) <= LIMIT, max(runs, key=lambda r: r.max_out)
    for r in runs:
        if r.kind in ("outside", "nonfinite"):
            assert r.refused and r.ticks == 0 and r.reason.startswith("refused: target"), r


def test_the_fuzz_is_deterministic_for_a_seed():
    """Two fuzz runs with one seed give identical runs (targets, outcomes, excursions)."""
    kw = dict(devices=["rocker_switch"], per_pair=2, seed=5, image_size=(80, 60),
              kinds=("border",))
    assert fuzz("aware_home", **kw) == fuzz("aware_home", **kw)
