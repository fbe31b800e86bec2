"""The example rocker-tap plugin runs in the simulated HRL lab and its verify matches the truth."""
from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np
import pytest

pytest.importorskip("pybullet")
from worlds import SimWorld, load_home  # noqa: E402  (after the skip)

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "homeskills-rockertap"


class Trial(NamedTuple):
    skill: str
    verified: bool
    truth: bool
    refused: bool
    reason: str


def drive(gen, limit=5000):
    """Advance a generator to its end and return its value."""
    for _ in range(limit):
        try:
            next(gen)
        except StopIteration as done:
            return done.value
    raise AssertionError(f"still running after {limit} ticks")


@pytest.fixture
def lab(monkeypatch):
    monkeypatch.syspath_prepend(str(EXAMPLE))
    home = load_home("hrl_lab")
    world = SimWorld(home, seed=0, image_size=(160, 120))
    stop = home.tour[0]
    world.place_robot(stop.parking_pose)
    yield world, stop, home.devices[stop.device]
    world.close()


def test_rocker_tap_verify_agrees_with_ground_truth(lab):
    """Taps at a good point, at its handed-on point and at random points: verify == truth."""
    from homeskills_rockertap import RockerTapOff, RockerTapOn
    world, stop, spec = lab
    to_base = np.linalg.inv(world.true_pose().matrix())

    def base_point(on_device):            # a point on the device face → robot base frame
        return (to_base @ spec.T_map_device @ np.append(on_device, 1.0))[:3]

    drive(world.robot.look_at((to_base @ np.append(stop.hint, 1.0))[:3]))
    world.set_device_state(stop.device, on=False)
    rng = np.random.default_rng(7)
    plan = [(RockerTapOn, base_point([0.0, 0.0, 0.02])), (RockerTapOff, None)]
    plan += [(RockerTapOn if i % 2 else RockerTapOff,
              base_point([0.0, *rng.normal(0.0, 0.025, 2)])) for i in range(6)]
    rows, handed = [], None
    for cls, point in plan:
        point = handed if point is None else point
        was_on = world.ground_truth(stop.device)["on"]
        outcome = drive(cls().execute(world.robot, point, safe_zone=spec.safe_zone))
        now_on = world.ground_truth(stop.device)["on"]
        truth = (now_on and not was_on) if cls is RockerTapOn else (was_on and not now_on)
        rows.append(Trial(cls.name, outcome.success, truth, outcome.refused, outcome.reason))
        handed = outcome.next_point
    print("\nskill           verify  truth  reason")
    for t in rows:
        print(f"{t.skill:15s} {t.verified!s:7s} {t.truth!s:6s} {t.reason}")
    assert not any(t.refused for t in rows), "a point on the device was refused"
    assert rows[0].verified and rows[1].verified, "the tap at the upper half, then at its " \
                                                  "next_point, failed"
    assert all(t.verified == t.truth for t in rows)
    assert any(not t.verified for t in rows), "no failure among the random points: weak test"
