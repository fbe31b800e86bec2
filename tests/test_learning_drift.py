"""Tests of learning.drift: after an arm drift the old examples hold one vector away."""
import numpy as np
import pytest

from learning import DeviceStore, Example
from learning.drift import estimate_drift, offset_grid
from learning.models import FeatureSpace, SkillModels

CM = 0.01


def _band(points, arm_drop=0.0):
    """A switch lever's success band, 0.5–2.5 cm above the reference and 2 cm either side,
    for an arm that lands ``arm_drop`` below where it is sent."""
    z = points[:, 2] - arm_drop
    return (z > 0.5 * CM) & (z < 2.5 * CM) & (np.abs(points[:, 1]) < 2 * CM)


def _history(rng):
    """Practice all over the plate, then ten runtime successes in the band's middle."""
    practice = rng.uniform([-0.002, -0.04, -0.03], [0.002, 0.04, 0.05], (200, 3))
    runtime = np.tile([0.0, 0.0, 1.5 * CM], (10, 1)) + rng.normal(0, 0.002, (10, 3))
    geometry = np.vstack([practice, runtime])
    labels = _band(geometry)
    origins = np.r_[np.zeros(200, bool), np.ones(10, bool)]
    return geometry, labels, origins


# after a 2 cm drop: where the old centre failed, 1.5–2 cm higher worked
AFTER = np.array([[0, 0, 1.5], [0, 0, 3.0], [0, 0, 2.8], [0, 0.5, 2.0], [0, 0, 3.5],
                  [0, -0.5, 3.2]]) * CM


def _store_drifted(store):
    """A history (seed 5), then the first four runtime labels after a 2 cm drop, as device
    "sw"'s skill "up" in ``store``; the history's geometry and labels."""
    geometry, labels, runtime = _history(np.random.default_rng(5))
    ref = np.array([0.6, 0.0, 1.0])
    for g, label, rt in zip(np.vstack([geometry, AFTER[:4]]),
                            np.r_[labels, _band(AFTER[:4], 2 * CM)],
                            np.r_[runtime, np.ones(4, bool)]):
        store.append("sw", "up", Example(np.zeros(4), bool(label), ref + g,
                                         origin="runtime" if rt else "practice",
                                         reference=ref))
    return geometry, labels


def test_the_labels_after_an_arm_drift_give_its_vector_and_where_it_began():
    """Four runtime labels after the arm dropped 2 cm: the examples before them moved 2 cm up
    explain them all, and the drift began at the first of them."""
    geometry, labels, runtime = _history(np.random.default_rng(0))
    after = AFTER[:4]
    drift = estimate_drift(np.vstack([geometry, after]),
                           np.r_[labels, _band(after, 2 * CM)],
                           np.r_[runtime, np.ones(len(after), bool)], length=0.006)
    assert drift.found and drift.since == len(geometry)
    assert drift.offset == pytest.approx([0.0, 0.0, 2 * CM], abs=0.5 * CM)
    assert drift.gain >= 2


def test_a_single_miss_failures_alone_or_noisy_labels_are_no_drift():
    """One new failure is not yet a drift; nor are failures alone where the old examples say
    success (a device that broke, pushes a safe zone cut) — they say where the skill fails,
    not by how much the arm moved; nor are runtime labels scattered around the band's middle
    by the localization's few millimetres, whatever they say."""
    rng = np.random.default_rng(1)
    geometry, labels, runtime = _history(rng)
    one = estimate_drift(np.vstack([geometry, AFTER[:1]]), np.r_[labels, False],
                         np.r_[runtime, True], length=0.006)
    assert not one.found and one.since == len(geometry) + 1
    misses = np.array([[0, 0, 1.5], [0, 0.5, 2.0], [0, -0.5, 1.0]]) * CM
    broke = estimate_drift(np.vstack([geometry, misses]), np.r_[labels, False, False, False],
                           np.r_[runtime, True, True, True], length=0.006)
    assert not broke.found
    noisy = np.tile([0.0, 0.0, 1.5 * CM], (16, 1)) + rng.normal(0, 0.006, (16, 3))
    calm = estimate_drift(np.vstack([geometry, noisy]), np.r_[labels, _band(noisy)],
                          np.r_[runtime, np.ones(16, bool)], length=0.006)
    assert not calm.found


def test_radius_zero_or_no_runtime_labels_find_nothing():
    geometry, labels, runtime = _history(np.random.default_rng(2))
    full = (np.vstack([geometry, AFTER]), np.r_[labels, _band(AFTER, 2 * CM)],
            np.r_[runtime, np.ones(len(AFTER), bool)])
    assert not estimate_drift(*full, length=0.006, radius=0.0).found
    assert not estimate_drift(full[0], full[1], np.zeros(len(full[1]), bool),
                              length=0.006).found


def test_offset_grid_starts_at_zero_and_stays_within_its_radius():
    grid = offset_grid(0.03, 0.005)
    assert np.all(grid[0] == 0.0)
    assert np.linalg.norm(grid, axis=1).max() <= 0.03 + 1e-12
    assert any(np.allclose(g, [0, 0, 0.02]) for g in grid)


def test_skill_models_fit_the_old_examples_moved_by_the_drift(tmp_path):
    """SkillModels with drift_radius: after the drift's first labels, the classifier predicts
    success 2 cm above the old band (where the arm now must go), failure in its middle, and
    the success centre moves up with it; without it the old examples still say success in the
    old band and failure above it."""
    with DeviceStore.open(tmp_path / "s.db") as store:
        _store_drifted(store)
        space = FeatureSpace("geometry", 0.006)
        high = space.transform(None, np.array([[0.0, -1 * CM, 3.5 * CM]]), None)
        old = space.transform(None, np.array([[0.0, 0.0, 1.0 * CM]]), None)
        drifting = SkillModels(store, space, supersede_radius=0.015, drift_radius=0.03)
        fixed = SkillModels(store, space, supersede_radius=0.015, drift_radius=0.0)
        assert drifting.get("sw", "up").decision_function(high)[0] > 0
        assert fixed.get("sw", "up").decision_function(high)[0] < 0
        assert drifting.get("sw", "up").decision_function(old)[0] < 0
        assert fixed.get("sw", "up").decision_function(old)[0] > 0
        assert 1 * CM <= drifting.drifts[("sw", "up")].offset[2] <= 2.5 * CM     # up, ~ the drop
        assert drifting.success_offset("sw", "up")[2] > \
            fixed.success_offset("sw", "up")[2] + 1 * CM


def test_the_fit_and_the_search_centre_share_one_drift_estimate_per_store_state(
        tmp_path, monkeypatch):
    """SkillModels: after a label, the classifier's fit and the success centre ask for the
    drift of the same examples — it is estimated once, and again only after the next label
    (the same offset as a fresh SkillModels finds)."""
    import learning.models as models
    rng = np.random.default_rng(5)
    geometry, labels, runtime = _history(rng)
    ref = np.array([0.6, 0.0, 1.0])
    calls = []
    real = models.estimate_drift

    def counted(*args, **kwargs):
        calls.append(len(args[1]))
        return real(*args, **kwargs)

    monkeypatch.setattr(models, "estimate_drift", counted)
    with DeviceStore.open(tmp_path / "s.db") as store:
        def add(g, label, rt):
            store.append("sw", "up", Example(np.zeros(4), bool(label), ref + g,
                                             origin="runtime" if rt else "practice",
                                             reference=ref))
        for g, label, rt in zip(np.vstack([geometry, AFTER[:3]]),
                                np.r_[labels, _band(AFTER[:3], 2 * CM)],
                                np.r_[runtime, np.ones(3, bool)]):
            add(g, label, rt)
        space = FeatureSpace("geometry", 0.006)
        learner = SkillModels(store, space, supersede_radius=0.015, drift_radius=0.03)
        learner.get("sw", "up")
        learner.success_offset("sw", "up")
        assert len(calls) == 1
        add(AFTER[3], _band(AFTER[3:4], 2 * CM)[0], True)
        learner.get("sw", "up")
        centre = learner.success_offset("sw", "up")
        assert len(calls) == 2 and calls[1] == calls[0] + 1
        fresh = SkillModels(store, space, supersede_radius=0.015, drift_radius=0.03)
        assert np.allclose(fresh.success_offset("sw", "up"), centre)
        assert np.allclose(fresh.get("sw", "up").decision_function(
            space.transform(None, AFTER, None)),
            learner.get("sw", "up").decision_function(space.transform(None, AFTER, None)))


def test_a_long_history_is_read_only_as_far_back_as_the_reference():
    """Years of examples before the drift: the vote reads the newest ``reference`` of them, and
    the drift and where it began come out the same, counted in the whole history."""
    rng = np.random.default_rng(0)
    geometry, labels, runtime = _history(rng)
    old = rng.uniform([-0.002, -0.04, -0.03], [0.002, 0.04, 0.05], (2000, 3))
    after = AFTER[:4]
    g = np.vstack([old, geometry, after])
    y = np.r_[_band(old), labels, _band(after, 2 * CM)]
    rt = np.r_[np.zeros(2000, bool), runtime, np.ones(len(after), bool)]
    drift = estimate_drift(g, y, rt, length=0.006, reference=300)
    assert drift.found and drift.since == 2000 + len(geometry)
    assert drift.offset[2] == pytest.approx(2 * CM, abs=0.5 * CM)


def test_runtime_places_are_the_newest_runtime_labels_moved_as_the_fit_moves_them(tmp_path):
    """SkillModels.runtime_places: only runtime labels, the newest ``newest`` of them in time
    order, relative to the located reference; the runtime labels from before the drift began
    moved by its offset, those after it as they are."""
    with DeviceStore.open(tmp_path / "s.db") as store:
        geometry, labels = _store_drifted(store)
        space = FeatureSpace("geometry", 0.006)
        fixed = SkillModels(store, space, supersede_radius=0.015, drift_radius=0.0)
        places, outcomes = fixed.runtime_places("sw", "up", 6)
        assert np.allclose(places, np.vstack([geometry[-2:], AFTER[:4]]))
        assert outcomes.tolist() == np.r_[labels[-2:], _band(AFTER[:4], 2 * CM)].tolist()
        drifting = SkillModels(store, space, supersede_radius=0.015, drift_radius=0.03)
        drifting.get("sw", "up")
        drift = drifting.drifts[("sw", "up")]
        assert drift.found
        places, _ = drifting.runtime_places("sw", "up", 14)
        unmoved = len(geometry) + 4 - drift.since      # the labels from the drift's start on
        assert np.allclose(places[-unmoved:], np.vstack([geometry, AFTER[:4]])[drift.since:])
        assert np.allclose(places[:-unmoved], geometry[-(14 - unmoved):] + drift.offset)
