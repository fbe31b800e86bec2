"""The runs table is written: every operate — from the API or a YAML tree — leaves one record
with tree, device, skill, tries, outcome, reason and time, however it ends; and training
resumes where the store says it stopped."""
from types import SimpleNamespace

import numpy as np
import pytest

from executive import api
from executive.context import Context
from executive.nodes import ChoosePracticePose
from executive.runner import run_tree
from executive.subtrees import BuildEnv, operate, tour
from executive.testing import DEVICE, scripted_pair, stand_in_handles
from learning import DeviceRecord

ON, OFF = "scripted.on", "scripted.off"


def _first_run_returns(skill, first, calls: list):
    """``skill`` whose first run (counted in ``calls``, cleared after the tour) returns
    ``first(point)`` instead of its own outcome."""
    class FirstRunDiffers(skill):
        def run(self, robot, point):
            calls.append(point)
            outcome = yield from super().run(robot, point)
            return first(point) if len(calls) == 1 else outcome
    return FirstRunDiffers


def _moved_it(point):
    from skills.api import Outcome
    return Outcome(False, point, "scripted: moved it, then lost contact", moved=True)


def _toured(tmp_path, skills):
    """Stand-in handles with these two skills, the device toured; (handles, env)."""
    handles = stand_in_handles(tmp_path / "s.db", seed=2, skills=skills)
    try:
        env = BuildEnv(handles["home"], handles["registry"])
        run_tree(tour(env, DEVICE), context=Context(origin="tour"), **handles)
    except BaseException:
        handles["store"].close()
        raise
    return handles, env


def _toured_first_try_misses(tmp_path):
    """:func:`_toured` with a pair whose first execution after the tour misses; (handles, env,
    the executions since the tour)."""
    from skills.api import Outcome
    on, off = scripted_pair(lambda p: p[2] > 1.0)
    runs = []
    missed = _first_run_returns(on, lambda point: Outcome(False, None, "scripted: missed"), runs)
    handles, env = _toured(tmp_path, (missed, off))
    runs.clear()
    return handles, env, runs


def _hide_the_first_landmark(monkeypatch) -> list:
    """Make the first capture from now on not find the device's landmark; the list receives
    every capture's real match score."""
    import executive.looking as looking
    located, scores = looking._locate, []

    def first_look_unlocated(*args, **kwargs):
        reference, score, shift = located(*args, **kwargs)
        scores.append(score)
        return (reference, None, shift) if len(scores) == 1 else (reference, score, shift)

    monkeypatch.setattr(looking, "_locate", first_look_unlocated)
    return scores


def _operate_with(handles, env, **settings):
    """operate ON (3 tries) with these settings changed, asserting it succeeded; the run's
    context and tracer."""
    import dataclasses
    from executive.tracing import Tracer
    handles["settings"] = dataclasses.replace(handles["settings"], **settings)
    tracer, context = Tracer(), Context(origin="runtime")
    result = run_tree(operate(env, DEVICE, ON, tries=3, skip_if_done=False),
                      context=context, tracer=tracer, **handles)
    assert result.status.name == "SUCCESS" and not result.fault
    return context, tracer


def _succeeded(tracer, kind):
    """How many nodes whose name starts with ``kind`` succeeded in the traced run."""
    return sum(e["node"].rsplit("/", 1)[-1].startswith(kind) for e in tracer.events
               if e["status"] == "SUCCESS")


@pytest.fixture
def handles(tmp_path):
    h = stand_in_handles(tmp_path / "s.db", seed=2, skills=scripted_pair(lambda p: p[2] > 1.0))
    yield h
    h["store"].close()


def _session(handles):
    """What executive.api needs of a session, on the stand-in world."""
    return SimpleNamespace(home=handles["home"], registry=handles["registry"],
                           store=handles["store"], robot=handles["robot"],
                           settings=handles["settings"], handles=lambda: dict(handles))


def test_a_yaml_tree_writes_one_record_per_operate_naming_the_file(tmp_path, handles):
    """run_file: each operate of the file is one run record with the file as its tree; a
    skipped one (already done) says so with 0 tries."""
    env = BuildEnv(handles["home"], handles["registry"])
    run_tree(tour(env, DEVICE), context=Context(origin="tour"), **handles)
    tree = tmp_path / "evening.yaml"
    tree.write_text("tree:\n  sequence:\n    memory: true\n    children:\n"
                    f"      - operate: {{device: {DEVICE}, skill: {ON}, tries: 4}}\n"
                    f"      - operate: {{device: {DEVICE}, skill: {ON}, tries: 4}}\n")
    result, context = api.run_file(_session(handles), tree, tag="evening")
    first, second = handles["store"].runs(tag="evening")
    assert first.tree == second.tree == str(tree)
    assert (first.device, first.skill) == (DEVICE, ON)
    assert first.outcome in ("success", "failure") and first.tries >= 1
    assert first.tries == sum(1 for e in context.log if e["skill"] == ON)
    if first.outcome == "success":
        assert (second.outcome, second.tries) == ("already_done", 0)
    assert first.started > 1e9 and first.duration >= 0 and first.reason


def test_api_operate_records_its_run_and_reports_the_same_tries(handles):
    """executive.api.operate: the OperateResult and the run record agree on tries and success."""
    session = _session(handles)
    api.tour(session, DEVICE)
    result = api.operate(session, DEVICE, ON, tries=3, tag="trial-1")
    (record,) = handles["store"].runs(tag="trial-1")
    assert record.tree == "executive.api.operate"
    assert record.tries == result.tries >= 1
    assert record.outcome == ("success" if result.success else "failure")


def test_a_fault_is_recorded_as_a_fault_with_its_reason(handles):
    """Navigation failing stops the tree with a fault; the run record says fault and why."""
    env = BuildEnv(handles["home"], handles["registry"])
    run_tree(tour(env, DEVICE), context=Context(origin="tour"), **handles)
    handles["robot"].nav_fails = True
    result = run_tree(operate(env, DEVICE, ON, skip_if_done=False),
                      context=Context(tag="f"), **handles)
    assert result.fault
    (record,) = handles["store"].runs(tag="f")
    assert (record.outcome, record.tries) == ("fault", 0) and "no path to" in record.reason


def test_a_resumed_training_continues_after_the_last_visited_pose(handles):
    """ChoosePracticePose with a fresh context (a restarted `train`) starts after the pose the
    store logged last, skips converged ones, and logs its own choice."""
    store = handles["store"]
    store.add_device(DeviceRecord(DEVICE, "stand_in_home", "toggle", (ON, OFF), (0, 0, 0),
                                  np.zeros(3), tuple((-1.0, 0.5 * i, 0.0) for i in range(4))))
    store.add_visit(DEVICE, ON, 1)
    store.set_pose_converged(DEVICE, ON, 2)

    def choose():
        context = Context(origin="practice")
        result = run_tree(ChoosePracticePose(device=DEVICE), context=context, **handles)
        assert result.ok
        return context.practice_pose[DEVICE][0]

    assert [choose() for _ in range(3)] == [3, 0, 1]
    assert store.last_visit(DEVICE).pose_index == 1
    assert store.visit_counts(DEVICE) == {(ON, 1): 2, (ON, 3): 1, (ON, 0): 1}


def test_a_tour_whose_every_target_is_refused_says_so(handles):
    """A safe zone nowhere near the device (a wrong home file): every target is refused before
    any motion, no label is stored, and the tour's error says how many were refused and why."""
    from skills.errors import RobotError
    from skills.zone import SafeZone
    handles["home"].devices[DEVICE].safe_zone = SafeZone((5.0, 5.0, 1.0), (0.05, 0.05, 0.05))
    with pytest.raises(RobotError) as error:
        api.tour(_session(handles), DEVICE, max_attempts=3)
    message = str(error.value)
    assert "in 3 attempts" in message and "refused before any motion" in message
    assert "outside the device's safe zone" in message
    assert sum(handles["store"].counts(DEVICE, ON)) == 0


def test_a_tour_that_keeps_refusing_drives_to_the_parking_pose_again(handles):
    """Every TOUR_REPARK_STREAK targets refused in a row, the tour drives to the parking pose
    again and looks anew (the zone, placed by the pose belief, may miss the device from one
    stop only); nothing moves the arm meanwhile."""
    from executive.subtrees import TOUR_REPARK_STREAK
    from executive.tracing import Tracer
    from skills.zone import SafeZone
    handles["home"].devices[DEVICE].safe_zone = SafeZone((5.0, 5.0, 1.0), (0.05, 0.05, 0.05))
    env = BuildEnv(handles["home"], handles["registry"])
    tracer = Tracer()
    attempts = 2 * TOUR_REPARK_STREAK + 5
    result = run_tree(tour(env, DEVICE, max_attempts=attempts), context=Context(origin="tour"),
                      tracer=tracer, **handles)
    assert result.status.name == "FAILURE" and not result.fault
    finished = [e["node"].rsplit("/", 1)[-1] for e in tracer.events if e["status"] == "SUCCESS"]
    assert sum(n.startswith("nav_to_device") for n in finished) == 3
    assert sum(n.startswith("refused_in_a_row") for n in finished) == 2
    assert sum(handles["store"].counts(DEVICE, ON)) == 0


@pytest.mark.parametrize("unseen", [1, 3])
def test_a_tour_whose_first_capture_misses_the_device_drives_again(handles, monkeypatch,
                                                                    unseen):
    """A first capture that does not show the device (a stop too far off) stores no landmark
    cut from it, and the tour drives to the device again, up to TOUR_LOOKS stops; a device
    unseen from all of them stops the tour with the capture's reason."""
    import executive.looking as looking
    from executive.subtrees import TOUR_LOOKS
    from executive.tracing import Tracer
    from perception.errors import PerceptionError
    in_view, stored = looking._in_view, []

    def first_captures_unseen(*args, **kwargs):
        if len(stored) < unseen:
            stored.append(handles["store"].skill_arrays(DEVICE, ON, looking.LANDMARK))
            raise PerceptionError(f"device '{DEVICE}' is out of view (scripted)")
        return in_view(*args, **kwargs)

    monkeypatch.setattr(looking, "_in_view", first_captures_unseen)
    env = BuildEnv(handles["home"], handles["registry"])
    tracer = Tracer()
    result = run_tree(tour(env, DEVICE), context=Context(origin="tour"), tracer=tracer,
                      **handles)
    finished = [e["node"].rsplit("/", 1)[-1] for e in tracer.events if e["status"] == "SUCCESS"]
    assert stored and all(arrays == {} for arrays in stored)
    if unseen < TOUR_LOOKS:
        assert result.ok and sum(n.startswith("nav_to_device") for n in finished) == unseen + 1
        assert handles["store"].skill_arrays(DEVICE, ON, looking.LANDMARK)
    else:
        assert result.fault and "out of view (scripted)" in result.fault
        assert sum(n.startswith("nav_to_device") for n in finished) == TOUR_LOOKS
        assert sum(handles["store"].counts(DEVICE, ON)) == 0


@pytest.mark.parametrize("repark", [True, False])
def test_a_try_the_safety_limits_stopped_is_tried_again_from_a_new_stop(handles, repark):
    """operate: a try refused before any motion (here: a safe zone nowhere near the device)
    makes the robot drive to the device again and capture afresh before the next try —
    once per such try, within the same ``tries``; with ``repark_when_stopped`` off it retries
    from the first stop, as the paper does."""
    import dataclasses
    from executive.tracing import Tracer
    from skills.zone import SafeZone
    env = BuildEnv(handles["home"], handles["registry"])
    run_tree(tour(env, DEVICE), context=Context(origin="tour"), **handles)
    handles["home"].devices[DEVICE].safe_zone = SafeZone((5.0, 5.0, 1.0), (0.05, 0.05, 0.05))
    handles["settings"] = dataclasses.replace(handles["settings"], repark_when_stopped=repark)
    tracer = Tracer()
    result = run_tree(operate(env, DEVICE, ON, tries=3, skip_if_done=False),
                      context=Context(origin="runtime"), tracer=tracer, **handles)
    assert result.status.name == "FAILURE" and not result.fault
    finished = [e["node"].rsplit("/", 1)[-1] for e in tracer.events if e["status"] == "SUCCESS"]
    navigations = sum(n.startswith("nav_to_device") for n in finished)
    stopped = any(n.startswith("stopped_by_safety") for n in finished)
    assert (navigations, stopped) == ((4, True) if repark else (1, False))


@pytest.mark.parametrize("look", [True, False])
def test_a_try_that_moved_the_device_is_followed_by_its_complement_once(tmp_path, look):
    """operate: a try that failed but moved the device (``Outcome.moved``: a push that closed
    the drawer and was cut before it felt the end) is followed by the complement once, from a
    fresh capture; the complement succeeds, so the failure is marked wrong_state and the skill
    succeeds at its second try. With ``look_again_when_moved`` off the skill retries from the
    same capture and never runs the complement before its tries are spent."""
    on, off = scripted_pair(lambda p: p[2] > 1.0)
    calls = []
    handles, env = _toured(tmp_path, (_first_run_returns(on, _moved_it, calls), off))
    try:
        calls.clear()
        context, _ = _operate_with(handles, env, look_again_when_moved=look)
        skills_run = [e["skill"] for e in context.log]
        runtime = handles["store"].examples(DEVICE, ON, origin="runtime")
        if look:
            assert skills_run[:3] == [ON, OFF, ON] and skills_run.count(OFF) == 1
            assert runtime[0].status == "wrong_state" and runtime[-1].label
            assert all(e.status == "ok" for e in runtime[1:])
            assert runtime[1].frame_id != runtime[0].frame_id       # a fresh capture after it
        else:
            assert skills_run[:2] == [ON, ON] and OFF not in skills_run
            assert len({e.frame_id for e in runtime}) == 1
    finally:
        handles["store"].close()


@pytest.mark.parametrize("repark", [True, False])
def test_a_refused_complement_after_a_moved_try_is_tried_again_from_a_new_stop(tmp_path, repark):
    """operate: after a try that moved the device, the complement the safety limits refused
    (a zone the pose belief misplaced leaves the handle of the drawer the push shut outside
    it) is tried again from a new stop; it succeeds there, so the skill's failure is marked
    wrong_state and its second try succeeds. With ``repark_when_stopped`` off the refusal
    ends the check: the belief stays unchecked and the skill tries again from its fresh look."""
    from skills.api import Outcome
    on, off = scripted_pair(lambda p: p[2] > 1.0)
    runs = {"on": 0, "off": 0}

    class MovesOnce(on):
        def run(self, robot, point):
            runs["on"] += 1
            outcome = yield from super().run(robot, point)
            if runs["on"] == 1:
                return Outcome(False, point, "scripted: moved it, then lost contact", moved=True)
            return outcome

    class RefusedOnce(off):
        def run(self, robot, point):
            runs["off"] += 1
            outcome = yield from super().run(robot, point)
            if runs["off"] == 1:
                return Outcome(False, None, "scripted: outside the safe zone", refused=True)
            return outcome

    handles, env = _toured(tmp_path, (MovesOnce, RefusedOnce))
    try:
        runs.update(on=0, off=0)
        _, tracer = _operate_with(handles, env, repark_when_moved=False,
                                  repark_when_stopped=repark)
        navigations = _succeeded(tracer, "nav_to_device")
        runtime = handles["store"].examples(DEVICE, ON, origin="runtime")
        if repark:
            assert runs == {"on": 2, "off": 2} and navigations == 2
            assert runtime[0].status == "wrong_state" and runtime[-1].label
        else:
            assert runs["off"] == 1 and navigations == 1
            assert runtime[0].status == "ok" and not runtime[0].label
    finally:
        handles["store"].close()


@pytest.mark.parametrize("repark", [True, False])
def test_the_look_after_a_moved_try_is_taken_from_a_new_stop(tmp_path, repark):
    """operate: after a try that failed but moved the device, the robot drives to the device
    again before the complement's look (``repark_when_moved``); with the setting off it looks
    from where it stands. Either way the complement succeeds and the skill's second try too."""
    on, off = scripted_pair(lambda p: p[2] > 1.0)
    runs = []
    handles, env = _toured(tmp_path, (_first_run_returns(on, _moved_it, runs), off))
    try:
        runs.clear()
        context, tracer = _operate_with(handles, env, repark_when_moved=repark)
        order = [e["node"].rsplit("/", 1)[-1].split("(")[0] for e in tracer.events
                 if e["status"] == "SUCCESS" and e["node"].rsplit("/", 1)[-1].startswith(
                     ("nav_to_device", "new_stop_when_moved", "act("))]
        assert [e["skill"] for e in context.log][:3] == [ON, OFF, ON]
        if repark:
            assert order[:5] == ["nav_to_device", "act", "new_stop_when_moved",
                                 "nav_to_device", "act"]
        else:
            assert order[:3] == ["nav_to_device", "act", "act"]
            assert order.count("nav_to_device") == 1
    finally:
        handles["store"].close()


@pytest.mark.parametrize("repark", [True, False])
def test_a_failed_try_from_a_capture_that_did_not_locate_the_device_drives_again(
        tmp_path, monkeypatch, repark):
    """operate: a try that failed from a capture in which the device's landmark was not found
    (the candidates lay where the pose belief alone put the device) makes the robot drive to
    the device again and capture afresh before the next try; with ``repark_when_unlocated``
    off the next try comes from the same capture."""
    handles, env, runs = _toured_first_try_misses(tmp_path)
    try:
        scores = _hide_the_first_landmark(monkeypatch)
        _, tracer = _operate_with(handles, env, repark_when_unlocated=repark, repark_shift=0.0)
        assert scores[0] is not None      # the landmark was there: only this test hid it
        navigations = _succeeded(tracer, "nav_to_device")
        not_located = _succeeded(tracer, "not_located")
        frames = [e.frame_id for e in handles["store"].examples(DEVICE, ON, origin="runtime")]
        assert len(runs) == 2 and len(frames) == 2
        if repark:
            assert (navigations, not_located) == (2, 1) and frames[0] != frames[1]
        else:
            assert (navigations, not_located) == (1, 0) and frames[0] == frames[1]
    finally:
        handles["store"].close()


@pytest.mark.parametrize("far_looks, limit, drives", [(1, 0.04, 2), (9, 0.04, 4), (9, 0.0, 1)])
def test_a_stop_far_from_the_belief_is_driven_again_before_the_try(
        tmp_path, monkeypatch, far_looks, limit, drives):
    """operate with ``repark_shift``: while the capture locates the device farther than that
    from where the skill's captures placed it on average, the robot drives to the device again
    and captures afresh before it tries — at most three times more, then it tries from the
    last stop; no try is spent on it. Off (0), the first stop is used whatever it shows."""
    import executive.looking as looking
    on, off = scripted_pair(lambda p: p[2] > 1.0)
    handles, env = _toured(tmp_path, (on, off))
    try:
        estimated, looks = looking._stop_error, []

        def first_looks_far_off(*args, **kwargs):
            error = estimated(*args, **kwargs)
            looks.append(error)
            if error is not None and len(looks) <= far_looks:
                return np.array([0.05, 0.02, 0.0]), looking.MIN_SIGHTINGS
            return error

        monkeypatch.setattr(looking, "_stop_error", first_looks_far_off)
        context, tracer = _operate_with(handles, env, repark_shift=limit)
        assert (limit == 0) == all(error is None for error in looks)
        assert _succeeded(tracer, "nav_to_device") == drives and len(looks) == drives
        frames = {e.frame_id for e in handles["store"].examples(DEVICE, ON, origin="runtime")}
        assert frames == {context.state(DEVICE, ON).capture.frame.frame_id}   # no try before
    finally:
        handles["store"].close()


@pytest.mark.parametrize("choice", ["first", "agreed"])
def test_a_retry_after_a_miss_chooses_as_retry_choice_says(tmp_path, choice):
    """operate: the first try chooses the deepest point as always; the retry after its miss,
    with ``retry_choice="agreed"``, keeps to where the examples agree (and says so); with
    ``"first"`` it chooses as the first try did."""
    handles, env, runs = _toured_first_try_misses(tmp_path)
    try:
        _, tracer = _operate_with(handles, env, retry_choice=choice, retry_rate_tolerance=0.0)
        reasons = [e["message"] for e in tracer.events if e["status"] == "SUCCESS"
                   and e["node"].rsplit("/", 1)[-1].startswith("select_point")]
        assert len(runs) == 2 and len(reasons) == 2
        assert "after a miss" not in reasons[0]
        assert ("after a miss, where the examples agree" in reasons[1]) == (choice == "agreed")
    finally:
        handles["store"].close()


@pytest.mark.parametrize("limit, drives", [(0.04, 2), (0.0, 1)])
def test_a_stop_whose_capture_did_not_locate_the_device_is_driven_again_before_the_try(
        tmp_path, monkeypatch, limit, drives):
    """operate with ``repark_shift``: a first capture that did not find the device's landmark
    (its candidates lie where the pose belief alone puts the device) is taken again from a new
    stop before any try; off (0), the tries come from it (``repark_when_unlocated`` off, which
    would drive again only after a failed try)."""
    on, off = scripted_pair(lambda p: p[2] > 1.0)
    handles, env = _toured(tmp_path, (on, off))
    try:
        looks = _hide_the_first_landmark(monkeypatch)
        context, tracer = _operate_with(handles, env, repark_shift=limit,
                                        repark_when_unlocated=False)
        assert _succeeded(tracer, "nav_to_device") == drives and len(looks) == drives
        frames = {e.frame_id for e in handles["store"].examples(DEVICE, ON, origin="runtime")}
        assert frames == {context.state(DEVICE, ON).capture.frame.frame_id}
    finally:
        handles["store"].close()
