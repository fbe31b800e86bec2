"""The executive on the rosbridge robot: --robot rosbridge, its settings file, the tick rate
kept in real time, the timeout decorator in robot time, and the plugin's one-line errors."""
import importlib.metadata as metadata
import time
from pathlib import Path

import pytest

from executive.robots import RobotRegistry, load_robot_config
from homeskills.errors import ConfigError

from conftest import wait_for

PYPROJECT = Path(__file__).resolve().parents[1] / "pyproject.toml"


@pytest.fixture
def installed(monkeypatch):
    """The registry as it is once this package is installed (its declared entry point)."""
    import tomllib
    declared = tomllib.loads(PYPROJECT.read_text())["project"]["entry-points"]
    eps = [metadata.EntryPoint(n, v, "homeskills.robots")
           for n, v in declared["homeskills.robots"].items()]
    eps.append(metadata.EntryPoint("sim", "executive.wiring:SimulatedHome", "homeskills.robots"))
    monkeypatch.setattr(RobotRegistry, "discover", classmethod(lambda cls, group=None: cls(eps)))


def _settings(tmp_path, text: str) -> Path:
    path = tmp_path / "robot.yaml"
    path.write_text(text)
    return path


def test_the_declared_entry_point_loads_the_plugin(installed):
    registry = RobotRegistry.discover()
    assert registry.names() == ["rosbridge", "sim"] and registry.broken == []
    assert not registry.get("rosbridge").ground_truth


def test_a_session_on_the_robot_ticks_at_its_rate_in_real_time(installed, standin, tmp_path):
    """A navigation tree run through the executive: 25 Hz from the settings file, and the
    robot time the run took matches ticks × period (the runner slept between ticks)."""
    from executive.runner import run_tree
    from executive.nodes.navigation import NavToPose
    from executive.wiring import open_session
    config = _settings(tmp_path, f"port: {standin.port}\nrate_hz: 25\n")
    session = open_session("hrl_lab", tmp_path / "s.sqlite", robot="rosbridge",
                           robot_config=config, image_size=(64, 48))
    try:
        assert session.world is None and session.rate.realtime
        assert session.rate.period == pytest.approx(0.04)
        t0 = session.robot.time()
        result = run_tree(NavToPose(pose=[0.5, 0.0, 0.0]), **session.handles())
        took = session.robot.time() - t0
    finally:
        session.close()
    assert result.ok, result.message
    # the runner slept between ticks: never faster than the rate (a loaded machine may be
    # slower, which the run reports as overruns, not as a failure)
    assert result.ticks >= 10 and took >= 0.9 * result.ticks * 0.04
    assert took <= 3 * result.ticks * 0.04 + 1.0        # and it does not sleep far longer


def test_timeout_stops_a_long_navigation_after_robot_time(installed, standin, tmp_path):
    """`timeout: 0.3 s` around a 3 m drive: FAILURE after ~0.3 s and the Nav2 goal cancelled."""
    from executive.pacing import RobotTimeout
    from executive.runner import run_tree
    from executive.nodes.navigation import NavToPose
    from executive.wiring import open_session
    config = _settings(tmp_path, f"port: {standin.port}\n")
    session = open_session("hrl_lab", tmp_path / "s.sqlite", robot="rosbridge",
                           robot_config=config, image_size=(64, 48))
    try:
        root = RobotTimeout("timeout", NavToPose(pose=[3.0, 0.0, 0.0]), duration=0.3)
        t0 = time.time()
        result = run_tree(root, **session.handles())
        took = time.time() - t0
    finally:
        session.close()
    assert result.status.value == "FAILURE" and 0.3 <= took < 1.0
    assert wait_for(lambda: standin.ops("cancel_action_goal"))
    assert standin.model.base[0] < 1.0


def test_settings_mistakes_point_at_the_file(tmp_path):
    """A typo and a bad vector in the settings file: file:line:column and what is valid."""
    from homeskills_rosbridge.plugin import RosbridgeRobotPlugin
    with pytest.raises(ConfigError, match=r"robot.yaml:2:1: setting 'rate_hx' is not known to "
                                          r"robot 'rosbridge' — did you mean 'rate_hz'\?"):
        load_robot_config(_settings(tmp_path, "port: 9090\nrate_hx: 30\n"), RosbridgeRobotPlugin)
    with pytest.raises(ConfigError, match=r"robot.yaml:1:1: setting 'workspace_min' of robot "
                                          r"'rosbridge' must be 3 numbers"):
        load_robot_config(_settings(tmp_path, "workspace_min: [0.2, 0.1]\n"),
                          RosbridgeRobotPlugin)
    with pytest.raises(ConfigError, match="contact_force' of robot 'rosbridge' must be below "
                                          "max_force"):
        load_robot_config(_settings(tmp_path, "contact_force: 30\n"), RosbridgeRobotPlugin)


def test_no_rosbridge_server_is_one_clear_line(installed, tmp_path, capsys):
    """tour --robot rosbridge with nothing listening: exit 2, one line, no traceback."""
    import socket
    from executive.tour import main
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    config = _settings(tmp_path, f"port: {port}\nconnect_timeout_s: 0.5\n")
    code = main(["--world", "hrl_lab", "--store", str(tmp_path / "s.sqlite"), "--robot",
                 "rosbridge", "--robot-config", str(config), "--image-size", "64x48"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1
    assert err[0].startswith(f"error: no rosbridge server answers at ws://localhost:{port} "
                             f"within 0.5 s")


def test_missing_frames_and_topics_are_named_on_connect(standin):
    """A bridge that answers but publishes no /tf and no colour image: open() waits
    connect_timeout_s, then names exactly what never came."""
    from executive.robots import robot_settings
    from homeskills_rosbridge.plugin import RosbridgeRobotPlugin
    from skills.errors import RobotError
    standin.muted |= {"/tf", "/camera/color/image_raw"}
    config = robot_settings(RosbridgeRobotPlugin, {"port": standin.port,
                                                   "connect_timeout_s": 0.5})
    with pytest.raises(RobotError) as failed:
        RosbridgeRobotPlugin().open(None, seed=0, image_size=(64, 48), config=config)
    message = str(failed.value)
    assert message.startswith(f"ws://localhost:{standin.port}: no TF map → base_link, TF "
                              f"base_link → tool_link, a message on /camera/color/image_raw "
                              f"after 0.5 s (TF frames seen: base_link, camera_optical_frame)")
