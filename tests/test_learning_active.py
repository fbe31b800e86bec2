"""Tests of active-learning selection: Schohn–Cohn pick, stop rule, guard, baselines."""
import numpy as np
import pytest
from sklearn.metrics import balanced_accuracy_score

from learning import BalancedSVM, Pick, UnknownStrategyError, select


class _ScriptedSVM:
    """Stands in for a fitted SVM with fixed decision values."""

    def __init__(self, decisions, sv_margin, counts=(5, 5)):
        self.decisions, self.sv_margin = np.asarray(decisions), sv_margin
        self.class_counts_ = counts

    def decision_function(self, X):
        return self.decisions[np.asarray(X, dtype=int).ravel()]

    def support_margin(self):
        return self.sv_margin


_X = np.arange(4).reshape(-1, 1)


def test_active_picks_closest_below_support_margin():
    """'active' takes the smallest |decision| when it is below the support vectors' margin."""
    pick = select("active", _ScriptedSVM([0.9, -0.2, 0.5, -0.7], 0.3), _X,
                  np.random.default_rng(0))
    assert pick.index == 1 and not pick.converged and pick.margin == pytest.approx(0.2)


def test_active_converges_when_nothing_is_closer_than_the_support_vectors():
    """No candidate closer than the support vectors → converged, no index."""
    pick = select("active", _ScriptedSVM([0.9, -0.4, 0.5, -0.7], 0.3), _X,
                  np.random.default_rng(0))
    assert pick.index is None and pick.converged and "converged" in pick.reason


def test_guard_blocks_premature_convergence():
    """With too few labels of a class the stop rule is overridden by the closest pick."""
    svm = _ScriptedSVM([0.9, -0.4, 0.5, -0.7], 0.3, counts=(12, 1))
    pick = select("active", svm, _X, np.random.default_rng(0), min_per_class=3)
    assert pick.index == 1 and not pick.converged and pick.guarded
    assert "1 successes" in pick.reason
    ok = select("active", svm, _X, np.random.default_rng(0), labelled_counts=(12, 3),
                min_per_class=3)
    assert ok.converged and not ok.guarded
    one_sided = _ScriptedSVM([-0.9, -0.4, -0.5, -0.7], 0.3, counts=(12, 6))
    pick = select("active", one_sided, _X, np.random.default_rng(0))
    assert pick.guarded and pick.index == 1 and "only failures" in pick.reason


def test_baselines_never_converge():
    """'closest' takes the argmin even above the margin; 'random' is uniform and seeded."""
    svm = _ScriptedSVM([0.9, -0.4, 0.5, -0.7], 0.01)
    assert select("closest", svm, _X, np.random.default_rng(0)).index == 1
    picks = [select("random", svm, _X, np.random.default_rng(s)).index for s in range(200)]
    assert set(picks) == {0, 1, 2, 3}
    again = [select("random", svm, _X, np.random.default_rng(s)).index for s in range(200)]
    assert picks == again


def test_edge_cases():
    """No model → random pick; no candidates → no pick; unknown strategy → clear error."""
    assert select("active", None, _X, np.random.default_rng(0)).index in range(4)
    assert select("active", None, _X[:0], np.random.default_rng(0)) == Pick(
        None, False, "no unlabelled candidates left")
    with pytest.raises(UnknownStrategyError, match="expected one of active, closest, random"):
        select("greedy", None, _X, np.random.default_rng(0))


def _toy(n, rng):
    X = rng.uniform(-1, 1, (n, 2))
    return X, (np.hypot(X[:, 0] - 0.3, X[:, 1] - 0.2) < 0.3).astype(int)   # ~7 % positive


def _learn(strategy, seed, budget=150, C=10.0, gamma=4.0, **guards):
    """Label from a 1,000-candidate pool; return the balanced-accuracy curve, picks, guards."""
    rng = np.random.default_rng(seed)
    X, y = _toy(1000, rng)
    X_test, y_test = _toy(3000, np.random.default_rng(1000 + seed))
    labelled = [int(np.flatnonzero(y == 1)[0]), int(np.flatnonzero(y == 0)[0])]
    curve, guarded = [], 0
    while len(labelled) < budget:
        svm = BalancedSVM(C=C, gamma=gamma).fit(X[labelled], y[labelled])
        curve.append(balanced_accuracy_score(y_test, svm.predict(X_test)))
        pool = np.setdiff1d(np.arange(len(X)), labelled)
        pick = select(strategy, svm, X[pool], rng, **guards)
        guarded += pick.guarded
        if pick.converged:
            break
        labelled.append(int(pool[pick.index]))
    return np.array(curve), labelled, guarded


def test_active_matches_random_accuracy_with_far_fewer_labels():
    """Active learning converges to the balanced accuracy random sampling needs >2× labels for."""
    seeds = range(3)
    active = [_learn("active", s) for s in seeds]
    random_curves = np.array([_learn("random", s)[0] for s in seeds])
    n_active = np.mean([len(labels) for _, labels, _ in active])
    acc_active = np.mean([curve[-1] for curve, _, _ in active])
    mean_random = random_curves.mean(axis=0)          # index i = i + 2 labels
    reached = np.flatnonzero(mean_random >= acc_active - 0.01)
    n_random = reached[0] + 2 if reached.size else np.inf
    print(f"\nactive: {n_active:.0f} labels, balanced acc {acc_active:.3f}, guarded picks "
          f"{sum(g for *_, g in active)}; random needs {n_random} labels")
    assert acc_active > 0.93
    assert n_random >= 2 * n_active
    assert all(len(labels) < 150 for _, labels, _ in active)   # each run converged


def test_same_seed_same_picks():
    """The whole active-learning loop is deterministic for a given seed."""
    assert _learn("active", 5, budget=20)[1] == _learn("active", 5, budget=20)[1]
    assert _learn("random", 5, budget=20)[1] == _learn("random", 5, budget=20)[1]


def test_guards_prevent_the_soft_margin_stopping_trap():
    """With a small C the bare stop rule quits early with a one-class model; the guards do not."""
    bare = [_learn("active", s, C=0.1, min_per_class=1, refuse_one_sided=False) for s in (0, 1)]
    guarded = [_learn("active", s, C=0.1) for s in (0, 1)]
    print("\nbare stop rule:", [(len(lab), round(c[-1], 3)) for c, lab, _ in bare],
          "guarded:", [(len(lab), round(c[-1], 3), g) for c, lab, g in guarded])
    assert all(len(lab) < 15 and c[-1] <= 0.5 for c, lab, _ in bare)
    assert all(c[-1] > 0.8 and g > 0 for c, _, g in guarded)


def test_closest_to_boundary_breaks_underflow_ties_by_order():
    """Decisions that differ by less than 1e-9 (far-field RBF underflow) tie; the first wins."""
    from learning.active import closest_to_boundary
    assert closest_to_boundary(np.array([1e-60, -1e-74, 0.5])) == 0
    assert closest_to_boundary(np.array([0.3, -1e-12, 1e-60])) == 1
    assert closest_to_boundary(np.array([0.3, -0.2, 0.25])) == 1
