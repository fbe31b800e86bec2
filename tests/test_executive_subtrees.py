"""The paper's subtrees, tick by tick, on the stand-in robot and scripted skills."""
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
    assert order[3:7] == ["select_point", "act", "record", "verify"]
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


def test_retry_after_failure_records_and_reselects_from_the_same_capture(session):
    """operate: a failure is recorded, the next point comes from the same frame, success ends."""
    env = BuildEnv(session["home"], session["registry"])
    run(session, tour(env, DEVICE), origin="tour")
    # make the first runtime pick fail: success only well above the hint
    session["registry"] = SkillRegistry.from_classes(scripted_pair(lambda p: p[2] > 1.06))
    result, context, tracer = run(session, operate(env, DEVICE, ON, tries=6, skip_if_done=False),
                                  tag="t1")
    runtime = session["store"].examples(DEVICE, ON, origin="runtime")
    assert len(runtime) == context.state(DEVICE, ON).tries >= 1
    assert all(e.tag == "t1" for e in runtime)
    assert len({e.frame_id for e in runtime}) == 1                 # one capture for all tries
    assert len({tuple(e.point) for e in runtime}) == len(runtime)  # never the same point twice
    if result.ok:
        assert runtime[-1].label and not any(e.label for e in runtime[:-1])
    order = leaf_order(tracer)
    assert order[:2] == ["nav_to_device", "perceive"] and order.count("perceive") == 1
    assert session["store"].discard("t1") == len(runtime)


def test_complementary_swap_runs_the_complement_after_a_success(session):
    """In practice, a success of B is followed by B* around the handed-over point."""
    env = BuildEnv(session["home"], session["registry"])
    run(session, tour(env, DEVICE), origin="tour")
    session["log"].clear()
    result, context, tracer = run(session, training(env, DEVICE, max_visits=2), origin="practice")
    assert not result.fault
    names = [name for name, _ in session["log"]]
    assert OFF in names                   # the complement was practised after a success
    swaps = [e for e in tracer.events if e["node"].endswith("swap to scripted.off")
             and e["status"] == "SUCCESS"]
    successes_on = [e for e in tracer.events if "verify(test_switch, scripted.on)" in e["node"]
                    and e["status"] == "SUCCESS" and "label scripted.on" in e["node"]]
    assert len(swaps) <= len(successes_on) + 1
    practice = [e for e in session["store"].examples(DEVICE, ON) if e.origin == "practice"] + \
        [e for e in session["store"].examples(DEVICE, OFF) if e.origin == "practice"]
    assert practice and all(e.pose_id in (0, 1) for e in practice)
    assert max(sum(1 for e in practice if e.frame_id == f) for f in {e.frame_id for e in practice}) <= 10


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


def test_a_fault_stops_the_tree_and_keeps_what_was_recorded(session):
    """A plugin exception mid-operation stops the run with a fault; earlier examples stay."""
    env = BuildEnv(session["home"], session["registry"])
    run(session, tour(env, DEVICE), origin="tour")
    before = session["store"].counts(DEVICE, ON)
    session["registry"] = SkillRegistry.from_classes(scripted_pair(raises=RuntimeError("boom")))
    stops = session["robot"].stop_calls
    result, _, tracer = run(session, operate(env, DEVICE, ON, tries=3, skip_if_done=False))
    assert result.fault and "RuntimeError: boom" in result.fault
    assert session["store"].counts(DEVICE, ON) == before
    assert session["robot"].stop_calls > stops
    assert any(e["status"] == "FAILURE" and "fault" in e["message"] for e in tracer.events)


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
