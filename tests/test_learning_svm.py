"""Tests of the class-balanced RBF SVM."""
import numpy as np
import pytest
from sklearn.base import clone
from sklearn.svm import SVC

from learning import BalancedSVM, OneClassError
from homeskills.errors import HomeskillsError


def _imbalanced(n=400, seed=0):
    """About 6 % positives around (1, 0), with 25 % label noise inside that region."""
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(n, 2))
    y = ((np.hypot(X[:, 0] - 1.0, X[:, 1]) < 0.5) & (rng.random(n) > 0.25)).astype(int)
    return X, y


def test_class_weight_arithmetic():
    """C− = C and C+ = C · n_neg / n_pos, and the fit equals SVC with those weights."""
    X, y = _imbalanced()
    n_pos, n_neg = int(y.sum()), int((1 - y).sum())
    svm = BalancedSVM(C=2.0, gamma=0.5).fit(X, y)
    assert svm.C_neg_ == 2.0 and svm.C_pos_ == pytest.approx(2.0 * n_neg / n_pos)
    assert svm.class_counts_ == (n_neg, n_pos)
    ref = SVC(C=2.0, gamma=0.5, class_weight={0: 1.0, 1: n_neg / n_pos}).fit(X, y)
    assert np.allclose(svm.decision_function(X), ref.decision_function(X), atol=1e-6)


def test_balancing_recovers_the_rare_class():
    """On a 5 %-positive problem the balanced SVM finds more positives than an unweighted one."""
    X, y = _imbalanced()
    Xt, yt = _imbalanced(2000, seed=1)
    balanced = BalancedSVM(C=1.0, gamma=0.5).fit(X, y).predict(Xt)
    plain = SVC(C=1.0, gamma=0.5).fit(X, y).predict(Xt)
    recall = lambda p: (p[yt == 1] == 1).mean()  # noqa: E731
    assert recall(balanced) > recall(plain) + 0.1
    assert recall(balanced) > 0.6


def test_two_examples_are_enough():
    """One success and one failure give a model that separates them; support_ indexes them."""
    svm = BalancedSVM().fit(np.array([[0.0, 0.0], [1.0, 1.0]]), np.array([0, 1]))
    assert svm.predict(np.array([[0.0, 0.0], [1.0, 1.0]])).tolist() == [0, 1]
    assert sorted(svm.support_.tolist()) == [0, 1] and svm.n_support_.tolist() == [1, 1]


def test_one_class_and_bad_parameters_are_clear_errors():
    """One class raises OneClassError (a ValueError and HomeskillsError); bad γ names itself."""
    with pytest.raises(OneClassError, match="1 failures and 0 successes|3 failures and 0") as e:
        BalancedSVM().fit(np.zeros((3, 2)), np.zeros(3))
    assert isinstance(e.value, ValueError) and isinstance(e.value, HomeskillsError)
    with pytest.raises(ValueError, match="The 'gamma' parameter of BalancedSVM must be > 0"):
        BalancedSVM(gamma=-1).fit(np.zeros((2, 2)), np.array([0, 1]))
    with pytest.raises(ValueError, match="labels must be 0"):
        BalancedSVM().fit(np.zeros((2, 2)), np.array([-1, 1]))


def test_is_a_scikit_learn_estimator():
    """get_params/clone work and predict agrees with the sign of decision_function."""
    X, y = _imbalanced()
    svm = clone(BalancedSVM(C=3.0, gamma=0.2))
    assert svm.get_params() == {"C": 3.0, "gamma": 0.2, "tol": 1e-3}
    svm.fit(X, y)
    assert np.array_equal(svm.predict(X), (svm.decision_function(X) > 0).astype(int))
    assert 0.0 <= svm.score(X, y) <= 1.0
