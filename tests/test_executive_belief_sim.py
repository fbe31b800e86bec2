"""In the simulated hrl_lab: a person flips the rocker switch while the robot practises. The
robot notices within a few labels, and no failure the flip caused is among the examples its
classifier is fitted on. (The test reads the simulator's ground truth; the robot never does.)"""
import pytest

from executive import api
from executive.nodes import act as act_module
from executive.settings import Settings
from executive.subtrees import BELIEF_CHECK_TRIES, BELIEF_STREAK
from executive.wiring import open_session

DEVICE, ON, OFF = "rocker_switch", "rocker.on", "rocker.off"


@pytest.fixture
def session(tmp_path):
    settings = Settings.for_image(160, candidates_practice=120, candidates_runtime=120)
    s = open_session("hrl_lab", tmp_path / "store.sqlite", seed=4, image_size=(160, 120),
                     settings=settings)
    yield s
    s.close()


def test_a_flip_mid_training_is_noticed_and_never_trained_on(session, monkeypatch):
    """Flip the rocker after the first practice visit: the flip's failures end up marked
    wrong_state within BELIEF_STREAK[1] labels, none is usable, and training goes on learning."""
    ready_log = []                               # per execution: was the switch ready for it?
    state_at_start, moved = [], []               # ... and did the execution flip it anyway?
    start, finish = act_module.Act.start, act_module.Act.finish

    def observed_start(node):
        on = session.world.ground_truth(DEVICE)["on"]
        ready_log.append(on != (node.config["skill"] == ON))
        state_at_start.append(on)
        return start(node)

    def observed_finish(node, outcome):
        moved.append(session.world.ground_truth(DEVICE)["on"] != state_at_start[-1])
        return finish(node, outcome)

    monkeypatch.setattr(act_module.Act, "start", observed_start)
    monkeypatch.setattr(act_module.Act, "finish", observed_finish)
    api.tour(session, DEVICE)
    flipped_at = []

    def flip_after_first_visit(state):
        if not flipped_at:
            on = session.world.ground_truth(DEVICE)["on"]
            session.world.set_device_state(DEVICE, on=not on)       # behind the robot's back
            flipped_at.append(len(ready_log))

    api.train(session, DEVICE, max_visits=4, on_visit=flip_after_first_visit)
    store = session.store
    examples = sorted(store.examples(DEVICE, ON) + store.examples(DEVICE, OFF),
                      key=lambda e: e.id)
    assert len(examples) == len(ready_log) == len(moved)
    # a failure from the wrong state that flipped the switch all the same (a rocker pressed
    # on its other half) is a true label of that point: the flip did not cause it
    made = [(e, ready or flipped) for e, ready, flipped in zip(examples, ready_log, moved)]
    after = made[flipped_at[0]:]
    caused = [e for e, ready in after if not ready and not e.label]
    assert caused, "the flip must have made the robot act from the wrong state"
    assert all(e.status == "wrong_state" for e in caused)
    assert all(ready for e, ready in made if e.usable and not e.label)
    wrong_before_recovery = next(i for i, (e, ready) in enumerate(after) if ready and e.label)
    assert wrong_before_recovery <= BELIEF_STREAK[1] + BELIEF_CHECK_TRIES + 1
    for skill in (ON, OFF):
        y = store.example_arrays(DEVICE, skill)["labels"]
        usable = [e for e in store.examples(DEVICE, skill) if e.usable]
        assert len(y) == len(usable) and list(y) == [int(e.label) for e in usable]
    assert any(e.usable and e.label for e, _ in after[wrong_before_recovery + 1:])  # learning on
    print(f"flip at execution {flipped_at[0]}; {len(caused)} failures caused by it, all marked; "
          f"first success from the right state {wrong_before_recovery} executions later; "
          f"marked in all: {sum(e.status == 'wrong_state' for e, _ in made)}")
