"""Tests of the execution-time point choice by kernel density mode."""
import numpy as np
import pytest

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


# --- deepest_point: the positive candidate farthest from every predicted failure ------------

def _wall_grid(step=0.002, half=0.04):
    """Candidates on a wall (x = 0.6): a square grid in y, z, ``step`` apart."""
    ys, zs = np.meshgrid(np.arange(-half, half + step / 2, step),
                         np.arange(-half, half + step / 2, step))
    return np.c_[np.full(ys.size, 0.6), ys.ravel(), zs.ravel()]


def _disk(points, centre, radius):
    return np.linalg.norm(points[:, 1:] - np.asarray(centre), axis=1) <= radius


def test_deepest_point_picks_the_disk_centre_not_the_best_scored_edge():
    """On a disk of predicted success, the centre is chosen, not an edge point that has a much
    higher decision value (which the largest decision would take)."""
    from learning.choice import deepest_point
    points = _wall_grid()
    inside = _disk(points, (0.01, -0.006), 0.02)
    decision = np.where(inside, 0.4, -1.0)
    edge = int(np.flatnonzero(inside)[np.argmax(points[inside, 1])])   # the disk's +y rim
    decision[edge] = 3.0
    i, reason = deepest_point(points, decision)
    assert np.linalg.norm(points[i, 1:] - [0.01, -0.006]) < 0.0025
    assert i != edge and "deepest of" in reason and "from the nearest predicted failure" in reason


def test_deepest_point_breaks_near_ties_by_decision_value():
    """Among candidates within `tie` of the deepest depth, the largest decision wins."""
    from learning.choice import deepest_point
    points = _wall_grid()
    decision = np.where(_disk(points, (0.0, 0.0), 0.02), 0.4, -1.0)
    beside = int(np.argmin(np.linalg.norm(points[:, 1:] - [0.002, 0.0], axis=1)))
    decision[beside] = 2.0
    centre = int(np.argmin(np.linalg.norm(points[:, 1:], axis=1)))
    assert deepest_point(points, decision, tie=0.0)[0] == centre
    assert deepest_point(points, decision, tie=0.003)[0] == beside


def test_deepest_point_margin_counts_weak_positives_as_failures():
    """A large region of weak positives wins with margin 0; with margin 0.5 the deepest point of
    the smaller confident region is taken instead."""
    from learning.choice import deepest_point
    points = _wall_grid()
    weak = _disk(points, (0.015, 0.0), 0.022)
    strong = _disk(points, (-0.022, 0.0), 0.012)
    decision = np.where(strong, 1.0, np.where(weak, 0.1, -1.0))
    loose, _ = deepest_point(points, decision)
    assert np.linalg.norm(points[loose, 1:] - [0.015, 0.0]) < 0.004
    strict, _ = deepest_point(points, decision, margin=0.5)
    assert np.linalg.norm(points[strict, 1:] - [-0.022, 0.0]) < 0.003
    # a margin above every decision falls back to the predicted successes
    assert deepest_point(points, decision, margin=5.0)[0] == loose


def test_deepest_point_without_a_boundary_takes_the_density_mode_or_the_largest_decision():
    """Every candidate predicted to succeed: with ``without_boundary="mode"`` the densest
    candidate (they are sampled around where the skill worked), not the largest decision, which
    lies at the view's rim and which the default takes. No predicted success: the largest
    decision."""
    from learning.choice import deepest_point
    rng = np.random.default_rng(11)
    points = rng.normal(0.0, 0.02, (400, 3))
    decision = 0.6 + np.linalg.norm(points, axis=1) * 20.0     # largest far from the centre
    i, reason = deepest_point(points, decision, without_boundary="mode")
    assert np.linalg.norm(points[i]) < 0.012 and "every candidate predicted to succeed" in reason
    assert "density mode" in reason
    i, reason = deepest_point(points, decision)
    assert i == int(np.argmax(decision)) and "taking the largest decision value" in reason
    i, reason = deepest_point(points, -decision)
    assert i == int(np.argmax(-decision)) and "no candidate predicted to succeed" in reason
    with pytest.raises(ValueError, match="without_boundary"):
        deepest_point(points, decision, without_boundary="edge")


def test_deepest_point_needs_one_decision_per_point():
    """Mismatched lengths or no candidates are a ValueError naming both counts."""
    import pytest
    from learning.choice import deepest_point
    with pytest.raises(ValueError, match="got 4 and 3"):
        deepest_point(np.zeros((4, 3)), np.ones(3))
    with pytest.raises(ValueError, match="got 0 and 0"):
        deepest_point(np.zeros((0, 3)), np.zeros(0))


def test_deepest_point_with_a_rate_keeps_to_where_examples_succeeded_most():
    """A large region whose examples succeed half the time loses to a smaller one whose
    examples always succeed once ``rate_tolerance`` < 1; tolerance 1 is the plain choice."""
    from learning.choice import deepest_point
    points = _wall_grid()
    chancy = _disk(points, (0.015, 0.0), 0.022)
    sure = _disk(points, (-0.022, 0.0), 0.012)
    decision = np.where(chancy | sure, 1.0, -1.0)
    rate = np.where(sure, 0.8, np.where(chancy, 0.5, 0.2))
    plain, _ = deepest_point(points, decision, rate=rate, rate_tolerance=1.0)
    assert np.linalg.norm(points[plain, 1:] - [0.015, 0.0]) < 0.004
    i, reason = deepest_point(points, decision, rate=rate, rate_tolerance=0.1)
    assert np.linalg.norm(points[i, 1:] - [-0.022, 0.0]) < 0.003
    assert "succeeded most often (0.80–0.80)" in reason


def test_deepest_point_with_a_negative_rate_tolerance_keeps_the_best_rated():
    """A tolerance below 0 counts as 0: the candidates with the best rate stay eligible."""
    from learning.choice import deepest_point
    points = _wall_grid()
    sure = _disk(points, (-0.022, 0.0), 0.012)
    decision = np.where(sure | _disk(points, (0.015, 0.0), 0.022), 1.0, -1.0)
    i, _ = deepest_point(points, decision, rate=np.where(sure, 0.8, 0.5), rate_tolerance=-0.5)
    assert sure[i]


def test_still_working_keeps_the_successes_no_later_failure_contradicted():
    """A success stands until a later failure lands within the radius of it; candidates near a
    standing success are the ones kept, and an earlier failure nearby does not undo it."""
    from learning.choice import still_working
    places = np.array([[0, 0, 0.02], [0, 0, 0.021], [0, 0.02, 0.03], [0, 0.02, 0.0],
                       [0, 0.02, 0.001]])
    labels = np.array([1, 0, 1, 0, 1])    # the first success was contradicted just after it
    candidates = np.array([[0, 0, 0.018], [0, 0.02, 0.028], [0, 0.02, 0.004], [0, 0.05, 0.0]])
    assert still_working(candidates, places, labels, radius=0.005).tolist() == \
        [False, True, True, False]
    assert not still_working(candidates, places, np.zeros(5), radius=0.005).any()
    assert not still_working(candidates, places, labels, radius=0.0).any()
    assert still_working(candidates[:0], places, labels, radius=0.005).shape == (0,)


def test_deepest_point_prefers_where_it_has_worked_since():
    """With ``preferred`` candidates among the predicted successes, the deepest of those is
    taken (still measured from every predicted failure); with none of them a predicted success,
    or all of them, the choice is the plain deepest point."""
    from learning.choice import deepest_point
    points = _wall_grid()
    decision = np.where(_disk(points, (0.0, 0.0), 0.03), 0.8, -1.0)
    plain, _ = deepest_point(points, decision)
    worked = _disk(points, (0.0, 0.02), 0.006)
    i, reason = deepest_point(points, decision, preferred=worked)
    assert worked[i] and i != plain and "where it has worked since it last failed" in reason
    # the deepest of the preferred: the point of that patch nearest the region's centre
    assert np.linalg.norm(points[i, 1:] - [0.0, 0.014]) < 0.0025
    outside = _disk(points, (0.0, 0.038), 0.004) & (decision < 0)
    assert deepest_point(points, decision, preferred=outside)[0] == plain
    assert deepest_point(points, decision, preferred=np.ones(len(points), bool))[0] == plain


def test_deepest_point_measures_depth_from_the_margin_or_from_the_boundary():
    """A region whose decision exceeds the margin only in a patch on its rim (where the active
    learner's labels cluster): measured from every candidate below the margin (``"margin"``)
    the deepest point is the patch's own centre, at the region's edge; measured from the
    predicted failures (``"boundary"``) it is the patch's point deepest inside the region. With
    no predicted failure in view, ``"boundary"`` measures from the margin."""
    from learning.choice import deepest_point
    points = _wall_grid(half=0.05)
    region = _disk(points, (0.0, 0.0), 0.03)
    patch = _disk(points, (0.0, -0.024), 0.01)
    decision = np.where(region, np.where(patch, 0.9, 0.3), -1.0)
    rim, _ = deepest_point(points, decision, margin=0.5)
    deep, reason = deepest_point(points, decision, margin=0.5, depth_from="boundary")
    assert patch[rim] and patch[deep] and "cm from the nearest predicted failure" in reason
    assert np.linalg.norm(points[rim, 1:] - [0.0, -0.024]) < 0.003
    # the patch's inner edge, 1 cm nearer the region's centre than the patch's own
    assert np.linalg.norm(points[deep, 1:]) < 0.018
    no_failure = np.where(patch, 0.9, 0.3)
    assert deepest_point(points, no_failure, margin=0.5, depth_from="boundary")[0] == \
        deepest_point(points, no_failure, margin=0.5)[0]
    with pytest.raises(ValueError, match="depth_from must be 'margin' or 'boundary'"):
        deepest_point(points, decision, depth_from="edge")
