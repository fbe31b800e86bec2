"""A query strategy registered by a plugin is usable from a tree node, the API and the CLIs."""
import numpy as np
import pytest
from py_trees.common import Status

import executive.querying as querying
from executive.context import Context
from executive.nodes import Perceive, RegisterDevice, SelectPoint
from executive.testing import DEVICE, scripted_pair, stand_in_handles
from homeskills.errors import ConfigError
from learning.store import Example
from learning.strategies import (Active, Closest, Explore, Pick, QueryStrategy, Random,
                                 StrategyRegistry)

ON = "scripted.on"


class Lowest(QueryStrategy):
    """A third party's strategy: always the lowest untried candidate."""

    name = "lowest"
    summary = "the lowest candidate"

    def select(self, query):
        return Pick(int(np.argmin(query.positions[:, 2])), False, "lowest candidate")


@pytest.fixture
def with_plugin(monkeypatch):
    registry = StrategyRegistry.from_objects([Active, Closest, Random, Explore, Lowest])
    monkeypatch.setattr(querying, "_discovered", lambda: registry)
    return registry


def _tick(node, handles):
    node.setup(**handles)
    for _ in range(200):
        node.tick_once()
        if node.status != Status.RUNNING:
            return node.status
    return node.status


def test_a_plugin_strategy_is_a_valid_tree_parameter_and_picks(with_plugin, tmp_path):
    """select_point(strategy=lowest) builds, and picks the plugin's choice once a model exists."""
    with pytest.raises(ConfigError, match="did you mean 'lowest'"):
        SelectPoint(device=DEVICE, skill=ON, strategy="lowst")
    handles = stand_in_handles(tmp_path / "s.db", seed=0,
                               skills=scripted_pair(lambda p: p[2] > 1.0))
    handles.update(trace=None, context=Context())
    try:
        assert _tick(RegisterDevice(device=DEVICE), handles) == Status.SUCCESS
        assert _tick(Perceive(device=DEVICE, skill=ON, fit_basis=True), handles) == \
            Status.SUCCESS
        capture = handles["context"].state(DEVICE, ON).capture
        for i, label in ((0, True), (1, False)):      # a success and a failure: a classifier
            handles["store"].append(DEVICE, ON, Example(
                capture.raw_features[i], label, capture.points[i], reference=capture.located))
        node = SelectPoint(device=DEVICE, skill=ON, strategy="lowest")
        assert _tick(node, handles) == Status.SUCCESS
        state = handles["context"].state(DEVICE, ON)
        assert state.selected == int(np.argmin(capture.points[:, 2]))
        assert "lowest candidate" in node.feedback_message
    finally:
        handles["store"].close()


def test_train_and_evaluate_accept_registered_names_only(with_plugin, tmp_path, capsys):
    """api.train names the registered strategies on a typo; evaluate's baselines too."""
    from executive.api import train
    from executive.evaluate import main as evaluate
    with pytest.raises(ConfigError, match=r"registered: active, closest, explore, lowest, random\) — did you mean 'lowest'"):
        train(None, strategy="lowset")
    assert evaluate(["--baselines", "open_loop,bogus", "--out", str(tmp_path / "e")]) == 2
    err = capsys.readouterr().err
    assert "unknown baseline(s) bogus" in err and "lowest" in err and "Traceback" not in err
