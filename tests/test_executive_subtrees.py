"""The paper's subtrees, tick by tick, on the stand-in robot and scripted skills."""
import re

import numpy as np
import pytest
from py_trees.common import Status

from executive.context import Context
from executive.runner import run_tree
from executive.subtrees import BuildEnv, operate, tour, training
from executive.testing import DEVICE, scripted_pair, stand_in_handles
from executive.tracing import Tracer
from skills.registry import SkillRegistry

ON, OFF = "scripted.on", "scripted.off"


@pytest.fixture
def session(tmp_path):
    pair = scripted_pair(lambda p: p[2] > 1.0)
    s = stand_in_handles(tmp_path / "s.db", seed=1, skills=pair)
    s["log"] = pair[0].log
    yield s
    s["store"].close()


def run(session, root, origin="runtime", **kw):
    tracer = Tracer()
    handles = {k: v for k, v in session.items() if k != "log"}
    context = Context(origin=origin, **kw)
    return run_tree(root, context=context, tracer=tracer, **handles), context, tracer


def leaf_order(tracer):
    """The leaves in the order they finished (SUCCESS/FAILURE), by kind."""
    return [e["node"].rsplit("/", 1)[-1].split("(")[0] for e in tracer.events
            if e["status"] in ("SUCCESS", "FAILURE") and "(" in e["node"].rsplit("/", 1)[-1]]


def test_tour_runs_the_pair_until_it_has_the_labels_to_start_learning(session):
    """The tour stores the device, fits the basis, gets a success and a failure of the first
    skill and a success of its complement."""
    env = BuildEnv(session["home"], session["registry"])
    result, _, tracer = run(session, tour(env, DEVICE), origin="tour")
    assert result.ok
    order = leaf_order(tracer)
    assert order[:3] == ["register_device", "nav_to_device", "perceive"]
    assert order[3:10] == ["within_labels", "refused_in_a_row", "applicable", "select_point",
                           "act", "record", "verify"]
    neg, pos = session["store"].counts(DEVICE, ON)
    assert neg >= 1 and pos >= 1
    assert session["store"].counts(DEVICE, OFF)[1] >= 1
    assert {e.origin for e in session["store"].examples(DEVICE, ON)} == {"tour"}


def test_tour_fails_clearly_when_a_success_never_comes(session):
    """A skill that never succeeds exhausts the attempts: FAILURE, not a hang."""
    session["registry"] = SkillRegistry.from_classes(scripted_pair(lambda p: False))
    env = BuildEnv(session["home"], session["registry"])
    result, _, _ = run(session, tour(env, DEVICE, max_attempts=4), origin="tour")
    assert result.status == Status.FAILURE and not result.fault
    assert session["store"].counts(DEVICE, ON) == (4, 0)


def test_a_tour_whose_complement_keeps_failing_parks_again_and_stops_at_its_label_cap(
        session):
    """The complement fails everywhere: after every TOUR_REPARK_STREAK failures in a row the
    robot drives to the parking pose again, and at ``max_labels`` labels the tour stops with a
    fault that names them — bounded, however many attempts and tries it was allowed."""
    from executive.subtrees import TOUR_REPARK_STREAK
    from skills.api import Outcome
    on, off = scripted_pair(lambda p: p[2] > 1.0)

    class NeverOff(off):
        def run(self, robot, point):
            yield
            return Outcome(False, None, "scripted: never")

    session["registry"] = SkillRegistry.from_classes((on, NeverOff))
    env = BuildEnv(session["home"], session["registry"])
    cap = 3 * TOUR_REPARK_STREAK + 10
    result, _, tracer = run(session, tour(env, DEVICE, max_labels=cap), origin="tour")
    store = session["store"]
    tried = {s: sum(store.label_balance(DEVICE, s).values()) for s in (ON, OFF)}
    total = sum(tried.values())
    # checked between tries: a belief check's one try may come after the cap was reached
    assert cap <= total <= cap + 2
    assert result.fault and f"gave up after {total} labels" in result.fault
    assert store.label_balance(DEVICE, OFF)["positive"] == 0
    drives = [e for e in tracer.events if e["status"] == "SUCCESS"
              and e["node"].rsplit("/", 1)[-1].startswith("nav_to_device")]
    streaks = [e["message"] for e in tracer.events if e["status"] == "SUCCESS"
               and e["node"].rsplit("/", 1)[-1].startswith("failing_in_a_row")]
    assert streaks == [f"{k * TOUR_REPARK_STREAK} failures of '{OFF}' in a row"
                       for k in range(1, len(streaks) + 1)] and len(streaks) >= 2
    assert len(drives) == 1 + len(streaks)


def _shutting_pair(off_fails: int = 1):
    """on/off skills of a device with a state: each succeeds when the device is in the other
    state ('on' only above z = 0.97 m: the tour needs a failure of it), except that the first
    'off' fails and shuts the device all the same (a push the cabinet stopped half-way leaves
    the drawer shut) — or, with ``off_fails`` > 1, the first that many fail and leave it on.
    ``log`` lists (skill, succeeded)."""
    from skills.api import Outcome, Skill
    device = {"on": False}

    class _Stateful(Skill):
        search_sigma = (0.02, 0.1, 0.1)
        max_ticks = 100
        log: list = []

        def run(self, robot, point):
            yield
            wants_on = self.name.endswith(".on")
            offs = sum(name == OFF for name, _ in self.log)
            ok = device["on"] != wants_on and (not wants_on or point[2] > 0.97) \
                and (wants_on or offs >= off_fails)
            if ok:
                device["on"] = wants_on
            elif not wants_on and off_fails == 1:
                device["on"] = False
            type(self).log.append((self.name, ok))
            return Outcome(ok, point, "changed" if ok else "did not change")

        def verify(self, before, after):
            return True

    on = type("StatefulOn", (_Stateful,), {"name": ON, "complement": OFF, "log": []})
    off = type("StatefulOff", (_Stateful,), {"name": OFF, "complement": ON, "log": on.log})
    return on, off


def test_the_tour_tries_its_first_skill_again_when_the_complement_keeps_failing(session):
    """The complement's first try fails and shuts the device; every later try must fail until
    the first skill runs again. After TOUR_BELIEF_STREAK failures in a row the tour tries the
    first skill once: it succeeds, those failures are marked wrong_state (never trained on),
    and the complement's next try succeeds — instead of up to 100 tries that cannot."""
    from executive.subtrees import TOUR_BELIEF_STREAK
    pair = _shutting_pair()
    session["registry"] = SkillRegistry.from_classes(pair)
    env = BuildEnv(session["home"], session["registry"])
    result, _, _ = run(session, tour(env, DEVICE), origin="tour")
    assert result.ok, result
    log = pair[0].log
    first = next(i for i, (name, ok) in enumerate(log) if name == ON and ok)
    k = TOUR_BELIEF_STREAK
    assert log[first + 1:first + 1 + k] == [(OFF, False)] * k, log
    assert log[first + 1 + k:first + 3 + k] == [(ON, True), (OFF, True)], log
    store = session["store"]
    assert len(store.examples(DEVICE, OFF, status="wrong_state")) >= k - 1


def test_when_the_complement_ran_out_of_tries_the_tour_goes_on_with_it(session):
    """A swap that runs out of tries leaves the device where the first skill put it. The next
    attempt goes on with the complement instead of the first skill, which cannot succeed
    there (a drawer already open): the tour ends within a few attempts."""
    pair = _shutting_pair(off_fails=4)
    session["registry"] = SkillRegistry.from_classes(pair)
    env = BuildEnv(session["home"], session["registry"])
    result, _, _ = run(session, tour(env, DEVICE, max_attempts=6, swap_tries=3), origin="tour")
    assert result.ok, pair[0].log
    log = pair[0].log
    first = next(i for i, (name, ok) in enumerate(log) if name == ON and ok)
    assert log[first + 1:first + 6] == [(OFF, False)] * 4 + [(OFF, True)], log


def test_retry_after_failure_records_and_reselects_from_the_same_capture(session):
    """operate: the first try fails and is recorded as a negative, the second try acts at a new
    point of the same capture and succeeds, and that ends the retry."""
    env = BuildEnv(session["home"], session["registry"])
    run(session, tour(env, DEVICE), origin="tour")
    calls = []

    def second_call_works(point):
        calls.append(point)
        return len(calls) >= 2
    session["registry"] = SkillRegistry.from_classes(scripted_pair(second_call_works))
    result, context, tracer = run(session, operate(env, DEVICE, ON, tries=6, skip_if_done=False),
                                  tag="t1")
    assert result.ok
    runtime = session["store"].examples(DEVICE, ON, origin="runtime")
    assert context.state(DEVICE, ON).tries == 2 and [e.label for e in runtime] == [False, True]
    assert all(e.tag == "t1" for e in runtime)
    assert len({e.frame_id for e in runtime}) == 1                 # one capture for both tries
    assert not np.allclose(runtime[0].point, runtime[1].point)     # a new point the second time
    assert [k for k in leaf_order(tracer) if k.isidentifier()] == [
                                  "nav_to_device", "perceive",
                                  "far_from_belief",        # repark_shift is off
                                  "select_point", "act", "record", "verify",
                                  "check_arm",              # the stand-in robot has no calibration: none
                                  "moved_the_device",       # an ordinary miss: no check
                                  "stopped_by_safety",      # nor a new stop
                                  "not_located",            # the capture found the device
                                  "select_point", "act", "record", "verify"]
    assert session["store"].discard("t1") == 2


def test_complementary_swap_runs_the_complement_after_a_success(session):
    """In practice, every success of B is followed by a swap: a capture around B's handed-over
    next_point, then B* until its first success; a failure of B is followed by no swap."""
    env = BuildEnv(session["home"], session["registry"])
    run(session, tour(env, DEVICE), origin="tour")
    session["log"].clear()
    result, context, tracer = run(session, training(env, DEVICE, max_visits=2), origin="practice")
    assert not result.fault
    finished = [e for e in tracer.events if e["status"] in ("SUCCESS", "FAILURE")]
    label_verdicts = [e for e in finished if e["node"].endswith("verify(test_switch, scripted.on)")
                      and "/label scripted.on/" in e["node"] and "/swap to " not in e["node"]]
    swap_captures = [e for e in finished if e["node"].endswith(
        "swap to scripted.off/perceive(test_switch, scripted.off)")]
    successes = [e for e in label_verdicts if e["status"] == "SUCCESS"]
    assert successes and len(label_verdicts) > len(successes)      # both outcomes happened
    assert len(swap_captures) == len(successes)
    for verdict, capture in zip(successes, swap_captures):
        assert verdict["tick"] <= capture["tick"]
    # each swap captured around the point B handed on: B's point 5 cm lower (scripted_pair)
    on_successes = [p for name, p in session["log"] if name == ON and p[2] > 1.0]
    centres = [np.array(re.search(r"around \[([^]]+)\]", e["message"]).group(1).split(", "),
                        float) for e in swap_captures]
    assert len(on_successes) == len(centres)
    for point, centre in zip(on_successes, centres):
        assert np.allclose(centre, point + [0.0, 0.0, -0.05], atol=1e-3)
    # inside each swap B* runs until its first success, then stops
    swap_acts = [e for e in finished if "/swap to scripted.off/" in e["node"]
                 and e["node"].endswith("verify(test_switch, scripted.off)")]
    runs, current = [], []
    for e in swap_acts:
        current.append(e["status"])
        if e["status"] == "SUCCESS":
            runs.append(current)
            current = []
    assert len(runs) == len(successes) and not current
    assert all(r[-1] == "SUCCESS" and "SUCCESS" not in r[:-1] for r in runs)


def test_training_stops_when_every_pose_has_converged(session):
    """Training with all poses flagged converged ends at once with SUCCESS, visiting nothing."""
    env = BuildEnv(session["home"], session["registry"])
    run(session, tour(env, DEVICE), origin="tour")
    for skill in (ON, OFF):
        for i in range(2):
            session["store"].set_pose_converged(DEVICE, skill, i, True)
    calls = len(session["robot"].calls_to("navigate_to"))
    result, _, _ = run(session, training(env, DEVICE, max_visits=5), origin="practice")
    assert result.ok and len(session["robot"].calls_to("navigate_to")) == calls


def test_a_raising_plugin_fails_each_try_records_nothing_and_is_no_fault(session):
    """A plugin exception mid-operation is an ordinary failure of each try: the retry runs all
    3 tries, each stops the arm, nothing is recorded, the reason is in the trace, no fault."""
    env = BuildEnv(session["home"], session["registry"])
    run(session, tour(env, DEVICE), origin="tour")
    before = session["store"].counts(DEVICE, ON)
    session["registry"] = SkillRegistry.from_classes(scripted_pair(raises=RuntimeError("boom")))
    stops = session["robot"].stop_calls
    result, _, tracer = run(session, operate(env, DEVICE, ON, tries=3, skip_if_done=False))
    assert result.status == Status.FAILURE and result.fault is None
    assert session["store"].counts(DEVICE, ON) == before
    assert session["robot"].stop_calls == stops + 3
    raised = [e for e in tracer.events if e["status"] == "FAILURE"
              and e["node"].endswith("act(test_switch, scripted.on)")]
    assert len(raised) == 3
    assert all("raised RuntimeError: boom after 1 tick" in e["message"] for e in raised)


def test_force_success_around_a_raising_plugin_lets_the_tree_go_on(session):
    """force_success around an operate whose plugin raises: the tree ends SUCCESS, the next
    sibling runs, the arm was stopped."""
    from py_trees.behaviours import Success
    from py_trees.composites import Sequence
    from py_trees.decorators import FailureIsSuccess
    env = BuildEnv(session["home"], session["registry"])
    run(session, tour(env, DEVICE), origin="tour")
    session["registry"] = SkillRegistry.from_classes(scripted_pair(raises=RuntimeError("boom")))
    stops = session["robot"].stop_calls
    after = Success(name="next step")
    root = Sequence("evening", memory=True, children=[
        FailureIsSuccess("force success", operate(env, DEVICE, ON, tries=1, skip_if_done=False)),
        after])
    result, _, tracer = run(session, root)
    assert result.ok and result.fault is None and after.status == Status.SUCCESS
    assert session["robot"].stop_calls == stops + 1
    assert any("raised RuntimeError: boom" in e["message"] for e in tracer.events)


def test_operate_skips_when_its_own_last_success_left_the_device_done(session):
    """operate does nothing when the skill itself succeeded last on the device; else it acts."""
    env = BuildEnv(session["home"], session["registry"])
    run(session, tour(env, DEVICE), origin="tour")
    calls = len(session["log"])
    result, context, tracer = run(session, operate(env, DEVICE, ON), last_success={DEVICE: ON})
    assert result.ok and len(session["log"]) == calls and context.state(DEVICE, ON).tries == 0
    assert any("already done" in e["message"] for e in tracer.events)
    result, context, _ = run(session, operate(env, DEVICE, ON), last_success={DEVICE: OFF})
    assert context.state(DEVICE, ON).tries >= 1 and len(session["log"]) > calls
