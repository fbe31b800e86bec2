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


def _front_in_base(session, opening: float) -> np.ndarray:
    """Where the open drawer's front is, in the base frame of the robot at its parking pose
    (from the home file's hint and the zone's outward normal: test geometry, not perception)."""
    from executive.looking import map_to_base
    stop, spec = session.home.tour_stop(DEVICE), session.home.devices[DEVICE]
    front = np.asarray(stop.hint, float) + opening * np.asarray(spec.safe_zone.outward, float)
    return map_to_base(front, stop.parking_pose)


def test_candidates_are_drawn_only_inside_the_safe_zone_when_asked(session):
    """A wide search prior reaches past the device's safe zone; with ``in_zone`` (the tour and
    practice, under the settings' ``candidates_in_zone``) every candidate lies inside the zone
    as the pose belief places it (the skill would refuse the others), without it some do not."""
    _register(session)
    stop, zone = session.home.tour_stop(DEVICE), session.home.devices[DEVICE].safe_zone
    session.world.place_robot(stop.parking_pose)
    inside = {}
    for setting in (True, False):
        handles = dict(session.handles(), rng=np.random.default_rng(2))
        capture = finish(look(handles, LookRequest(DEVICE, "drawer.open", 300, sigma=0.3,
                                                   fit_basis=True, in_zone=setting)))
        inside[setting] = zone.in_base(session.robot.estimated_pose()).inside(capture.points)
    assert inside[True].all() and len(inside[True]) >= 100
    assert not inside[False].all()


def test_the_tour_samples_the_device_near_the_handed_over_point_when_the_located_one_is_unsafe(
        session, monkeypatch):
    """An open drawer located on the dresser's top (its landmark cut on the cabinet above, as a
    seed of S6 had it): the region there lies outside the safe zone, so the tour looks for the
    device around ``device_near`` — where the drawer.open pull left the front — and its
    candidates lie on the open front; without a handed-over point they stay up there."""
    import executive.looking as looking
    _register(session)
    stop = session.home.tour_stop(DEVICE)
    session.world.set_device_state(DEVICE, open=0.2)
    session.world.place_robot(stop.parking_pose)
    front = _front_in_base(session, 0.2)
    real_locate = looking._locate

    def on_the_top(*args):
        located, score, shift = real_locate(*args)
        return looking.map_to_base(np.asarray(stop.hint) + [0, 0, 0.27], stop.parking_pose), \
            score, shift
    monkeypatch.setattr(looking, "_locate", on_the_top)
    depth = {}
    for near in (front, None):
        handles = dict(session.handles(), rng=np.random.default_rng(1))
        capture = finish(look(handles, LookRequest(DEVICE, "drawer.close", 60, fit_basis=True,
                                                   on_device=True, device_near=near)))
        depth[near is None] = np.abs((capture.points - front)[:, 0])
    assert np.all(depth[False] < 0.06)          # the hint lies 3 cm inside the front
    assert np.median(depth[True]) > 0.1


def test_the_safe_zone_follows_the_device_by_the_average_of_every_sighting(session):
    """With ``zone_follows_device`` each capture says how far the located device lies from
    where all captures of the skill placed it on average: after sightings from the true pose
    and from 3 cm either side of it (the robot always believes it is at the true pose), a
    capture from 3 cm to one side moves the zone by three quarters of that (the average
    includes it) — towards where the device really is; without the setting nothing moves."""
    import dataclasses
    _register(session)
    world, stop = session.world, session.home.tour_stop(DEVICE)
    world.set_device_state(DEVICE, open=0.0)
    pose = stop.parking_pose
    side = np.array([-np.sin(pose.theta), np.cos(pose.theta)])

    def look_from(sideways: float, follow: bool = True):
        world.place_robot(Pose2D(pose.x + side[0] * sideways, pose.y + side[1] * sideways,
                                 pose.theta))
        session.robot._reset_belief(pose)
        handles = dict(session.handles(), rng=np.random.default_rng(1))
        handles["settings"] = dataclasses.replace(handles["settings"],
                                                  zone_follows_device=follow, repark_shift=0.0)
        return finish(look(handles, LookRequest(DEVICE, "drawer.open", 40,
                                                fit_basis=not follow)))

    assert look_from(0.0, follow=False).zone_offset is None
    offsets = [look_from(s).zone_offset for s in (0.0, 0.03, -0.03, 0.03)]
    assert np.linalg.norm(offsets[0]) < 1e-9          # the first sighting is the average
    # the robot stands 3 cm to the side of where it believes: the device seems 3 cm the other way
    expected = -0.75 * 0.03 * np.append(side, 0.0)
    assert np.linalg.norm(offsets[-1] - expected) < 0.006, (offsets[-1], expected)
    zone = session.home.devices[DEVICE].safe_zone
    moved = zone.moved(offsets[-1])
    assert np.allclose(np.asarray(moved.center) - zone.center, offsets[-1])


def test_a_stop_error_is_judged_only_once_the_skill_has_a_few_sightings(session):
    """With ``repark_shift`` (and the zone not following) each capture estimates the stop's
    error as where it located the device minus the average of every sighting, once that
    average holds ``MIN_SIGHTINGS`` captures; before that, and without the setting, there is
    no estimate. The zone stays where the belief puts it."""
    import dataclasses
    from executive.looking import MIN_SIGHTINGS
    _register(session)
    world, stop = session.world, session.home.tour_stop(DEVICE)
    world.set_device_state(DEVICE, open=0.0)
    pose = stop.parking_pose
    side = np.array([-np.sin(pose.theta), np.cos(pose.theta)])

    def look_from(sideways: float, limit: float = 0.04, first: bool = False):
        world.place_robot(Pose2D(pose.x + side[0] * sideways, pose.y + side[1] * sideways,
                                 pose.theta))
        session.robot._reset_belief(pose)
        handles = dict(session.handles(), rng=np.random.default_rng(1))
        handles["settings"] = dataclasses.replace(handles["settings"], repark_shift=limit)
        return finish(look(handles, LookRequest(DEVICE, "drawer.open", 40, fit_basis=first)))

    assert look_from(0.0, limit=0.0, first=True).stop_error is None
    sideways = (0.0, 0.03, -0.03, 0.0, 0.06)
    assert MIN_SIGHTINGS == len(sideways)
    captures = [look_from(s) for s in sideways]
    assert all(c.stop_error is None and c.zone_offset is None for c in captures[:-1])
    # the last stop is 6 cm to the side; the average of the five sightings 1.2 cm
    expected = -(0.06 - np.mean(sideways)) * np.append(side, 0.0)
    assert np.linalg.norm(captures[-1].stop_error - expected) < 0.006, \
        (captures[-1].stop_error, expected)
    assert captures[-1].zone_offset is None


def test_the_tour_samples_near_the_handed_over_point_when_nothing_is_found_where_located(
        tmp_path, monkeypatch):
    """canal_flat's oak drawer, open 22 cm, its close's landmark located on the cabinet's rail
    above the drawer (as a seed of S15 had it): inside the safe zone, and no device region is
    found on the flat rail. With ``handoff_reach`` the tour then looks around where the
    drawer.open pull left the front, and its candidates lie on the open front; without it (0,
    the default) they stay on the cabinet, 22 cm behind."""
    import dataclasses
    import executive.looking as looking
    device = "oak_drawer"
    session = open_session("canal_flat", tmp_path / "s.sqlite", seed=0, image_size=(160, 120),
                           persist_world=False)
    try:
        stop, spec = session.home.tour_stop(device), session.home.devices[device]
        pose = stop.parking_pose
        session.store.add_device(DeviceRecord(
            name=device, home=session.home.name, kind="drawer", skills=tuple(stop.skills),
            parking_pose=(pose.x, pose.y, pose.theta), hint=np.asarray(stop.hint, float),
            practice_poses=()))
        session.world.set_device_state(device, open=0.22)
        session.world.place_robot(pose)
        outward = np.asarray(spec.safe_zone.outward, float)
        front = looking.map_to_base(np.asarray(stop.hint) + 0.22 * outward, pose)
        rail = np.asarray(spec.position) + [0, 0, 0.09]        # the cabinet above the front
        assert spec.safe_zone.contains_map(rail)
        real_locate = looking._locate

        def on_the_rail(*args):
            located, score, shift = real_locate(*args)
            return looking.map_to_base(rail, pose), score, shift
        monkeypatch.setattr(looking, "_locate", on_the_rail)
        depth = {}
        for reach in (0.05, 0.0):
            handles = dict(session.handles(), rng=np.random.default_rng(1))
            handles["settings"] = dataclasses.replace(handles["settings"], handoff_reach=reach)
            capture = finish(look(handles, LookRequest(device, "drawer.close", 60,
                                                       fit_basis=True, on_device=True,
                                                       device_near=front)))
            depth[reach] = np.abs((capture.points - front)[:, 0])     # the base faces it
        assert np.all(depth[0.05] < 0.06), np.percentile(depth[0.05], [50, 100])
        assert np.median(depth[0.0]) > 0.15, np.percentile(depth[0.0], [0, 50])
    finally:
        session.close()


def test_a_narrowed_runtime_prior_that_misses_the_front_widens_before_leaving_it(
        session, monkeypatch):
    """Execution narrows the search prior (``runtime_sigma_scale``) around where the skill
    succeeded before. An open drawer's front 4 cm deeper than that centre has no point within
    the narrowed prior's 3 σ; the capture then tries the skill's full prior around the same
    centre — candidates on the front — before the located reference. With the σ given instead
    (no widening) nothing here is in view."""
    import executive.looking as looking
    from perception.errors import PerceptionError
    _register(session)
    stop = session.home.tour_stop(DEVICE)
    session.world.set_device_state(DEVICE, open=0.2)
    session.world.place_robot(stop.parking_pose)
    first = _look(session)                     # cuts the landmark, locates the reference
    front = np.median(first.points, axis=0)    # its candidates lie on the open front
    in_air = front + [-0.04, 0.0, 0.0] - first.located
    monkeypatch.setattr(looking, "_success_offset", lambda *args: in_air)

    def runtime_look(**kw):
        handles = dict(session.handles(), rng=np.random.default_rng(1))
        return finish(look(handles, LookRequest(DEVICE, "drawer.close", 60, sigma_scale=0.5,
                                                **kw)))
    depth = np.abs(runtime_look().points - front)[:, 0]
    assert np.median(depth) < 0.03, np.percentile(depth, [50, 90])
    with pytest.raises(PerceptionError, match="out of view"):
        runtime_look(sigma=0.01)               # the narrowed prior's depth σ, given


def test_a_capture_that_fails_stores_neither_a_landmark_nor_a_sighting(session, monkeypatch):
    """A capture that turns out to show too few candidates raises, and the store keeps what it
    had: a skill's first such capture leaves no landmark and no sighting; after a good
    capture (one sighting), a failing one leaves that one sighting alone."""
    import perception.candidates as candidates
    from executive.looking import SIGHTINGS
    from perception.errors import PerceptionError
    _register(session)
    session.world.set_device_state(DEVICE, open=0.0)
    session.world.place_robot(session.home.tour_stop(DEVICE).parking_pose)
    store, skill = session.store, "drawer.close"
    sample = candidates.sample_candidates
    monkeypatch.setattr(candidates, "sample_candidates", lambda *a, **k: sample(*a, **k)[:1])
    with pytest.raises(PerceptionError, match="only 1 candidate point"):
        _look(session)
    assert not store.skill_arrays(DEVICE, skill, LANDMARK)
    assert not store.skill_arrays(DEVICE, skill, SIGHTINGS)
    monkeypatch.setattr(candidates, "sample_candidates", sample)
    _look(session)
    assert int(store.skill_arrays(DEVICE, skill, SIGHTINGS)["count"]) == 1
    monkeypatch.setattr(candidates, "sample_candidates", lambda *a, **k: sample(*a, **k)[:1])
    with pytest.raises(PerceptionError, match="only 1 candidate point"):
        _look(session)
    assert int(store.skill_arrays(DEVICE, skill, SIGHTINGS)["count"]) == 1


def test_a_handed_over_point_far_from_where_the_skill_succeeds_is_not_the_centre():
    """``handoff_sigmas``: the complement's capture centres on the point the skill handed
    over, unless the complement has succeeded before and that point lies more than so many σ
    of its search prior from where its successes lie (located reference + their offset); off
    (0, the paper) and before the first success it is always the handed-over point; the
    depth (base x) stays the handed-over one. Where the successes lie does not depend on
    whether the search prior centres on them (``centre_on_successes``)."""
    import dataclasses
    from types import SimpleNamespace
    from executive.looking import _handed_over
    from executive.settings import Settings
    located, offset = np.array([0.6, 0.0, 0.5]), np.array([0.0, -0.04, 0.02])
    usual = located + offset

    def handles(sigmas, successes=3, centre=True):
        return {"settings": dataclasses.replace(Settings(), handoff_sigmas=sigmas,
                                                centre_on_successes=centre),
                "store": SimpleNamespace(counts=lambda d, s: (4, successes)),
                "models": SimpleNamespace(success_offset=lambda d, s: offset),
                "registry": SimpleNamespace(get=lambda s: SimpleNamespace(
                    search_sigma=(0.02, 0.06, 0.03)))}
    near = usual + [0.06, 0.05, 0.02]           # 1.1 σ across the face: the point stands
    far = usual + [0.03, 0.06, 0.08]            # 2.8 σ across it (8 cm above the handle)
    assert np.allclose(_handed_over(handles(2.0), "d", "s", near, located), near)
    for centre in (True, False):                # across the face, at its depth
        assert np.allclose(_handed_over(handles(2.0, centre=centre), "d", "s", far, located),
                           [far[0], usual[1], usual[2]])
    assert np.allclose(_handed_over(handles(0.0), "d", "s", far, located), far)
    assert np.allclose(_handed_over(handles(2.0, successes=0), "d", "s", far, located), far)
