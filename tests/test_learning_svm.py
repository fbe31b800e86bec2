"""Tests of the class-balanced RBF SVM."""
import numpy as np
import pytest
from sklearn.base import clone
from sklearn.svm import SVC
from sklearn.utils.estimator_checks import parametrize_with_checks

from learning import BalancedSVM, OneClassError
from homeskills.errors import HomeskillsError


def _imbalanced(n=400, seed=0):
    """About 6 % positives around (1, 0), with 25 % label noise inside that region."""
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(n, 2))
    y = ((np.hypot(X[:, 0] - 1.0, X[:, 1]) < 0.5) & (rng.random(n) > 0.25)).astype(int)
    return X, y


def test_class_weight_arithmetic():
    """C− = C and C+ = C · n_neg / n_pos; the numpy decision path equals the fitted SVC's, and
    an SVC fitted with those class weights agrees to the solver's tolerance."""
    X, y = _imbalanced()
    n_pos, n_neg = int(y.sum()), int((1 - y).sum())
    svm = BalancedSVM(C=2.0, gamma=0.5).fit(X, y)
    assert svm.C_neg_ == 2.0 and svm.C_pos_ == pytest.approx(2.0 * n_neg / n_pos)
    assert svm.class_counts_ == (n_neg, n_pos)
    assert np.allclose(svm.decision_function(X), svm.svc_.decision_function(X), atol=1e-9)
    # the same problem, examples in the caller's order: libsvm stops within tol = 1e-3
    ref = SVC(C=2.0, gamma=0.5, class_weight={0: 1.0, 1: n_neg / n_pos}).fit(X, y)
    assert np.allclose(svm.decision_function(X), ref.decision_function(X), atol=1e-2)
    assert np.array_equal(svm.predict(X), ref.predict(X))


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
    """One class raises OneClassError (a ValueError and HomeskillsError) naming the label; bad
    γ names itself; three classes are refused as not binary."""
    with pytest.raises(OneClassError, match="got one class: every example with weight > 0 "
                                            "has label 0") as e:
        BalancedSVM().fit(np.zeros((3, 2)), np.zeros(3, int))
    assert isinstance(e.value, ValueError) and isinstance(e.value, HomeskillsError)
    with pytest.raises(ValueError, match="The 'gamma' parameter of BalancedSVM must be > 0"):
        BalancedSVM(gamma=-1).fit(np.zeros((2, 2)), np.array([0, 1]))
    with pytest.raises(ValueError, match=r"Only binary classification is supported.*3 classes"):
        BalancedSVM().fit(np.arange(6.0).reshape(3, 2), np.array([0, 1, 2]))


def test_zero_weights_leave_one_class_is_a_one_class_error():
    """Examples with weight 0 do not count: if only one class keeps weight, OneClassError."""
    X, y = np.arange(8.0).reshape(4, 2), np.array([0, 1, 0, 1])
    with pytest.raises(OneClassError, match="has label 1"):
        BalancedSVM().fit(X, y, sample_weight=[0, 1, 0, 2])
    with pytest.raises(ValueError, match="sample_weight is zero for every example"):
        BalancedSVM().fit(X, y, sample_weight=np.zeros(4))
    with pytest.raises(ValueError, match=r"sample_weight must have shape \(4,\)"):
        BalancedSVM().fit(X, y, sample_weight=[1, 1])
    with pytest.raises(ValueError, match="finite weights >= 0"):
        BalancedSVM().fit(X, y, sample_weight=[1, -1, 1, 1])


def test_any_two_labels_map_to_failure_and_success():
    """classes_ is sorted and the larger label is success: {-1, 1}, {3, 7} and strings fit the
    same model as {0, 1}, and predict answers in the caller's labels."""
    X, y = _imbalanced(120)
    base = BalancedSVM(gamma=0.5).fit(X, y)
    for failure, success in ((-1, 1), (3, 7), ("fail", "success")):
        labels = np.where(y == 1, success, failure)
        svm = BalancedSVM(gamma=0.5).fit(X, labels)
        assert svm.classes_.tolist() == [failure, success]
        assert np.allclose(svm.decision_function(X), base.decision_function(X))
        assert np.array_equal(svm.predict(X), np.where(base.predict(X) == 1, success, failure))


def test_sample_weight_is_repetition_and_balances_by_weighted_counts():
    """Weight k fits exactly like k copies, weight 0 like leaving the example out; the success
    cost uses the weighted class totals: C+ = C · W_neg / W_pos."""
    X, y = _imbalanced(150, seed=3)
    w = np.random.default_rng(4).integers(0, 4, len(y))
    weighted = BalancedSVM(C=1.5, gamma="scale").fit(X, y, sample_weight=w)
    copies = BalancedSVM(C=1.5, gamma="scale").fit(np.repeat(X, w, axis=0), np.repeat(y, w))
    Xt = _imbalanced(50, seed=5)[0]
    assert np.allclose(weighted.decision_function(Xt), copies.decision_function(Xt),
                       rtol=1e-9, atol=1e-12)
    w_neg, w_pos = float(w[y == 0].sum()), float(w[y == 1].sum())
    assert weighted.weighted_counts_ == (w_neg, w_pos)
    assert weighted.C_pos_ == pytest.approx(1.5 * w_neg / w_pos)
    assert weighted.class_counts_ == (int(np.sum((y == 0) & (w > 0))), int(np.sum((y == 1) & (w > 0))))
    assert np.all(w[weighted.support_] > 0)      # support_ indexes the caller's rows


def test_fit_is_the_same_whatever_the_example_order():
    """Shuffling the training examples gives the same decision values (same seed or not)."""
    X, y = _imbalanced(150, seed=6)
    order = np.random.default_rng(7).permutation(len(y))
    a = BalancedSVM(gamma=0.5).fit(X, y).decision_function(X)
    b = BalancedSVM(gamma=0.5).fit(X[order], y[order]).decision_function(X)
    assert np.array_equal(a, b)


def test_nan_features_are_refused_with_a_clear_error():
    """NaN in predict or decision_function raises ValueError naming the NaN, never a silent 0."""
    svm = BalancedSVM().fit(np.array([[0.0, 0.0], [1.0, 1.0]]), np.array([0, 1]))
    for method in (svm.predict, svm.decision_function):
        with pytest.raises(ValueError, match="Input X contains NaN"):
            method(np.array([[np.nan, 0.0]]))
    with pytest.raises(ValueError, match="BalancedSVM is expecting 2 features"):
        svm.predict(np.zeros((1, 3)))


def test_is_a_scikit_learn_estimator():
    """get_params/clone work and predict agrees with the sign of decision_function."""
    X, y = _imbalanced()
    svm = clone(BalancedSVM(C=3.0, gamma=0.2))
    assert svm.get_params() == {"C": 3.0, "gamma": 0.2, "tol": 1e-3}
    svm.fit(X, y)
    assert np.array_equal(svm.predict(X), (svm.decision_function(X) > 0).astype(int))
    assert 0.0 <= svm.score(X, y) <= 1.0


@parametrize_with_checks([BalancedSVM()])
def test_scikit_learn_estimator_checks(estimator, check):
    """scikit-learn's own estimator checks (binary-only classifier, dense input) all pass."""
    check(estimator)


def test_success_rate_is_the_kernel_weighted_frequency_of_the_examples():
    """Where the examples agree the rate follows them; where they disagree (the same place
    failed and succeeded) it stays near ½ although the decision value is confidently
    positive there; far from every example it is the prior's ½; weights count as copies."""
    X = np.array([[0.0, 0.0]] * 4 + [[0.1, 0.0]] * 2 + [[3.0, 0.0]] * 3 + [[-3.0, 0.0]] * 6)
    y = np.array([1, 1, 0, 0, 1, 0] + [1] * 3 + [0] * 6)
    svm = BalancedSVM(gamma=1.0).fit(X, y)
    rate = svm.success_rate(np.array([[0.05, 0.0], [3.0, 0.0], [-3.0, 0.0], [0.0, 40.0]]))
    assert abs(rate[0] - 0.5) < 0.05
    assert rate[1] > 0.75 and rate[2] < 0.15 and abs(rate[3] - 0.5) < 1e-9
    more = BalancedSVM(gamma=1.0).fit(X, y, sample_weight=np.r_[[3.0, 3.0], np.ones(13)])
    assert more.success_rate(np.array([[0.05, 0.0]]))[0] > rate[0] + 0.1


def test_success_rate_prior_decides_where_no_example_is():
    """prior=(1, 0): a place far from every example counts as a success; a bad prior is a
    ValueError."""
    X = np.array([[0.0, 0.0], [3.0, 0.0]])
    svm = BalancedSVM(gamma=1.0).fit(X, np.array([0, 1]))
    far = np.array([[0.0, 40.0]])
    assert svm.success_rate(far, prior=(1.0, 0.0))[0] == pytest.approx(1.0)
    assert svm.success_rate(np.array([[0.0, 0.0]]), prior=(1.0, 0.0))[0] == pytest.approx(0.5, abs=1e-3)
    with pytest.raises(ValueError, match="pseudo-counts"):
        svm.success_rate(far, prior=(0.0, 0.0))
