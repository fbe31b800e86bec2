"""Device kinds as plugins: the registry, the contract over every kind, and located home errors."""
from __future__ import annotations

import importlib.metadata as metadata
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

import pytest

import worlds
from homeskills.errors import ConfigError
from homeskills.plugins import PluginError
from worlds.home import HOMES_DIR
from worlds.kinds import DeviceKindRegistry, device_kind, kinds, use_kinds
from worlds.kinds.testing import DeviceKindContractError, check_device_kind

GROUP = "homeskills.devices"
EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "homeskills-pushbutton"
AWARE = (HOMES_DIR / "aware_home.yaml").read_text()


def example_entry_points(group: str = GROUP) -> list[metadata.EntryPoint]:
    declared = tomllib.loads((EXAMPLE / "pyproject.toml").read_text())
    return [metadata.EntryPoint(n, v, group)
            for n, v in declared["project"]["entry-points"][group].items()]


@pytest.fixture
def with_example(monkeypatch):
    """The installed kinds plus the example's push_button, as if it were installed."""
    monkeypatch.syspath_prepend(str(EXAMPLE))
    installed = [ep for ep in metadata.entry_points(group=GROUP) if ep.name != "push_button"]
    with use_kinds(DeviceKindRegistry(installed + example_entry_points())) as registry:
        yield registry


@pytest.fixture
def plugin_dir(tmp_path, monkeypatch):
    """A folder on sys.path with a good and two broken kind modules."""
    (tmp_path / "fake_kinds.py").write_text(textwrap.dedent('''
        from homeskills.schema import Field, Schema
        from worlds.kinds import DeviceKind

        class Lamp(DeviceKind):
            name = "lamp"
            default_skills = ("lamp.on", "lamp.off")
            body = "worlds.devices.toggle:ToggleSwitch"
            state = Schema([Field("on", bool, False)])
            states = {"off": {"on": False}, "on": {"on": True}}

        class NoStates(DeviceKind):
            name = "no_states"
            default_skills = ("a.b", "a.c")
            body = "x:Y"

        class NotAKind:
            name = "plain"
    '''))
    monkeypatch.syspath_prepend(str(tmp_path))
    return tmp_path


def _registry(entries: dict[str, str]) -> DeviceKindRegistry:
    return DeviceKindRegistry([metadata.EntryPoint(n, v, GROUP) for n, v in entries.items()])


def test_the_built_in_kinds_come_through_the_entry_point_group():
    """toggle, rocker and drawer are entry points of homeskills itself, nothing is broken."""
    registry = DeviceKindRegistry.discover()
    assert {"toggle", "rocker", "drawer"} <= set(registry.names())
    assert str(registry.source("drawer")).startswith("homeskills ")
    assert not [b for b in registry.broken if b.name in ("toggle", "rocker", "drawer")]


@pytest.mark.parametrize("name", ["toggle", "rocker", "drawer", "push_button"])
def test_every_kind_meets_the_contract(with_example, name):
    """check_device_kind passes for the built-ins and the out-of-tree push button."""
    check_device_kind(type(with_example.device_kind(name)))


def test_the_contract_names_what_is_wrong(plugin_dir):
    """A kind without states fails the declaration check with the reason."""
    from fake_kinds import NoStates
    with pytest.raises(DeviceKindContractError, match="expected 'states' as a mapping of at "
                                                      "least 2 named states"):
        check_device_kind(NoStates)


def test_broken_kinds_are_reported_never_raised(plugin_dir):
    """Bad entry points land in broken with expected/found; the good one is usable."""
    registry = _registry({"lamp": "fake_kinds:Lamp", "no_states": "fake_kinds:NoStates",
                          "plain": "fake_kinds:NotAKind", "gone": "no_such_module:Kind"})
    assert registry.names() == ["lamp"]
    found = {b.name: b.reason for b in registry.broken}
    assert "subclass of worlds.kinds.DeviceKind" in found["plain"]
    assert "ModuleNotFoundError" in found["gone"]
    with pytest.raises(PluginError, match="device kind 'no_states' is installed but broken: "
                                          "expected 'states'"):
        registry.device_kind("no_states")
    with pytest.raises(PluginError, match="no device kind named 'lmap' — did you mean 'lamp'"):
        registry.device_kind("lmap")


def test_pybuton_in_a_home_file_is_located_with_a_suggestion(with_example, tmp_path):
    """An unknown kind: file:line:col, the device's path, the registry's did-you-mean."""
    text = AWARE.replace("kind: rocker", "kind: rockr")
    path = tmp_path / "home.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as info:
        worlds.load_home(path)
    line = next(i for i, ln in enumerate(text.splitlines(), 1) if "kind: rockr" in ln)
    assert str(info.value).startswith(f"{path}:{line}:5: devices/rocker_switch: no device kind "
                                      f"named 'rockr' — did you mean 'rocker'? (registered: ")


def test_a_key_of_another_kind_says_whose_it_is(tmp_path):
    """'housing' on a toggle is a drawer's key; 'light' on a drawer is a switch's."""
    path = tmp_path / "home.yaml"
    path.write_text(AWARE.replace("    light: kitchen\n", "    light: kitchen\n"
                                                       "    housing: [1, 1, 1]\n"))
    with pytest.raises(ConfigError, match=r"devices/orange_switch: 'housing' is a key of drawer "
                                          r"devices, not of a toggle"):
        worlds.load_home(path)
    path.write_text(AWARE.replace("    housing: [0.8, 0.8, 0.45]\n",
                                  "    housing: [0.8, 0.8, 0.45]\n    light: bedroom\n"))
    with pytest.raises(ConfigError, match=r"devices/white_ikea_drawer: 'light' is a key of "
                                          r"(push_button, )?rocker, toggle devices, not of a "
                                          r"drawer"):
        worlds.load_home(path)


def test_kind_fields_are_checked_where_they_are_written(tmp_path):
    """A drawer's mechanics and state are validated by the kind's schemas, located."""
    path = tmp_path / "home.yaml"
    text = AWARE.replace("    housing: [0.8, 0.8, 0.45]\n", "    housing: [0.8, 0.8, 0.45]\n"
                                                          "    mechanics: {travel: 3}\n"
                                                          "    state: {opn: 0.1}\n")
    path.write_text(text)
    with pytest.raises(ConfigError, match=r"home.yaml:\d+:17: devices/white_ikea_drawer/"
                                          r"mechanics: 'travel' must be between 0.05 and 1.0"):
        worlds.load_home(path)
    path.write_text(text.replace("{travel: 3}", "{travel: 0.3}"))
    with pytest.raises(ConfigError, match=r"devices/white_ikea_drawer/state: unknown key 'opn' "
                                          r"— did you mean 'open'\?"):
        worlds.load_home(path)


def test_a_home_state_is_the_starting_state(tmp_path):
    """state: {open: 0.1} in the home file starts the drawer 10 cm open."""
    path = tmp_path / "home.yaml"
    path.write_text(AWARE.replace("    housing: [0.8, 0.8, 0.45]\n",
                                  "    housing: [0.8, 0.8, 0.45]\n    state: {open: 0.1}\n"))
    home = worlds.load_home(path)
    assert home.devices["white_ikea_drawer"].initial_state == {"open": 0.1}
    with worlds.SimWorld(home, seed=0, image_size=(32, 24)) as world:
        assert world.ground_truth("white_ikea_drawer")["open"] == pytest.approx(0.1, abs=1e-3)


def test_the_evaluation_asks_the_kind_for_start_states_and_goals():
    """worldops.start_state/goal_reached follow each kind's vocabulary."""
    from executive.evaluation.worldops import goal_reached, start_state
    pair = ("drawer.open", "drawer.close")
    assert start_state("drawer", pair, "drawer.close") == {"open": 0.20}
    assert goal_reached("drawer", pair, "drawer.open", {"open": 0.15})
    assert not goal_reached("drawer", pair, "drawer.close", {"open": 0.15})
    tap = ("rocker_tap.on", "rocker_tap.off")            # any pair of a rocker: by position
    assert start_state("rocker", tap, "rocker_tap.off") == {"on": True}
    assert goal_reached("rocker", tap, "rocker_tap.off", {"on": False, "angle": -0.08})
    assert device_kind("toggle").goal_reached(True, {"on": True})


def test_reading_a_home_needs_no_simulator():
    """load_home imports neither pybullet nor any device body."""
    code = ("import sys, worlds; worlds.load_home('aware_home'); "
            "bad = [m for m in sys.modules if m == 'pybullet' or m.startswith('worlds.devices')]; "
            "print(bad); sys.exit(1 if bad else 0)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr


def test_kinds_cli_lists_and_shows(with_example, capsys):
    """python -m worlds.kinds list|show: the kinds with their source, one kind's fields."""
    from worlds.kinds.__main__ import main
    assert main(["list"], registry=with_example) == 0
    out = capsys.readouterr().out
    assert "push_button" in out and "(not installed)" in out and "homeskills 0.1" in out
    assert main(["show", "push_button"], registry=with_example) == 0
    out = capsys.readouterr().out
    assert "latch_depth (number, default 0.004" in out and "light: ROOM" in out
    assert main(["show", "pushbuton"], registry=with_example) == 2
    assert "did you mean 'push_button'" in capsys.readouterr().err


def test_example_registers_its_skills_too(monkeypatch):
    """The example's skill entry points pair up beside the installed skills."""
    from skills.registry import SkillRegistry
    monkeypatch.syspath_prepend(str(EXAMPLE))
    installed = [ep for ep in metadata.entry_points(group="homeskills.skills")
                 if not ep.name.startswith("push_button")]
    registry = SkillRegistry(installed + example_entry_points("homeskills.skills"))
    assert registry.pair("push_button.on") == ("push_button.on", "push_button.off")
    assert not [b for b in registry.broken if b.name.startswith("push_button")]


def test_example_own_test_suite_passes():
    """The push-button package's own tests (run from its folder, as its author would) pass."""
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"],
                          cwd=EXAMPLE, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert " passed" in done.stdout


def test_use_kinds_swaps_the_process_registry_only_inside_its_block():
    """Inside use_kinds the given registry answers; afterwards the installed one again."""
    before = kinds()
    with use_kinds(DeviceKindRegistry(())) as empty:
        assert kinds() is empty
        with pytest.raises(PluginError, match="no device kind named 'toggle'"):
            device_kind("toggle")
    assert kinds() is before and device_kind("toggle").name == "toggle"


@pytest.mark.parametrize("doc", ["README.md", "docs/device-kinds.md"])
def test_the_documented_kind_is_a_valid_declaration(doc):
    """The PushButton shown in the README and the guide passes the registry's checks."""
    import re
    from worlds.kinds import kind_problems
    text = (Path(__file__).resolve().parents[1] / doc).read_text()
    block = next(b for b in re.findall(r"```python\n(.*?)```", text, flags=re.S)
                 if "class PushButton(DeviceKind)" in b)
    namespace: dict = {}
    exec(compile(block, doc, "exec"), namespace)
    assert kind_problems(namespace["PushButton"]) == []
