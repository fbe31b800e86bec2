"""Tests of learning.strategies: the registered query strategies and their stop rules."""
import numpy as np
import pytest

from executive.querying import make_strategy
from executive.settings import Settings
from homeskills.plugins import PluginError
from learning import BalancedSVM
from learning.strategies import (Active, Closest, Explore, Query, QueryStrategy, Random,
                                 StrategyRegistry, cohen_kappa)

BUILTINS = {"active": Active, "closest": Closest, "random": Random, "explore": Explore}
GRID = np.linspace(-1.0, 1.0, 41)[:, None]            # 1-D candidates, 0.05 apart


class Threshold:
    """A stand-in classifier: decision x₀ − t (success right of t)."""

    def __init__(self, t):
        self.t = t

    def decision_function(self, X):
        return np.asarray(X, float)[:, 0] - self.t


def _query(model=None, counts=(0, 0), earlier=None, features=GRID, seed=0, **kw):
    return Query(features, np.random.default_rng(seed), model, counts, earlier=earlier, **kw)


# --- the registry -------------------------------------------------------------------------

def test_registry_lists_the_four_builtins_from_homeskills():
    """Discovery finds active, closest, random and explore, all from the homeskills package."""
    registry = StrategyRegistry.discover()
    assert set(BUILTINS) <= set(registry.names())
    for name, cls in BUILTINS.items():
        assert registry.get(name) is cls
        assert registry.source(name).distribution == "homeskills"
    assert not [b for b in registry.broken if b.name in BUILTINS]


def test_an_unknown_strategy_is_a_clear_error():
    """An unknown name raises PluginError with a did-you-mean and the registered names."""
    registry = StrategyRegistry.discover()
    with pytest.raises(PluginError, match=r"no query strategy named 'activ' — did you mean "
                                          r"'active'\?.*registered: .*active, closest"):
        registry.get("activ")


def test_create_passes_settings_and_checks_them():
    """create() builds an instance with its keyword settings; bad settings are ValueErrors."""
    registry = StrategyRegistry.discover()
    explore = registry.create("explore", spacing=0.02)
    assert isinstance(explore, Explore) and explore.spacing == 0.02
    active = registry.create("active", stop="stable", min_per_class=2)
    assert (active.stop, active.min_per_class) == ("stable", 2)
    with pytest.raises(ValueError, match="'stop' parameter of Active must be one of"):
        registry.create("active", stop="never")
    with pytest.raises(ValueError, match="'spacing' parameter of Explore must be >= 0"):
        Explore(spacing=-0.01)


def test_a_registry_checks_the_strategy_contract():
    """A proper QueryStrategy subclass registers; a class that is not one is reported broken."""

    class Leftmost(QueryStrategy):
        name = "leftmost"

        def select(self, query):
            from learning.active import Pick
            return Pick(int(np.argmin(query.features[:, 0])), False, "leftmost")

    class NotAStrategy:
        name = "bogus"

    registry = StrategyRegistry.from_objects([Leftmost, NotAStrategy])
    assert registry.names() == ["leftmost"]
    assert registry.create("leftmost").select(_query()).index == 0
    assert "a subclass of learning.strategies.QueryStrategy" in str(registry.broken[0])


def test_make_strategy_uses_the_run_settings():
    """The executive's Active gets the settings' stop rule and minimum (the prior minimum when
    borrowing), Explore the settings' spacing; strategy_options override them."""
    settings = Settings(stop_rule="stable", min_per_class=4, prior_min_per_class=1,
                        stable_labels=2, explore_spacing=0.03)
    own = make_strategy("active", settings)
    assert (own.stop, own.min_per_class, own.stable_labels) == ("stable", 4, 2)
    assert make_strategy("active", settings, borrowed=True).min_per_class == 1
    assert make_strategy("explore", settings).spacing == 0.03
    settings.strategy_options = {"explore": {"spacing": 0.01}}
    assert make_strategy("explore", settings).spacing == 0.01


# --- the baselines ------------------------------------------------------------------------

def test_random_is_reproducible_with_the_same_seed():
    """Random picks the same candidate for the same seed, and differs across seeds."""
    picks = [Random().select(_query(seed=s)).index for s in range(12)]
    assert picks == [Random().select(_query(seed=s)).index for s in range(12)]
    assert len(set(picks)) > 3 and all(0 <= i < len(GRID) for i in picks)


def test_closest_takes_the_smallest_margin_and_never_converges():
    """Closest picks the candidate nearest the boundary even when all are far from it."""
    pick = Closest().select(_query(Threshold(0.33), counts=(50, 50)))
    assert pick.index == int(np.argmin(np.abs(GRID[:, 0] - 0.33))) and not pick.converged
    assert pick.margin == pytest.approx(abs(GRID[pick.index, 0] - 0.33))


def test_every_strategy_returns_no_pick_for_no_candidates():
    """With no candidates left no strategy picks or converges."""
    empty = np.zeros((0, 1))
    for strategy in (Active(), Active(stop="stable"), Closest(), Random(), Explore()):
        pick = strategy.select(_query(Threshold(0.0), counts=(9, 9), features=empty))
        assert pick.index is None and not pick.converged, strategy


# --- Explore ------------------------------------------------------------------------------

def test_explore_never_picks_within_spacing_of_a_tried_point():
    """For many seeds, the pick lies at least `spacing` from every tried point, and the picks
    are not all the same."""
    rng = np.random.default_rng(0)
    positions = rng.uniform(-0.03, 0.03, (300, 3))
    tried = rng.uniform(-0.03, 0.03, (12, 3))
    gaps = np.min(np.linalg.norm(positions[:, None] - tried[None], axis=2), axis=1)
    assert (gaps < 0.015).sum() > 50            # many candidates are too close
    picks = []
    for seed in range(30):
        q = Query(positions, np.random.default_rng(seed), positions=positions, tried=tried)
        pick = Explore(spacing=0.015).select(q)
        assert gaps[pick.index] >= 0.015
        picks.append(pick.index)
    assert len(set(picks)) > 5
    again = Query(positions, np.random.default_rng(3), positions=positions, tried=tried)
    assert Explore(spacing=0.015).select(again).index == picks[3]


def test_explore_takes_the_farthest_when_every_candidate_is_too_close():
    """When all candidates lie within spacing of a tried point, the farthest one is taken."""
    positions = np.array([[0.0, 0.0, 0.0], [0.004, 0.0, 0.0], [0.009, 0.0, 0.0],
                          [0.002, 0.0, 0.0]])
    q = Query(positions, np.random.default_rng(0), positions=positions,
              tried=np.array([[-0.001, 0.0, 0.0]]))
    pick = Explore(spacing=0.015).select(q)
    assert pick.index == 2 and "farthest" in pick.reason


def test_explore_with_a_classifier_asks_it_among_the_far_candidates():
    """With a (borrowed) classifier, Explore takes the candidate closest to its boundary among
    those away from tried points, not a closer-to-boundary one next to a tried point."""
    positions = np.array([[x, 0.0, 0.0] for x in (0.0, 0.02, 0.04, 0.06)])
    features = np.array([[0.01], [0.3], [0.2], [0.9]])    # candidate 0 is nearest the boundary
    q = Query(features, np.random.default_rng(0), Threshold(0.0), positions=positions,
              tried=np.array([[0.001, 0.0, 0.0]]))
    assert Explore(spacing=0.015).select(q).index == 2


def test_explore_lacking_successes_takes_the_predicted_success_farthest_from_the_tries():
    """With seek_success (a skill that borrows), more failures than successes and every far
    candidate predicted to fail (the tried points cover the predicted success region): the
    predicted success farthest from the tried points is taken, not another likely miss. With as
    many successes as failures, or without seek_success, the boundary rule stands."""
    positions = np.array([[x, 0.0, 0.0] for x in (0.0, 0.008, 0.012, 0.05, 0.08)])
    features = np.array([[0.5], [0.4], [0.3], [-0.1], [-0.6]])   # 0–2 predicted to succeed
    tried = np.array([[0.001, 0.0, 0.0]])                        # next to candidate 0
    lacking = Query(features, np.random.default_rng(0), Threshold(0.0), counts=(6, 1),
                    positions=positions, tried=tried)
    pick = Explore(spacing=0.015, seek_success=True).select(lacking)
    assert pick.index == 2 and "predicted success farthest" in pick.reason
    assert Explore(spacing=0.015).select(lacking).index == 3      # closest to the boundary
    balanced = Query(features, np.random.default_rng(0), Threshold(0.0), counts=(1, 1),
                     positions=positions, tried=tried)
    assert Explore(spacing=0.015, seek_success=True).select(balanced).index == 3


def test_explore_seeks_success_only_for_a_skill_that_borrows():
    """make_strategy turns seek_success on exactly when the classifier borrows."""
    from executive.querying import make_strategy
    from executive.settings import Settings
    assert make_strategy("explore", Settings(), borrowed=True).seek_success
    assert not make_strategy("explore", Settings(), borrowed=False).seek_success


# --- Active ---------------------------------------------------------------------------------

def test_active_without_a_classifier_picks_at_random_like_random():
    """Before a success and a failure exist, Active picks as Random would with the same seed."""
    for seed in range(5):
        assert Active(stop="stable").select(_query(seed=seed)).index == \
            Random().select(_query(seed=seed)).index


def test_stable_does_not_converge_before_min_per_class_labels_of_each_class():
    """Even when the earlier classifier agrees exactly, too few labels of a class keep learning
    going (at the candidate nearest the boundary)."""
    same = Threshold(0.12)
    for counts in ((4, 20 - 1), (5, 4), (0, 0)):
        pick = Active(stop="stable", min_per_class=5).select(
            _query(same, counts, earlier=lambda k: same))
        assert not pick.converged and pick.index == int(np.argmin(np.abs(GRID[:, 0] - 0.12)))


def test_stable_converges_once_the_earlier_classifier_predicts_the_same():
    """With enough labels, Active(stable) converges when the classifier of k labels ago agrees
    (κ ≥ stable_kappa) and asks for the k it was called with; it goes on when they disagree."""
    asked = []

    def earlier(k):
        asked.append(k)
        return Threshold(0.0)

    pick = Active(stop="stable", stable_labels=4).select(_query(Threshold(0.01), (5, 5),
                                                                earlier=earlier))
    assert pick.converged and pick.index is None and asked == [4]
    moved = Active(stop="stable").select(_query(Threshold(0.01), (5, 5),
                                                earlier=lambda k: Threshold(0.5)))
    assert not moved.converged and moved.index == 20


def test_stable_kappa_threshold_decides_a_small_change():
    """One of 41 predictions changed: κ ≈ 0.95 converges at stable_kappa 0.9, not at 0.99."""
    now, before = Threshold(0.01), Threshold(0.07)
    kappa = cohen_kappa(GRID[:, 0] > 0.01, GRID[:, 0] > 0.07)
    assert 0.9 < kappa < 0.99
    assert Active(stop="stable", stable_kappa=0.9).select(
        _query(now, (6, 6), earlier=lambda k: before)).converged
    assert not Active(stop="stable", stable_kappa=0.99).select(
        _query(now, (6, 6), earlier=lambda k: before)).converged


def test_stable_without_an_earlier_classifier_does_not_converge():
    """No earlier classifier (unknown, or lacking a class) means no evidence of stability."""
    for earlier in (None, lambda k: None):
        pick = Active(stop="stable").select(_query(Threshold(0.0), (9, 9), earlier=earlier))
        assert not pick.converged and pick.index is not None


def test_stable_lets_a_skill_that_rarely_fails_converge():
    """4·min_per_class successes and one failure, everything predicted to succeed: converged;
    one success fewer, or refusing one-sided predictions of failures only, keeps learning."""
    everywhere = Threshold(-5.0)
    stable = Active(stop="stable", min_per_class=5)
    assert stable.select(_query(everywhere, (1, 20), earlier=lambda k: everywhere)).converged
    assert not stable.select(_query(everywhere, (1, 19), earlier=lambda k: everywhere)).converged
    # many of both classes but only successes predicted: one-sided, refused ...
    assert not stable.select(_query(everywhere, (6, 6), earlier=lambda k: everywhere)).converged
    # ... unless refusing is switched off
    assert Active(stop="stable", refuse_one_sided=False).select(
        _query(everywhere, (6, 6), earlier=lambda k: everywhere)).converged
    # failures predicted everywhere never converge, however many successes
    nowhere = Threshold(5.0)
    assert not stable.select(_query(nowhere, (1, 40), earlier=lambda k: nowhere)).converged


def test_stable_marks_the_min_per_class_override_as_guarded():
    """When the stable rule would stop but a class has too few labels, Pick.guarded says so."""
    same = Threshold(0.12)
    pick = Active(stop="stable", min_per_class=5).select(_query(same, (2, 9),
                                                                earlier=lambda k: same))
    assert not pick.converged and pick.guarded


def _fitted_svm():
    x = np.r_[np.linspace(-1.0, -0.2, 9), np.linspace(0.2, 1.0, 9)][:, None]
    y = (x[:, 0] > 0).astype(int)
    return BalancedSVM(C=100.0, gamma=2.0).fit(x, y)


def test_support_margin_converges_when_nothing_is_closer_than_the_support_vectors():
    """The paper's rule: a candidate inside the margin is picked; with only candidates outside
    it, Active converges — unless a class has fewer than min_per_class labels (guarded)."""
    svm = _fitted_svm()
    inside = np.array([[0.9], [0.03], [-0.7]])
    pick = Active(stop="support_margin").select(_query(svm, (9, 9), features=inside))
    assert pick.index == 1 and not pick.converged
    outside = np.array([[0.9], [-0.8], [-0.95], [1.0]])
    assert np.abs(svm.decision_function(outside)).min() >= svm.support_margin()
    done = Active(stop="support_margin").select(_query(svm, (9, 9), features=outside))
    assert done.converged and done.index is None
    guarded = Active(stop="support_margin", min_per_class=10).select(
        _query(svm, (9, 9), features=outside))
    assert not guarded.converged and guarded.guarded and guarded.index is not None
