"""The executive's look at a device: where a skill's landmark is cut, and that it finds the
device again — an open drawer's front included, whose hint shows only the inside of its box."""
from __future__ import annotations

import numpy as np
import pytest

from executive.evaluation.worldops import finish
from executive.looking import LANDMARK, LookRequest, look
from executive.wiring import open_session
from learning.store import DeviceRecord
from skills.robot import Pose2D

DEVICE = "white_ikea_drawer"


@pytest.fixture
def session(tmp_path):
    s = open_session("aware_home", tmp_path / "s.sqlite", seed=0, image_size=(160, 120),
                     persist_world=False)
    yield s
    s.close()


def _register(session):
    stop = session.home.tour_stop(DEVICE)
    pose = stop.parking_pose
    session.store.add_device(DeviceRecord(
        name=DEVICE, home=session.home.name, kind="drawer", skills=tuple(stop.skills),
        parking_pose=(pose.x, pose.y, pose.theta), hint=np.asarray(stop.hint, float),
        practice_poses=()))


def _look(session):
    handles = dict(session.handles(), rng=np.random.default_rng(1))
    return finish(look(handles, LookRequest(DEVICE, "drawer.close", 60, fit_basis=True)))


def test_an_open_drawers_landmark_is_cut_around_its_front_and_found_after_the_base_moved(
        session):
    """The first look for drawer.close at an open drawer cuts the landmark around the device's
    region — the front, 20 cm in front of the hint, not the inside of the box the hint shows;
    after the base really moved 3 cm sideways (the belief did not), the located reference moves
    with the device, to within a centimetre."""
    _register(session)
    world, stop = session.world, session.home.tour_stop(DEVICE)
    world.set_device_state(DEVICE, open=0.2)
    world.place_robot(stop.parking_pose)
    first = _look(session)
    arrays = session.store.skill_arrays(DEVICE, "drawer.close", LANDMARK)
    assert arrays["offset"][0] < -0.12, "the landmark was cut at the hint, not the open front"
    pose = stop.parking_pose
    moved = Pose2D(pose.x - np.sin(pose.theta) * 0.03, pose.y + np.cos(pose.theta) * 0.03,
                   pose.theta)
    world.place_robot(moved)
    session.robot._reset_belief(pose)          # the robot still believes it stands at pose
    second = _look(session)
    moved_by = second.located - first.located
    assert second.located_score is not None
    assert np.linalg.norm(moved_by - np.array([0.0, -0.03, 0.0])) < 0.01, moved_by
