"""A wrong belief about a device's state (a person flipped it behind the robot's back), on the
stand-in robot with a device that has a real state: it is noticed within a few labels, the
failures it caused never reach the classifier, and operating the device still gets it done."""
from types import SimpleNamespace

import numpy as np
import pytest

from executive.context import Context
from executive.runner import run_tree
from executive.subtrees import BELIEF_CHECK_TRIES, BELIEF_STREAK, BuildEnv, operate, tour, training
from executive.testing import DEVICE, stand_in_handles
from executive.tracing import Tracer
from skills.api import Outcome, Skill

ON, OFF = "stateful.on", "stateful.off"


def stateful_pair(device: dict):
    """``stateful.on`` / ``.off``: succeed only from the right state (``device['on']``) and
    above z = 1.0, and then change the state; ``device['log']`` gets (skill, state before,
    success) per execution; ``device['jammed']`` makes every execution fail."""

    class _Stateful(Skill):
        search_sigma = (0.02, 0.1, 0.1)
        max_ticks = 100

        def run(self, robot, point):
            yield
            turning_on = self.name == ON
            ready = device["on"] != turning_on
            ok = ready and point[2] > 1.0 and not device.get("jammed")
            device["log"].append((self.name, ready, ok))
            if ok:
                device["on"] = turning_on
            return Outcome(ok, point + np.array([0.0, 0.0, -0.05]) if ok else None,
                           "switched" if ok else "no change seen")

        def verify(self, before, after):
            return True

    on = type("StatefulOn", (_Stateful,), {"name": ON, "complement": OFF})
    off = type("StatefulOff", (_Stateful,), {"name": OFF, "complement": ON})
    return on, off


@pytest.fixture
def home(tmp_path):
    device = {"on": False, "log": []}
    handles = stand_in_handles(tmp_path / "s.db", seed=3, skills=stateful_pair(device))
    handles["home"].tour[0].skills = (ON, OFF)
    yield SimpleNamespace(device=device, handles=handles,
                          env=BuildEnv(handles["home"], handles["registry"]))
    handles["store"].close()


def run(home, root, context):
    tracer = Tracer()
    return run_tree(root, context=context, tracer=tracer, **home.handles), tracer


def train(home, visits, context):
    for _ in range(visits):
        result, _ = run(home, training(home.env, DEVICE, max_visits=1), context)
        assert not result.fault, result.fault


def executions(home):
    """The stored examples of both skills in the order they were made, with what the stand-in
    knows of each execution: (example, device was ready for the skill)."""
    store = home.handles["store"]
    examples = sorted(store.examples(DEVICE, ON) + store.examples(DEVICE, OFF),
                      key=lambda e: e.id)
    assert len(examples) == len(home.device["log"])
    for example, (skill, ready, ok) in zip(examples, home.device["log"]):
        assert example.label == ok
    return [(e, ready) for e, (_, ready, _) in zip(examples, home.device["log"])]


def toured_and_jammed(home):
    """Tour the device, then jam it: (store, the skill the belief says runs next, its
    complement)."""
    run(home, tour(home.env, DEVICE), Context(origin="tour"))
    store = home.handles["store"]
    believed = store.last_success(DEVICE, (ON, OFF))
    skill = OFF if believed == ON else ON
    home.device["jammed"] = True
    return store, skill, ON if skill == OFF else OFF


def test_a_flip_behind_the_robots_back_is_noticed_and_kept_out_of_the_svm(home):
    """Flip the device between practice visits: within BELIEF_STREAK[1] failures the complement is
    tried, succeeds, and every failure the flip caused is marked wrong_state — none of them is
    among the examples a classifier is fitted on."""
    result, _ = run(home, tour(home.env, DEVICE), Context(origin="tour"))
    assert result.ok
    context = Context(origin="practice")
    train(home, 2, context)
    flip = len(home.device["log"])
    home.device["on"] = not home.device["on"]              # a person, while the robot is away
    train(home, 4, context)
    made = executions(home)
    after = made[flip:]
    wrong = [e for e, ready in after if not ready]
    assert wrong, "the flip must have made the robot act from the wrong state"
    first_recovered = next(i for i, (e, ready) in enumerate(after) if ready and e.label)
    assert first_recovered <= BELIEF_STREAK[1] + BELIEF_CHECK_TRIES + 1   # within a few labels
    assert all(e.status == "wrong_state" for e, ready in made if not ready and not e.label)
    assert all(ready for e, ready in made if e.usable and not e.label)
    store = home.handles["store"]
    for skill in (ON, OFF):
        y = store.example_arrays(DEVICE, skill)["labels"]
        assert len(y) == sum(1 for e, _ in made if e.usable and e.id in
                             {x.id for x in store.examples(DEVICE, skill)})
    marked = {e.id for e, _ in made if e.status == "wrong_state"}
    caused = {e.id for e, ready in made if not ready and not e.label}
    # when the flip happened is unknown: failures from the right state between the last
    # success and the flip would be marked too (a few genuine negatives lost, never a wrong one)
    assert caused <= marked and len(marked - caused) <= BELIEF_STREAK[1]


def test_operate_after_a_flip_still_gets_the_device_there(home):
    """The robot believes the device is off, a person switched it on: 'on' fails every try,
    the check switches it off ('off' succeeds), the failures are marked, and 'on' runs again
    from a fresh view — the device ends on, the run record says success."""
    result, _ = run(home, tour(home.env, DEVICE), Context(origin="tour"))
    context = Context(origin="practice")
    train(home, 3, context)
    store = home.handles["store"]
    believed = store.last_success(DEVICE, (ON, OFF))
    skill = OFF if believed == ON else ON
    home.device["on"] = skill == ON                        # already where `skill` leads
    before = store.label_balance(DEVICE, skill)
    result, tracer = run(home, operate(home.env, DEVICE, skill, tries=3),
                         Context(origin="runtime", tag="t"))
    assert result.ok and home.device["on"] == (skill == ON)
    # the three failed tries of this run are marked; so may be failures from the right state
    # since the last success (when the flip happened is unknown), never more than a streak
    this_run = [e for e in store.examples(DEVICE, skill) if e.tag == "t" and not e.label]
    assert len(this_run) == 3 and all(e.status == "wrong_state" for e in this_run)
    added = store.label_balance(DEVICE, skill)["wrong_state"] - before["wrong_state"]
    assert 3 <= added <= 3 + BELIEF_STREAK[1]
    assert any("marked wrong_state" in e["message"] and e["status"] == "SUCCESS"
               for e in tracer.events)
    (record,) = store.runs(tag="t")
    assert (record.device, record.skill, record.outcome) == (DEVICE, skill, "success")
    assert record.tries >= 4 and record.duration >= 0
    assert record.tree.startswith(f"log the run of {skill}")


def test_a_skill_failing_from_the_right_state_keeps_its_negatives(home):
    """A jammed device fails every try although the belief is right: the check runs the
    complement, it fails too — the skill's failures stay negatives, the check's failures are
    marked, the operation fails and its record says why."""
    store, skill, complement = toured_and_jammed(home)
    before, before_c = store.label_balance(DEVICE, skill), store.label_balance(DEVICE, complement)
    result, _ = run(home, operate(home.env, DEVICE, skill, tries=3),
                    Context(origin="runtime", tag="j"))
    assert result.status.name == "FAILURE" and not result.fault
    after, after_c = store.label_balance(DEVICE, skill), store.label_balance(DEVICE, complement)
    assert after["negative"] == before["negative"] + 3
    assert after["wrong_state"] == before["wrong_state"]
    assert after_c["wrong_state"] == before_c["wrong_state"] + BELIEF_CHECK_TRIES
    (record,) = store.runs(tag="j")
    assert (record.outcome, record.tries, record.reason) == ("failure", 3, "no change seen")


def test_a_skill_that_rarely_succeeds_needs_a_longer_streak():
    """The suspicious streak is the shortest one the skill's success rate makes unlikely
    (< 25 %), within the bounds."""
    from executive.nodes.conditions import suspicious_streak
    assert suspicious_streak(1.0, 3, 6) == 3
    assert suspicious_streak(0.5, 3, 6) == 3            # 0.5**2 = 0.25: already unlikely
    assert suspicious_streak(0.3, 3, 6) == 4            # 0.7**4 = 0.24
    assert suspicious_streak(0.2, 3, 6) == 6            # 0.8**7 = 0.21, capped at 6
    assert suspicious_streak(0.05, 1, 1) == 1


def test_a_check_that_cannot_see_the_device_keeps_the_belief(home, monkeypatch):
    """The check's capture for the complement does not show the device where the complement
    would find it (a drawer believed open: no shut front there): the check fails like a failed
    complement — the operation is an ordinary failure, no fault, and nothing is marked — while
    the same capture anywhere else is still a fault that stops the run."""
    import executive.nodes.perceive as perceive
    from perception.errors import PerceptionError

    store, skill, complement = toured_and_jammed(home)
    real_look, unseen = perceive.look, {complement}

    def look(handles, request):
        if request.skill in unseen:
            raise PerceptionError(f"device '{DEVICE}' is out of view")
        return (yield from real_look(handles, request))

    monkeypatch.setattr(perceive, "look", look)
    before = store.label_balance(DEVICE, skill)
    result, tracer = run(home, operate(home.env, DEVICE, skill, tries=3),
                         Context(origin="runtime", tag="u"))
    assert result.status.name == "FAILURE" and not result.fault
    assert store.label_balance(DEVICE, skill)["negative"] == before["negative"] + 3
    assert store.label_balance(DEVICE, skill)["wrong_state"] == before["wrong_state"]
    assert any("not seen" in e["message"] and e["status"] == "FAILURE" for e in tracer.events)
    (record,) = store.runs(tag="u")
    assert record.outcome == "failure"

    unseen.add(skill)
    result, _ = run(home, operate(home.env, DEVICE, skill, tries=3),
                    Context(origin="runtime", tag="v"))
    assert result.fault and "out of view" in result.fault
