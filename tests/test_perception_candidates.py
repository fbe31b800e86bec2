"""Tests of candidate sampling with a Gaussian prior, without replacement."""
import numpy as np
import pytest

from perception.errors import PerceptionError
from perception import RegisteredCloud, sample_candidates


def _dense_cloud(n=200_000, seed=0):
    pts = np.random.default_rng(seed).uniform(-0.3, 0.3, (n, 3))
    return RegisteredCloud(pts, np.zeros((n, 2), dtype=int))


def test_sample_statistics_follow_the_prior():
    """Sampled points have the prior's mean and per-axis standard deviation."""
    ref, sigma = np.array([0.05, -0.02, 0.01]), np.array([0.04, 0.02, 0.01])
    # dense enough (± 5 sigma box) that drawing without replacement barely depletes the centre
    pts = ref + np.random.default_rng(0).uniform(-5, 5, (200_000, 3)) * sigma
    cloud = RegisteredCloud(pts, np.zeros((len(pts), 2), dtype=int))
    idx = sample_candidates(cloud, ref, sigma, 300, np.random.default_rng(1))
    p = cloud.points[idx]
    assert np.all(np.abs(p.mean(axis=0) - ref) < 4 * sigma / np.sqrt(len(p)))
    assert np.allclose(p.std(axis=0), sigma, rtol=0.15)


def test_sampling_is_without_replacement_and_seeded():
    """Indices are distinct, and the same seed gives the same draw; another seed does not."""
    cloud = _dense_cloud(20_000)
    a = sample_candidates(cloud, np.zeros(3), (0.05, 0.05, 0.05), 3000, np.random.default_rng(7))
    b = sample_candidates(cloud, np.zeros(3), (0.05, 0.05, 0.05), 3000, np.random.default_rng(7))
    c = sample_candidates(cloud, np.zeros(3), (0.05, 0.05, 0.05), 3000, np.random.default_rng(8))
    assert len(a) == 3000 and len(np.unique(a)) == 3000
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_small_cloud_gives_fewer_candidates():
    """Asking for more candidates than usable points returns every usable point once."""
    pts = np.array([[0, 0, 0], [0.01, 0, 0], [0.02, 0, 0], [5.0, 0, 0]])
    cloud = RegisteredCloud(pts, np.zeros((4, 2), dtype=int))
    idx = sample_candidates(cloud, np.zeros(3), (0.04, 0.04, 0.04), 100, np.random.default_rng(0))
    assert sorted(idx.tolist()) == [0, 1, 2]


def test_reference_outside_the_cloud_raises():
    """A reference far from every point raises PerceptionError that names the reference."""
    with pytest.raises(PerceptionError, match=r"reference \[3.0, 0.0, 0.0\]"):
        sample_candidates(_dense_cloud(1000), np.array([3.0, 0, 0]), (0.04, 0.04, 0.04), 10,
                          np.random.default_rng(0))
