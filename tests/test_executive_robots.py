"""Robots as plugins: the registry, the robot's settings file, the session's robot, --robot."""
from __future__ import annotations

import importlib.metadata as metadata

import numpy as np
import pytest

from executive.robots import (RobotHandle, RobotPlugin, RobotRegistry, load_robot_config,
                              open_robot)
from homeskills.errors import ConfigError
from homeskills.plugins import PluginError
from skills.params import Param
from skills.testing import ScriptedRobot


class FakeRobot(RobotPlugin):
    """A scripted robot in real time: what a hardware plugin looks like to the executive."""

    name = "fake"
    summary = "a scripted robot"
    parameters = (Param("port", int, 9090, "where", low=1, high=65535),
                  Param("rate_hz", float, 20.0, "ticks per second", low=1.0),
                  Param("home", list, [0.0, 0.0, 0.0], "a vector"))
    opened: list = []
    closed: list = []

    @classmethod
    def check_settings(cls, settings):
        return {} if len(settings["home"]) == 3 else {"home": "must be 3 numbers"}

    def open(self, home, *, seed, image_size, config):
        FakeRobot.opened.append(dict(config))
        return RobotHandle(ScriptedRobot(), tick_period=1.0 / config["rate_hz"], realtime=True,
                           close=lambda: FakeRobot.closed.append(config["port"]))


@pytest.fixture
def fake_installed(monkeypatch):
    """RobotRegistry.discover() finds the simulator and FakeRobot."""
    from executive.wiring import SimulatedHome
    FakeRobot.opened.clear()
    FakeRobot.closed.clear()
    monkeypatch.setattr(RobotRegistry, "discover", classmethod(
        lambda cls, group=None: cls.from_objects([SimulatedHome, FakeRobot])))


def test_the_simulated_home_is_registered_like_any_robot():
    """'sim' comes from homeskills' own entry point and passes the plugin contract."""
    registry = RobotRegistry.discover()
    assert "sim" in registry and registry.source("sim").distribution == "homeskills"
    assert registry.get("sim").ground_truth
    assert not [b for b in registry.broken if b.name == "sim"]


def test_a_broken_robot_plugin_is_reported_with_what_was_expected():
    """An entry point to something that is not a RobotPlugin is kept as broken, never raised."""
    eps = [metadata.EntryPoint("bad", "skills.testing:ScriptedRobot", "homeskills.robots"),
           metadata.EntryPoint("gone", "no_such_module:Robot", "homeskills.robots")]
    registry = RobotRegistry(eps)
    assert registry.names() == []
    reasons = {b.name: b.reason for b in registry.broken}
    assert "a subclass of executive.robots.RobotPlugin" in reasons["bad"]
    assert "importable" in reasons["gone"]
    with pytest.raises(PluginError, match="robot 'bad' is installed but broken"):
        registry.get("bad")


def test_settings_file_errors_name_file_line_and_column(tmp_path):
    """A typo, a wrong type and a failed plugin check each point at their line in the YAML."""
    path = tmp_path / "robot.yaml"
    path.write_text("rate_hz: 50\nprot: 9091\n")
    with pytest.raises(ConfigError) as typo:
        load_robot_config(path, FakeRobot)
    assert str(typo.value) == (f"{path}:2:1: setting 'prot' is not known to robot 'fake' — "
                               f"did you mean 'port'? (valid: port, rate_hz, home)")
    path.write_text("rate_hz: 50\nport: ninety\n")
    with pytest.raises(ConfigError, match=r"robot.yaml:2:1: setting 'port' of robot 'fake' "
                                          r"must be an? integer"):
        load_robot_config(path, FakeRobot)
    path.write_text("port: 9091\n  home: [1, 2]\n")
    with pytest.raises(ConfigError, match=r"robot.yaml:2:\d+: YAML syntax error"):
        load_robot_config(path, FakeRobot)
    path.write_text("port: 9091\nhome: [1, 2]\n")
    with pytest.raises(ConfigError, match=r"robot.yaml:2:1: setting 'home' of robot 'fake' "
                                          r"must be 3 numbers"):
        load_robot_config(path, FakeRobot)


def test_settings_from_toml_fill_in_defaults_and_locate_mistakes(tmp_path):
    """A TOML file works the same way: defaults for what it leaves out, located errors."""
    path = tmp_path / "robot.toml"
    path.write_text('# my robot\nport = 9091\n')
    assert load_robot_config(path, FakeRobot) == {"port": 9091, "rate_hz": 20.0,
                                                  "home": [0.0, 0.0, 0.0]}
    path.write_text('port = 9091\n  rate_hz = 0.5\n')
    with pytest.raises(ConfigError, match=r"robot.toml:2:3: setting 'rate_hz' of robot 'fake' "
                                          r"must be >= 1.0"):
        load_robot_config(path, FakeRobot)


def test_open_session_drives_the_robot_the_plugin_opened(tmp_path, fake_installed):
    """--robot fake: the session's robot, tick rate and close come from the plugin; no world."""
    from executive.wiring import open_session
    session = open_session("hrl_lab", tmp_path / "s.sqlite", robot="fake",
                           robot_config={"port": 7000, "rate_hz": 10.0})
    try:
        assert isinstance(session.robot, ScriptedRobot) and session.world is None
        assert session.rate.realtime and session.rate.period == pytest.approx(0.1)
        assert FakeRobot.opened == [{"port": 7000, "rate_hz": 10.0, "home": [0.0, 0.0, 0.0]}]
    finally:
        session.close()
    assert FakeRobot.closed == [7000]
    assert not (tmp_path / "s.hrl_lab.world.json").exists()     # nothing simulated to persist


def test_an_unknown_robot_is_one_line_and_leaves_the_store_closed(tmp_path, capsys):
    """tour --robot simm: exit 2, one line naming the closest robot; the store is not held."""
    from executive.tour import main
    store = tmp_path / "s.sqlite"
    assert main(["--world", "hrl_lab", "--store", str(store), "--robot", "simm"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no robot named 'simm' — did you mean 'sim'?" in err[0]
    import sqlite3
    sqlite3.connect(store).execute("BEGIN EXCLUSIVE").connection.rollback()   # not locked


def test_evaluate_refuses_a_robot_without_ground_truth(fake_installed, capsys, tmp_path):
    """The evaluation needs the simulator's ground truth: a real robot is refused in one line,
    before anything is written."""
    from executive.evaluate import main
    out = tmp_path / "eval"
    assert main(["--world", "hrl_lab", "--robot", "fake", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["error: the evaluation needs the true device states and control of them, "
                   "which only a simulator has; robot 'fake' has neither (use --robot sim)"]
    assert not out.exists()


def test_the_simulator_plugin_gives_the_same_world_as_before(tmp_path):
    """open_robot('sim') builds a SimWorld whose robot ticks 1/30 s of simulated time."""
    from worlds.engine import TICK_DT
    from executive.wiring import load_home
    handle = open_robot("sim", load_home("hrl_lab"), seed=3, image_size=(80, 60))
    try:
        assert handle.world is not None and handle.robot is handle.world.robot
        assert handle.tick_period == TICK_DT and not handle.realtime
        t0 = handle.robot.time()
        motion = handle.robot.move_tool_home()
        ticks = sum(1 for _ in motion)
        assert handle.robot.time() - t0 == pytest.approx(ticks * TICK_DT)
        assert np.isfinite(handle.robot.tool_position()).all()
    finally:
        handle.close()
