"""The push_button kind registers, meets the device-kind contract, and is validated in homes."""
from __future__ import annotations

from pathlib import Path

import pytest

from conftest import HOME
from homeskills.errors import ConfigError
from homeskills_pushbutton.kind import PushButton
from worlds import load_home
from worlds.kinds.testing import check_device_kind

TEXT = HOME.read_text()


def _load(tmp_path: Path, text: str):
    path = tmp_path / "home.yaml"
    path.write_text(text)
    return load_home(path)


def _line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


def test_kind_registers_next_to_the_built_ins(kinds):
    """push_button is a usable kind beside toggle, rocker and drawer; nothing is broken."""
    assert {"push_button", "toggle", "rocker", "drawer"} <= set(kinds.names())
    assert not [b for b in kinds.broken if b.name == "push_button"]
    assert kinds.device_kind("push_button").default_skills == ("push_button.on",
                                                              "push_button.off")


def test_kind_meets_the_device_kind_contract():
    """The contract: declarations, state fields, states that hold, vocabulary, light, determinism."""
    check_device_kind(PushButton)


def test_skill_pair_registers(skills):
    """Both skills load and pair up."""
    assert skills.pair("push_button.on") == ("push_button.on", "push_button.off")
    assert not [b for b in skills.broken if b.name.startswith("push_button")]


def test_the_example_home_uses_the_kind_with_its_default_pair(kinds):
    """button_hall loads: its button is a push_button lighting the hall; the tour stop names no
    skills, so it gets the kind's pair."""
    home = load_home(HOME)
    spec = home.devices["hall_button"]
    assert spec.kind == "push_button" and spec.light == "hall"
    assert home.tour[0].skills == ("push_button.on", "push_button.off")
    assert spec.mechanics.latch_depth == pytest.approx(0.004)


def test_a_misspelt_kind_is_located_with_a_suggestion(kinds, tmp_path):
    """kind: pushbuton → file:line:col, the device's path and 'did you mean push_button'."""
    text = TEXT.replace("kind: push_button", "kind: pushbuton")
    with pytest.raises(ConfigError) as info:
        _load(tmp_path, text)
    line = _line_of(text, "kind: pushbuton")
    assert str(info.value).startswith(f"{tmp_path / 'home.yaml'}:{line}:5: devices/hall_button: "
                                      f"no device kind named 'pushbuton' — did you mean "
                                      f"'push_button'?")


def test_cross_field_checks_point_at_the_device(kinds, tmp_path):
    """A cap wider than the bezel's opening is refused by the kind's own check, located."""
    text = TEXT.replace("    light: hall\n", "    light: hall\n    mechanics: {cap_width: 0.05}\n")
    with pytest.raises(ConfigError, match=r"devices/hall_button: 'cap_width' must be smaller "
                                          r"than 'bezel_opening'"):
        _load(tmp_path, text)
    text = TEXT.replace("    light: hall\n", "    light: hall\n    mechanics: {spacing: 0.03}\n")
    with pytest.raises(ConfigError, match=r"'spacing' must leave the two bezels apart"):
        _load(tmp_path, text)
    text = TEXT.replace("    light: hall\n", "    light: hall\n    mechanics: {latch_depth: 2}\n")
    with pytest.raises(ConfigError, match=r"devices/hall_button/mechanics: 'latch_depth' must be "
                                          r"between 0.0005 and 0.1, got 2"):
        _load(tmp_path, text)
