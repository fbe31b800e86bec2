"""Tests of the PCA basis: projection, options, determinism and array round trip."""
import numpy as np
import pytest

from learning import PCABasis


def _low_rank(n=200, d=300, rank=5, seed=0):
    rng = np.random.default_rng(seed)
    return rng.normal(size=(n, rank)) @ rng.normal(size=(rank, d)) * 3 + rng.normal(
        size=(n, d)) * 0.01 + 7.0


def test_projection_captures_a_low_rank_signal():
    """Five components reconstruct rank-5 data, with variances in decreasing order."""
    X = _low_rank()
    basis = PCABasis(5).fit(X)
    Z = basis.transform(X)
    reconstructed = Z @ basis.components_ + basis.mean_
    assert Z.shape == (200, 5)
    assert np.abs(reconstructed - X).max() < 0.1
    assert np.all(np.diff(basis.explained_variance_) <= 0)
    assert np.allclose(Z.mean(axis=0), 0, atol=1e-6 * np.abs(Z).max())


def test_same_data_same_basis_and_array_round_trip():
    """Fitting twice gives the same basis; to_arrays/from_arrays transforms identically."""
    X = _low_rank(seed=1)
    a, b = PCABasis(8).fit(X), PCABasis(8).fit(X)
    assert np.array_equal(a.components_, b.components_)
    restored = PCABasis.from_arrays({k: v.copy() for k, v in a.to_arrays().items()})
    assert np.allclose(restored.transform(X), a.transform(X), rtol=1e-6, atol=1e-6)


def test_standardize_and_scale_output_options():
    """scale_output puts fitted projections in [-1, 1]; standardize survives the round trip."""
    X = _low_rank(seed=2) * np.linspace(0.1, 10, 300)
    basis = PCABasis(6, standardize=True, scale_output=True).fit(X)
    Z = basis.transform(X)
    assert np.abs(Z).max() <= 1 + 1e-4 and np.allclose(np.abs(Z).max(axis=0), 1, atol=1e-4)
    restored = PCABasis.from_arrays(basis.to_arrays())
    assert restored.standardize and restored.scale_output
    assert np.allclose(restored.transform(X), Z, atol=1e-6)


def test_fewer_samples_than_components():
    """With 10 samples a 50-component basis keeps 9 components; wrong widths are refused."""
    basis = PCABasis(50).fit(np.random.default_rng(3).normal(size=(10, 40)))
    assert basis.n_components_ == 9
    with pytest.raises(ValueError, match="expects 40 features"):
        basis.transform(np.zeros((2, 41)))
