"""Navigation: the error at 50 cm in front of the robot matches the paper; obstacles refuse."""
from __future__ import annotations

import math

import numpy as np
import pytest

import worlds
from skills.errors import NavigationError
from skills.robot import Pose2D
from worlds.bench import finish
from worlds.navigation import NavigationErrorModel, plan_path

# The paper's motion-capture std (cm) of a point 50 cm in front of the robot, two sites.
PAPER_FORWARD = (1.85, 1.55)
PAPER_SIDEWAYS = (1.79, 2.38)


def _point_errors(world, goal: Pose2D, away: Pose2D, n: int) -> np.ndarray:
    """(n, 2) error (forward, sideways) of the point 50 cm ahead, in the goal's frame."""
    ahead = np.array([0.5, 0.0, 0.0, 1.0])
    want = goal.matrix() @ ahead
    c, s = math.cos(goal.theta), math.sin(goal.theta)
    out = []
    for _ in range(n):
        finish(world.robot.navigate_to(away))
        finish(world.robot.navigate_to(goal))
        got = world.true_pose().matrix() @ ahead
        d = got[:2] - want[:2]
        out.append([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
    return np.array(out)


@pytest.fixture(scope="module")
def lab():
    world = worlds.SimWorld("hrl_lab", seed=3, image_size=(32, 24))
    yield world
    world.close()


def test_error_std_at_50cm_matches_the_paper(lab):
    """Over 100 navigations the std at 50 cm ahead is within ±30 % of the paper's figures."""
    stop = lab.home.tour[0]
    away = Pose2D(stop.parking_pose.x, stop.parking_pose.y - 0.6, stop.parking_pose.theta)
    err = _point_errors(lab, stop.parking_pose, away, 100)
    std_cm = err.std(axis=0, ddof=1) * 100
    print(f"\nstd at 50 cm: forward {std_cm[0]:.2f} cm, sideways {std_cm[1]:.2f} cm")
    assert 0.7 * min(PAPER_FORWARD) <= std_cm[0] <= 1.3 * max(PAPER_FORWARD)
    assert 0.7 * min(PAPER_SIDEWAYS) <= std_cm[1] <= 1.3 * max(PAPER_SIDEWAYS)
    assert np.all(np.abs(err.mean(axis=0)) < 0.01)
    # The robot believes it reached the goal exactly.
    assert lab.robot.estimated_pose() == stop.parking_pose


def test_error_model_prediction_is_in_the_papers_range():
    """The default model's predicted stds at 50 cm lie within the paper's ±30 % band."""
    fwd, side = (v * 100 for v in NavigationErrorModel().point_std(0.5))
    assert 0.7 * min(PAPER_FORWARD) <= fwd <= 1.3 * max(PAPER_FORWARD)
    assert 0.7 * min(PAPER_SIDEWAYS) <= side <= 1.3 * max(PAPER_SIDEWAYS)


def test_goal_inside_an_obstacle_is_refused(lab):
    """Navigating into a wall or furniture raises NavigationError and does not move the base."""
    before = lab.true_pose()
    with pytest.raises(NavigationError, match="inside an obstacle"):
        finish(lab.robot.navigate_to(Pose2D(0.05, 2.5, 0.0)))
    assert lab.true_pose() == before


def test_path_goes_around_walls():
    """The planner finds a path through a door instead of through the wall."""
    home = worlds.load_home("aware_home")
    path = plan_path(home.map, (2.0, 2.5), (6.0, 4.5))   # living room → kitchen
    assert len(path) > 2
    for a, b in zip(path, path[1:]):
        assert home.map.segment_free(a, b)


def test_same_seed_same_errors_different_seed_different_errors():
    """Navigation errors repeat with the seed and change with it."""
    poses = []
    for seed in (5, 5, 6):
        with worlds.SimWorld("hrl_lab", seed=seed, image_size=(32, 24)) as world:
            finish(world.robot.navigate_to(world.home.tour[0].parking_pose))
            poses.append(world.true_pose())
    assert poses[0] == poses[1]
    assert poses[0] != poses[2]


def test_a_base_left_inside_an_obstacle_margin_backs_out_first():
    """Navigation error can end inside the inflated margin; the next plan starts by leaving it."""
    from worlds import load_home
    from worlds.navigation import plan_path
    grid = load_home("aware_home").map
    start = (7.37, 5.60)                       # beside the kitchen counter, inside its margin
    assert not grid.is_free(*start)
    path = plan_path(grid, start, (6.00, 5.31))
    assert path[0] == start and path[-1] == (6.00, 5.31)
    assert all(grid.is_free(*p) for p in path[1:])
