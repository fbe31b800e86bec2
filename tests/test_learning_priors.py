"""Tests of learning.priors and of SkillModels borrowing other devices' examples."""
import numpy as np
import pytest

import learning.models as models_module
from executive.settings import Settings
from learning import DeviceRecord, DeviceStore, Example
from learning.models import FeatureSpace, SkillModels
from learning.priors import PriorSource, prior_weights

SKILLS = ("light_switch.up", "light_switch.down")
UP = SKILLS[0]
SPACE = FeatureSpace("geometry", 0.006)


def _record(name, home="flat", kind="toggle", skills=SKILLS):
    return DeviceRecord(name=name, home=home, kind=kind, skills=skills,
                        parking_pose=(0.0, 0.0, 0.0), hint=np.array([0.6, 0.0, 1.2]),
                        practice_poses=((0.0, 0.0, 0.0),))


def _teach(store, device, rng, *, success_at=(0.0, 0.0, 0.0), n=8, origin="practice"):
    """n successes within 2 mm of ``success_at`` and n failures 3–5 cm from it (relative to a
    reference that differs per example, as each capture locates the device anew)."""
    success_at = np.asarray(success_at, float)
    for i in range(n):
        for label, offset in ((1, rng.normal(0.0, 0.001, 3)),
                              (0, _ring(rng) + rng.normal(0.0, 0.001, 3))):
            reference = np.array([0.6, 0.0, 1.2]) + rng.normal(0.0, 0.02, 3)
            store.append(device, UP, Example(np.zeros(4), label,
                                             reference + success_at + offset,
                                             origin=origin, reference=reference))


def _add_toggles(store, *names):
    for name in names:
        store.add_device(_record(name))


def _ring(rng):
    angle = rng.uniform(0, 2 * np.pi)
    radius = rng.uniform(0.03, 0.05)
    return np.array([0.0, radius * np.cos(angle), radius * np.sin(angle)])


def _decision(model, geometry):
    return model.decision_function(SPACE.transform(None, np.atleast_2d(geometry), None))


def test_prior_weights_start_at_weight_and_halve_after_half_own_labels():
    """weight·half/(half+n_own): weight at first, half after `half` own labels, a quarter
    after 3·half; one value per borrowed example."""
    assert prior_weights(4, 0, weight=0.8, half=10) == pytest.approx(np.full(4, 0.8))
    assert prior_weights(3, 10, weight=0.8, half=10) == pytest.approx(np.full(3, 0.4))
    assert prior_weights(2, 30, weight=0.8, half=10) == pytest.approx(np.full(2, 0.2))
    assert prior_weights(2, 5, weight=1.0, half=20) == pytest.approx(np.full(2, 0.8))
    assert prior_weights(0, 5, weight=1.0, half=20).shape == (0,)
    w = [prior_weights(1, n, weight=1.0, half=10)[0] for n in range(40)]
    assert all(a > b for a, b in zip(w, w[1:]))


def test_a_device_borrows_from_other_devices_of_its_kind_only(tmp_path):
    """Examples come from the other toggles (this store and a file), never from the device
    itself, a device of another kind, an excluded device or one without the skill."""
    rng = np.random.default_rng(0)
    other_file = tmp_path / "other.db"
    with DeviceStore.open(other_file) as other:
        other.add_device(_record("a", home="house"))      # same name, another home
        _teach(other, "a", rng, n=2)
    with DeviceStore.open(tmp_path / "s.db") as store:
        _add_toggles(store, "a", "b")
        store.add_device(_record("rocker", kind="rocker"))
        store.add_device(_record("c", skills=("other.up", "other.down")))
        for name, n in (("a", 5), ("b", 3), ("rocker", 4)):
            _teach(store, name, rng, n=n)
        store.append("c", UP, Example(np.zeros(4), 1, np.ones(3), reference=np.ones(3)))
        # b's examples without a located reference carry no geometry: left out
        store.append("b", UP, Example(np.zeros(4), 1, np.ones(3)))
        source = PriorSource.from_paths([other_file], stores=[store])
        try:
            found = source.examples("toggle", UP, home="flat", device="a")
            assert found.devices == ["flat/b", "house/a"]
            assert len(found) == 2 * 3 + 2 * 2
            assert np.all(np.isfinite(found.geometry))
            own_points, own_refs, _ = store.example_positions("b", UP)
            b_geometry = (own_points - own_refs)[:6]
            assert np.allclose(found.geometry[found.sources == "flat/b"], b_geometry)
            assert set(found.labels.tolist()) == {0, 1}
            # the held-out device of an evaluation is never borrowed from
            held_out = PriorSource.from_paths([other_file], stores=[store],
                                              exclude=["house/a"])
            assert held_out.examples("toggle", UP, home="flat", device="a").devices == \
                ["flat/b"]
            held_out.close()
            # a rocker borrows from no toggle
            assert source.examples("rocker", UP, home="flat", device="rocker").devices == []
        finally:
            source.close()


def test_examples_of_the_live_store_are_not_cached(tmp_path):
    """A label added to another device of the session's own store is borrowed at the next call."""
    rng = np.random.default_rng(1)
    with DeviceStore.open(tmp_path / "s.db") as store:
        _add_toggles(store, "a", "b")
        _teach(store, "b", rng, n=2)
        source = PriorSource(stores=[store])
        assert len(source.examples("toggle", UP, home="flat", device="a")) == 4
        _teach(store, "b", rng, n=1)
        assert len(source.examples("toggle", UP, home="flat", device="a")) == 6


def test_a_new_device_gets_a_classifier_from_its_kind_before_its_first_label(tmp_path):
    """With priors and no own label, a geometry SkillModels already predicts success where the
    other toggle succeeded and failure where it failed; without priors it has no classifier."""
    rng = np.random.default_rng(2)
    with DeviceStore.open(tmp_path / "s.db") as store:
        _add_toggles(store, "a", "b")
        _teach(store, "b", rng, success_at=(0.0, 0.01, 0.0), n=10)
        models = SkillModels(store, SPACE, priors=PriorSource(stores=[store]))
        model = models.get("a", UP)
        assert model is not None
        assert _decision(model, [0.0, 0.01, 0.0])[0] > 0
        assert _decision(model, [0.0, 0.01, 0.045])[0] < 0
        assert _decision(model, [0.0, -0.03, 0.0])[0] < 0
        assert SkillModels(store, SPACE).get("a", UP) is None
        # the appearance space cannot use borrowed geometry: no priors there
        assert SkillModels(store, FeatureSpace("appearance"),
                           priors=PriorSource(stores=[store])).get("a", UP) is None
        # a device the store does not know borrows nothing
        assert models.get("ghost", UP) is None


def test_settings_models_honour_the_prior_setting(tmp_path):
    """Settings(prior='auto').models gives the borrowed classifier; prior='none' gives None."""
    rng = np.random.default_rng(3)
    with DeviceStore.open(tmp_path / "s.db") as store:
        _add_toggles(store, "a", "b")
        _teach(store, "b", rng, n=6)
        assert Settings(prior="auto").models(store).get("a", UP) is not None
        assert Settings(prior="none").models(store).get("a", UP) is None
        assert Settings(prior="none").models(store).priors is None


def test_borrowed_weights_follow_the_own_label_count_also_for_the_earlier_classifier(
        tmp_path, monkeypatch):
    """The borrowed examples are fitted with prior_weights(n_own) of all own labels, in get()
    and in earlier(k) alike, and own labels keep weight one."""
    seen = []

    class Recording(models_module.BalancedSVM):
        def fit(self, X, y, sample_weight=None):
            seen.append(None if sample_weight is None else np.asarray(sample_weight).copy())
            return super().fit(X, y, sample_weight=sample_weight)

    monkeypatch.setattr(models_module, "BalancedSVM", Recording)
    rng = np.random.default_rng(4)
    with DeviceStore.open(tmp_path / "s.db") as store:
        _add_toggles(store, "a", "b")
        _teach(store, "b", rng, n=5)                   # 10 borrowed
        _teach(store, "a", rng, n=3)                   # 6 own
        models = SkillModels(store, SPACE, priors=PriorSource(stores=[store]),
                             prior_weight=0.6, prior_half=4.0)
        assert models.get("a", UP) is not None
        assert models.earlier("a", UP, 2) is not None
    now, before = seen
    expected = 0.6 * 4.0 / (4.0 + 6)
    assert now.shape == (16,) and before.shape == (14,)
    assert now[:6] == pytest.approx(np.ones(6)) and before[:4] == pytest.approx(np.ones(4))
    assert now[6:] == pytest.approx(np.full(10, expected))
    assert before[4:] == pytest.approx(np.full(10, expected))


def test_own_labels_take_over_from_the_prior(tmp_path):
    """When the device's own labels say the band is elsewhere, they win once there are many of
    them, although the borrowed examples alone predict the other device's band."""
    rng = np.random.default_rng(5)
    with DeviceStore.open(tmp_path / "s.db") as store:
        _add_toggles(store, "a", "b")
        _teach(store, "b", rng, success_at=(0.0, 0.0, 0.0), n=10)
        models = SkillModels(store, SPACE, priors=PriorSource(stores=[store]),
                             prior_weight=1.0, prior_half=2.0)
        assert _decision(models.get("a", UP), [0.0, 0.0, 0.0])[0] > 0
        # device a's band is 4 cm higher, where b always failed
        _teach(store, "a", rng, success_at=(0.0, 0.0, 0.04), n=15)
        model = models.get("a", UP)
        assert _decision(model, [0.0, 0.0, 0.04])[0] > 0
        assert _decision(model, [0.0, 0.0, 0.0])[0] < 0


def test_only_the_prior_kinds_borrow(tmp_path):
    """Settings.prior_kinds: a kind outside it learns alone; an empty tuple lets every kind."""
    rng = np.random.default_rng(4)
    with DeviceStore.open(tmp_path / "s.db") as store:
        for name in ("a", "b"):
            store.add_device(_record(name, kind="drawer"))
        _teach(store, "b", rng, n=6)
        assert Settings().prior_kinds == ("rocker", "toggle")
        assert Settings().models(store).get("a", UP) is None            # drawers: alone
        assert Settings(prior_kinds=()).models(store).get("a", UP) is not None
        assert Settings(prior_kinds=("drawer",)).models(store).borrowed("a", UP).devices == \
            ["flat/b"]
