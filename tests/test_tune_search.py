"""The (C, γ) search of executive.tune on a synthetic labelled set (no simulator)."""
import numpy as np
import pytest

from executive.tune import CS, GAMMA_FACTORS, search
from homeskills.errors import HomeskillsError


def _views(rng, n_views=6, per_view=40, dim=30):
    raw = rng.normal(0, 1, (n_views * per_view, dim)).astype(np.float32)
    labels = raw[:, 0] + 0.3 * raw[:, 1] > 0.8          # a learnable minority class
    return raw, labels, np.repeat(np.arange(n_views), per_view)


def test_search_scores_every_cell_and_finds_a_good_one():
    """Every (C, γ) cell is scored on the held-out views; the best separates the classes."""
    raw, labels, view_of = _views(np.random.default_rng(0))
    result, scale = search(raw, labels, view_of, test_views=2, components=10, seed=0)
    assert len(result.table) == len(CS) * (len(GAMMA_FACTORS) + 2)
    assert scale > 0 and result.best_score == max(r["balanced_accuracy"] for r in result.table)
    assert result.best_score > 0.65                       # chance is 0.5


def test_search_refuses_a_one_class_split():
    """A split whose test views hold only failures is an error that says what to do."""
    raw, labels, view_of = _views(np.random.default_rng(1))
    labels = labels & (view_of == 0)                     # only view 0 has successes
    with pytest.raises(HomeskillsError, match="more views"):
        search(raw, labels, view_of, test_views=1, components=10, seed=0)
