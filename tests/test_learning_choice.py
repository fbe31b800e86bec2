"""Tests of the execution-time point choice by kernel density mode."""
import numpy as np

from learning import choose_point


def test_mode_of_a_bimodal_set_is_in_the_larger_cluster():
    """Of two positive clusters the denser one wins, at a point near its centre."""
    rng = np.random.default_rng(0)
    big = rng.normal([0, 0, 0], 0.01, (80, 3))
    small = rng.normal([0.2, 0, 0], 0.01, (40, 3))
    negatives = rng.normal([0.1, 0.3, 0], 0.05, (200, 3))
    points = np.vstack([small, big, negatives])
    decision = np.r_[np.full(120, 0.5), np.full(200, -1.0)]
    decision[0] = 3.0                      # the best score alone must not decide
    i, reason = choose_point(points, decision)
    assert 40 <= i < 120 and np.linalg.norm(points[i]) < 0.012
    assert "density mode of 120 positive" in reason


def test_no_positive_takes_the_largest_decision():
    """Without positive candidates the largest decision value is chosen and the reason says so."""
    decision = np.array([-0.9, -0.1, -0.5])
    i, reason = choose_point(np.zeros((3, 3)) + np.arange(3)[:, None], decision)
    assert i == 1 and "no candidate predicted to succeed" in reason


def test_few_positives_are_handled():
    """One to three positives (too few for a 3-D KDE) give the largest decision, no crash."""
    rng = np.random.default_rng(1)
    points = rng.normal(size=(10, 3))
    for n in (1, 2, 3):
        decision = -np.ones(10)
        decision[:n] = np.arange(1, n + 1) * 0.1
        i, reason = choose_point(points, decision)
        assert i == n - 1
        assert reason == ("1 positive candidates at one point: taking it" if n == 1 else
                          f"only {n} positive candidates (too few for a density estimate): "
                          f"taking the largest decision value {n * 0.1:.3f}")


def test_planar_positives_use_a_lower_dimensional_kde():
    """Positives exactly on a wall plane (singular 3-D covariance) still give their mode."""
    rng = np.random.default_rng(2)
    yz = np.vstack([rng.normal([0, 0], 0.01, (60, 2)), rng.normal([0.2, 0.1], 0.01, (20, 2))])
    points = np.c_[np.full(80, 1.5), yz]
    i, reason = choose_point(points, np.ones(80))
    assert i < 60 and "2-D KDE" in reason
    same = np.tile([1.0, 2.0, 3.0], (5, 1))
    assert choose_point(same, np.ones(5))[0] in range(5)


def test_decision_weights_move_the_mode_into_the_region():
    """Sampled densest at one edge, the plain mode sits there; weighting by decision centres it."""
    rng = np.random.default_rng(3)
    z = -0.01 - 0.02 * rng.power(0.3, 400)             # band z in [-0.03, -0.01], dense at -0.01
    points = np.c_[np.zeros(400), rng.uniform(-0.012, 0.012, 400), z]
    decision = 1.0 - np.abs(z + 0.02) / 0.01 * 0.9     # highest at the band's centre line
    plain, _ = choose_point(points, decision)
    weighted, reason = choose_point(points, decision, weights="decision")
    assert abs(points[weighted, 2] + 0.02) < abs(points[plain, 2] + 0.02)
    assert abs(points[weighted, 2] + 0.02) < 0.005 and "weighted by decision" in reason
