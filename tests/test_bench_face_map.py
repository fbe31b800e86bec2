"""Tests of benchmarks.bench_face_map's bookkeeping (the maps themselves need a trained store
and the simulator: the benchmark's own run)."""
import numpy as np

from benchmarks.bench_face_map import FaceMap, _grid, to_markdown

CM = 0.01
LATERALS = np.arange(-2, 2.01, 1.0) * CM
HEIGHTS = np.arange(-2, 2.01, 1.0) * CM


def _map(decision, chosen):
    labelled = np.array([[0, 0, -1 * CM], [0, 0, 1 * CM], [0, 0, 2 * CM]])
    return FaceMap("run", decision, labelled, np.array([False, True, True]),
                   np.array([0.0, 0.0, chosen * CM]), "deepest")


def test_the_grid_runs_across_the_face_at_the_references_depth():
    grid = _grid(LATERALS, HEIGHTS)
    assert grid.shape == (25, 3) and np.all(grid[:, 0] == 0)
    assert np.allclose(grid[:5, 2], -2 * CM) and np.allclose(grid[:5, 1], LATERALS)


def test_the_deepest_success_is_the_one_farthest_from_every_failure():
    assert np.isclose(_map(np.zeros((5, 5)), 0).deepest_success(), 3 * CM)


def test_the_table_counts_predicted_cells_that_really_work():
    truth = np.zeros((5, 5), bool)
    truth[3:] = True                                   # works from 1 cm up
    decision = np.full((5, 5), -1.0)
    decision[2:4] = 1.0                                # predicts 0 and 1 cm
    table = to_markdown([_map(decision, 2)], truth, LATERALS, HEIGHTS)
    row = table.splitlines()[2]
    assert "| 3 (2) | 10 of 25 | 5/10 | 3.0 cm |" in row
    assert row.endswith("| 100% |")                    # 1 cm around 2 cm up: all work
    low = to_markdown([_map(decision, 0)], truth, LATERALS, HEIGHTS).splitlines()[2]
    assert low.endswith("| 20% |")                     # around 0: only the cell above works
    assert "really works at 10 of 25 grid cells" in table
