"""Wrong-state failures, practice visits and runs in the store: marking keeps examples but takes
them out of counting and fitting; the belief queries agree."""
import numpy as np
import pytest

from learning import BalancedSVM, DeviceStore, Example, RunRecord, SkillModels
from learning.errors import StoreError

ON, OFF = "sw.on", "sw.off"


def _add(store, skill, label, value=0.0):
    rng = np.random.default_rng(int(value * 1000) % 2**32)
    features = rng.normal(size=6).astype(np.float32) + (2.0 if label else -2.0)
    return store.append("d", skill, Example(features, label, np.zeros(3)))


def test_marking_keeps_the_failures_but_counts_and_fits_without_them(tmp_path):
    """mark_wrong_state changes only usable failures in the id window; counts, label_balance,
    example_arrays, state_key and the fitted classifier leave them out; nothing is deleted."""
    with DeviceStore.open(tmp_path / "s.db") as store:
        first = _add(store, ON, 1, 0.1)
        _add(store, ON, 0, 0.2)
        boundary = _add(store, OFF, 1, 0.3)
        wrong = [_add(store, ON, 0, 0.4 + i / 10) for i in range(3)]
        probe = _add(store, OFF, 1, 0.9)
        later = _add(store, ON, 0, 1.0)
        models = SkillModels(store)
        before = models.get("d", ON)
        key = store.state_key("d", ON)
        assert store.mark_wrong_state("d", ON, after_id=boundary, before_id=probe) == 3
        assert store.mark_wrong_state("d", ON, after_id=boundary, before_id=probe) == 0
        assert store.state_key("d", ON) != key
        assert store.counts("d", ON) == (2, 1)
        assert store.label_balance("d", ON) == {"positive": 1, "negative": 2, "wrong_state": 3}
        usable = store.example_arrays("d", ON)
        X, y = usable["features"], usable["labels"]
        assert len(y) == 3 and list(y) == [1, 0, 0]
        assert len(store.example_arrays("d", ON, usable_only=False)["labels"]) == 6
        by_id = {e.id: e for e in store.examples("d", ON)}
        assert [by_id[i].status for i in wrong] == ["wrong_state"] * 3
        assert by_id[first].usable and by_id[later].usable
        assert [e.id for e in store.examples("d", ON, status="wrong_state")] == wrong
        after = models.get("d", ON)
        everything = store.example_arrays("d", ON, usable_only=False)["features"]
        usable_fit = BalancedSVM().fit(X, y)                 # the 3 usable examples only
        assert after is not before
        assert np.allclose(after.decision_function(everything),
                           usable_fit.decision_function(everything))
        assert not np.allclose(before.decision_function(everything),
                               usable_fit.decision_function(everything))


def test_the_belief_queries_agree_with_the_marking(tmp_path):
    """last_success / newest_success read successes only; the failure streak restarts after a
    success of either skill and after a wrong-state example (a belief check)."""
    with DeviceStore.open(tmp_path / "s.db") as store:
        assert store.failure_streak("d", ON, (ON, OFF)) == 0
        _add(store, ON, 0)
        assert store.failure_streak("d", ON, (ON, OFF)) == 1       # no success yet: all count
        s1 = _add(store, OFF, 1)
        for _ in range(3):
            _add(store, ON, 0)
        assert store.failure_streak("d", ON, (ON, OFF)) == 3
        assert store.newest_success("d", (ON, OFF)) == (s1, OFF)
        store.append("d", OFF, Example(np.zeros(6), 0, np.zeros(3), status="wrong_state"))
        assert store.failure_streak("d", ON, (ON, OFF)) == 0       # a belief check resets it
        _add(store, ON, 0)
        s2 = _add(store, ON, 1)
        assert store.failure_streak("d", ON, (ON, OFF)) == 0
        assert store.last_success("d", (ON, OFF)) == ON
        assert store.newest_success("d", (ON, OFF), before_id=s2) == (s1, OFF)
        with pytest.raises(StoreError, match="'wrong_state' only for a failure"):
            store.append("d", ON, Example(np.zeros(6), 1, np.zeros(3), status="wrong_state"))
        with pytest.raises(StoreError, match="status 'maybe'"):
            store.append("d", ON, Example(np.zeros(6), 0, np.zeros(3), status="maybe"))


def test_practice_visits_are_logged_per_device(tmp_path):
    """add_visit logs where training stands; last_visit and visit_counts read it back, also
    after reopening."""
    path = tmp_path / "s.db"
    with DeviceStore.open(path) as store:
        assert store.last_visit("d") is None and store.visit_counts("d") == {}
        for skill, pose in ((ON, 0), (ON, 1), (OFF, 1), (ON, 0)):
            store.add_visit("d", skill, pose)
        store.add_visit("other", OFF, 5)
    with DeviceStore.open(path, read_only=True) as store:
        last = store.last_visit("d")
        assert (last.skill, last.pose_index) == (ON, 0)
        assert store.visit_counts("d") == {(ON, 0): 2, (ON, 1): 1, (OFF, 1): 1}


def test_runs_keep_their_tree_and_duration(tmp_path):
    """A run reads back with the tree that ran it and its duration."""
    with DeviceStore.open(tmp_path / "s.db") as store:
        store.add_run(RunRecord("d", ON, 100.0, "success", 2, "lit", tree="evening.yaml",
                                duration=3.5))
        (run,) = store.runs(device="d")
        assert (run.tree, run.duration, run.tries, run.reason) == ("evening.yaml", 3.5, 2, "lit")


def test_failures_in_a_row_counts_every_failure_since_the_skills_newest_success(tmp_path):
    """failures_in_a_row: failures of any status after the skill's newest success; another
    skill's success does not end the run."""
    import numpy as np
    from learning import DeviceStore, Example
    with DeviceStore.open(tmp_path / "s.db") as store:
        assert store.failures_in_a_row("d", "up") == 0
        for label in (False, True, False, False):
            store.append("d", "up", Example(np.zeros(2), label, np.zeros(3)))
        store.append("d", "down", Example(np.zeros(2), True, np.zeros(3)))
        store.append("d", "up", Example(np.zeros(2), False, np.zeros(3)))
        store.mark_wrong_state("d", "up", after_id=0)
        assert store.failures_in_a_row("d", "up") == 3
