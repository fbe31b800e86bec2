"""Tests of learning.recency: newer labels supersede the older ones they contradict."""
import numpy as np
import pytest

from learning import DeviceStore, Example
from learning.models import FeatureSpace, SkillModels
from learning.recency import supersede_weights


def _line(*xs):
    """Points on the x axis (metres), in time order."""
    return np.array([[x, 0.0, 0.0] for x in xs])


def test_a_newer_contradicting_label_within_radius_down_weights_the_older_one():
    """A newer failure 5 mm from an older success multiplies the older one's weight by factor."""
    w = supersede_weights(_line(0.0, 0.005), [1, 0], radius=0.01, factor=0.2)
    assert w == pytest.approx([0.2, 1.0])


def test_the_newer_label_wins_whatever_its_class():
    """A newer success supersedes an older failure just as a failure supersedes a success."""
    w = supersede_weights(_line(0.0, 0.005), [0, 1], radius=0.01, factor=0.3)
    assert w == pytest.approx([0.3, 1.0])


def test_contradictions_farther_than_radius_change_nothing():
    """An older label 3 cm from a contradicting newer one keeps its weight (radius 1 cm)."""
    w = supersede_weights(_line(0.0, 0.03), [1, 0], radius=0.01, factor=0.2)
    assert w == pytest.approx([1.0, 1.0])


def test_agreeing_labels_supersede_nothing():
    """Newer labels of the same class next to older ones leave every weight at one."""
    w = supersede_weights(_line(0.0, 0.002, 0.004, 0.001), [1, 1, 1, 1], radius=0.01,
                          factor=0.2)
    assert w == pytest.approx(np.ones(4))


def test_each_contradicting_newer_label_multiplies_once_more():
    """Two newer failures next to an older success give it factor²; they do not touch each other."""
    w = supersede_weights(_line(0.0, 0.003, 0.006), [1, 0, 0], radius=0.01, factor=0.5)
    assert w == pytest.approx([0.25, 1.0, 1.0])


def test_non_superseding_labels_supersede_nothing_but_can_be_superseded():
    """A practice (non-superseding) newer label leaves older ones alone; a runtime one does not."""
    points, labels = _line(0.0, 0.004), [1, 0]
    practice_newer = supersede_weights(points, labels, radius=0.01, factor=0.2,
                                       superseding=np.array([True, False]))
    assert practice_newer == pytest.approx([1.0, 1.0])
    runtime_newer = supersede_weights(points, labels, radius=0.01, factor=0.2,
                                      superseding=np.array([False, True]))
    assert runtime_newer == pytest.approx([0.2, 1.0])


def test_forget_radius_doubts_older_labels_of_either_class_nearby():
    """With forget_radius > radius, a contradiction also down-weights agreeing older labels
    within forget_radius, but not those beyond it, and only when something was contradicted."""
    points = _line(0.0, 0.02, 0.05, 0.003)          # success, success, success, newest failure
    labels = [1, 1, 1, 0]
    plain = supersede_weights(points, labels, radius=0.01, factor=0.2)
    assert plain == pytest.approx([0.2, 1.0, 1.0, 1.0])
    wide = supersede_weights(points, labels, radius=0.01, factor=0.2, forget_radius=0.03)
    assert wide == pytest.approx([0.2, 0.2, 1.0, 1.0])
    # nothing within radius contradicts the newest label: nothing is forgotten either
    calm = supersede_weights(_line(0.0, 0.02, 0.003), [1, 0, 1], radius=0.01, factor=0.2,
                             forget_radius=0.03)
    assert calm == pytest.approx([1.0, 1.0, 1.0])


def test_radius_zero_or_a_single_example_gives_all_ones():
    """radius 0 switches superseding off; one example has nothing to contradict."""
    assert supersede_weights(_line(0.0, 0.001), [1, 0], radius=0.0, factor=0.2) == \
        pytest.approx([1.0, 1.0])
    assert supersede_weights(_line(0.0), [1], radius=0.01, factor=0.2) == pytest.approx([1.0])


def _add_examples(store, rng, ref, centre, label, origin, n):
    """``n`` examples of sw/up within ~1 mm of ``centre`` (relative to the located ``ref``)."""
    for _ in range(n):
        g = centre + rng.normal(0.0, 0.001, 3)
        store.append("sw", "up", Example(np.zeros(4), label, ref + g, origin=origin,
                                         reference=ref))


def test_skill_models_let_runtime_failures_override_old_practice_successes(tmp_path):
    """In a geometry SkillModels, runtime failures where practice succeeded turn the prediction
    there to failure with superseding on, while without it the old successes still count."""
    rng = np.random.default_rng(7)
    ref = np.array([0.6, 0.0, 1.0])
    spot = np.array([0.0, 0.0, 0.0])                 # where the world changed
    elsewhere = np.array([0.0, 0.0, 0.03])           # still succeeds
    far = np.array([0.0, 0.06, 0.0])                 # always failed
    path = tmp_path / "s.db"
    with DeviceStore.open(path) as store:
        def add(centre, label, origin, n):
            _add_examples(store, rng, ref, centre, label, origin, n)
        add(spot, 1, "practice", 6)
        add(elsewhere, 1, "practice", 6)
        add(far, 0, "practice", 6)
        add(spot, 0, "runtime", 4)
        space = FeatureSpace("geometry", 0.006)
        at_spot = space.transform(None, spot[None], None)
        on = SkillModels(store, space, supersede_radius=0.01, supersede_factor=0.2,
                         window=0).get("sw", "up")
        off = SkillModels(store, space, supersede_radius=0.0).get("sw", "up")
        assert on.decision_function(at_spot)[0] < 0
        assert off.decision_function(at_spot)[0] > on.decision_function(at_spot)[0] + 0.3
        # the region that did not change is still predicted to succeed
        assert on.decision_function(space.transform(None, elsewhere[None], None))[0] > 0


def test_the_success_centre_follows_the_successes_runtime_failures_left_standing(tmp_path):
    """After a drift, runtime failures where practice succeeded pull the centre of the next
    search (SkillModels.success_offset) towards the successes they did not contradict; without
    runtime labels it is the plain mean of the successes."""
    rng = np.random.default_rng(3)
    ref = np.array([0.6, 0.0, 1.0])
    old, new = np.array([0.0, 0.0, 0.0]), np.array([0.0, 0.0, 0.02])
    with DeviceStore.open(tmp_path / "s.db") as store:
        def add(centre, label, origin, n):
            _add_examples(store, rng, ref, centre, label, origin, n)
        add(old, 1, "practice", 12)
        add(old + [0, 0, 0.03], 0, "practice", 6)
        space = FeatureSpace("geometry", 0.006)
        models = SkillModels(store, space, supersede_radius=0.015, supersede_factor=0.2)
        plain = models.success_offset("sw", "up")
        wins = [e.point - ref for e in store.examples("sw", "up") if e.label]
        assert plain == pytest.approx(np.mean(wins, axis=0))
        add(old, 0, "runtime", 3)                  # the arm drifted: the old spot fails now
        add(new, 1, "runtime", 3)
        drifted = models.success_offset("sw", "up")
        unweighted = SkillModels(store, space, supersede_radius=0.0).success_offset("sw", "up")
        assert drifted[2] > unweighted[2] + 0.005
        assert drifted[2] > 0.01                   # most of the way to where it works now
