"""Tests of the (C, γ) grid search."""
import numpy as np

from learning import grid_search


def test_grid_search_scores_every_cell_and_picks_the_best():
    """Every (C, γ) gets a row; the best row has the top balanced accuracy; a wild γ loses."""
    rng = np.random.default_rng(0)
    X = rng.uniform(-1, 1, (600, 2))
    y = (np.hypot(X[:, 0], X[:, 1]) < 0.4).astype(int)
    result = grid_search(X[:300], y[:300], X[300:], y[300:], Cs=[1.0, 10.0],
                         gammas=[0.001, 2.0, 1000.0])
    assert len(result.table) == 6
    scores = [row["balanced_accuracy"] for row in result.table]
    assert result.best_score == max(scores) > 0.9
    assert result.best["gamma"] == 2.0
    assert "**best**" in result.to_markdown()
