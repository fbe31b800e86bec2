"""Home files: the shipped homes load and make sense; bad files give one-line located errors."""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

import worlds
from homeskills.errors import ConfigError
from worlds.home import HOMES_DIR

AWARE = (HOMES_DIR / "aware_home.yaml").read_text()


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "home.yaml"
    path.write_text(text)
    return path


def _line_of(text: str, needle: str) -> int:
    for i, line in enumerate(text.splitlines(), start=1):
        if needle in line:
            return i
    raise AssertionError(f"{needle!r} not in the file")


def _load_error(tmp_path: Path, text: str) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        worlds.load_home(_write(tmp_path, text))
    message = str(info.value)
    assert "\n" not in message
    return info.value


SHIPPED = sorted(p.stem for p in HOMES_DIR.glob("*.yaml"))


def test_the_three_homes_are_shipped():
    """The paper's two sites and the held-out third home are in worlds/homes/."""
    assert {"hrl_lab", "aware_home", "canal_flat"} <= set(SHIPPED)


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_homes_load_with_a_full_tour(name):
    """Each shipped home loads, and every device has a tour stop with 8 far practice poses."""
    home = worlds.load_home(name)
    assert home.name == name
    assert set(s.device for s in home.tour) == set(home.devices)
    for stop in home.tour:
        spec = home.devices[stop.device]
        assert len(stop.practice_poses) == 8
        for pose in stop.practice_poses:
            assert math.hypot(pose.x - spec.position[0], pose.y - spec.position[1]) >= 0.5
            assert home.map.is_free(pose.x, pose.y)
        park = np.array([stop.parking_pose.x, stop.parking_pose.y])
        assert 0.55 <= float(np.dot(park - spec.position[:2], spec.normal[:2])) <= 0.7
        assert spec.safe_zone.contains_map(stop.hint)
        assert 0.005 < np.linalg.norm(stop.hint - spec.position) < 0.08


def test_aware_home_has_the_papers_five_devices():
    """aware_home: a rocker, two toggles with lights and two drawers in dressers."""
    home = worlds.load_home("aware_home")
    kinds = sorted(d.kind for d in home.devices.values())
    assert kinds == ["drawer", "drawer", "rocker", "toggle", "toggle"]
    for spec in home.devices.values():
        if spec.kind == "drawer":
            assert 0.4 <= spec.position[2] <= 0.8 and len(spec.placement["housing"]) == 3
            assert spec.footprint() is not None
        else:
            assert 1.0 <= spec.position[2] <= 1.2 and home.rooms
            assert any(r.name == spec.light and r.light for r in home.rooms)


def test_canal_flat_has_two_devices_of_each_kind_unlike_the_papers():
    """canal_flat (held out): two of each kind, each switch lighting its own room, practice
    in the device's room, sizes and hint offsets that are neither the paper homes' nor alike."""
    home = worlds.load_home("canal_flat")
    kinds = sorted(d.kind for d in home.devices.values())
    assert kinds == ["drawer", "drawer", "rocker", "rocker", "toggle", "toggle"]
    paper = [d for h in ("hrl_lab", "aware_home") for d in worlds.load_home(h).devices.values()]
    lights = [d.light for d in home.devices.values() if d.light is not None]
    assert len(set(lights)) == len(lights)
    offsets = []
    for stop in home.tour:
        spec = home.devices[stop.device]
        room = home.room_at(*spec.position[:2] + 0.1 * spec.normal[:2])
        if spec.light is not None:
            assert room.name == spec.light and room.light is not None
        assert all(home.room_at(p.x, p.y) is room for p in stop.practice_poses)
        assert all(spec.size != d.size for d in paper if d.kind == spec.kind)
        local = np.linalg.inv(spec.T_map_device) @ np.append(stop.hint, 1.0)
        offsets.append(tuple(np.round(local[1:3], 3)))
    assert len(set(offsets)) == len(offsets)


def test_unknown_device_key_names_line_and_suggests(tmp_path):
    """An unknown key in a device gives file:line, the key, a suggestion and the valid keys."""
    text = AWARE.replace("    light: kitchen\n", "    light: kitchen\n    facng: 3\n")
    err = _load_error(tmp_path, text)
    assert err.line == _line_of(text, "facng: 3")
    assert re.search(r"home\.yaml:\d+:5: devices/orange_switch: unknown key 'facng' — did you "
                     r"mean 'facing'\? \(valid: name, kind, position, facing, .*, light\)$", str(err))


def test_unknown_appearance_key_is_checked_against_the_kind(tmp_path):
    """appearance keys are validated against the device kind's dataclass fields."""
    text = AWARE.replace("plate_texture: ornate", "plate_textur: ornate")
    err = _load_error(tmp_path, text)
    assert err.key == "plate_textur" and "plate_texture" in str(err)
    assert err.line == _line_of(text, "plate_textur: ornate")


def test_wrong_type_names_the_key(tmp_path):
    """A string where a number belongs is a wrong-type error at the right line."""
    text = AWARE.replace("    facing: -90\n    size: [0.07, 0.115]\n    light: kitchen",
                         "    facing: north\n    size: [0.07, 0.115]\n    light: kitchen")
    err = _load_error(tmp_path, text)
    assert err.line == _line_of(text, "facing: north")
    assert "'facing' must be a number, got string 'north'" in str(err)


def test_missing_device_field(tmp_path):
    """A device without its safe zone is refused, naming the device and the field."""
    text = AWARE.replace("    safe_zone: {half_extents: [0.08, 0.15, 0.15]}\n\n  - name: ornate",
                         "\n  - name: ornate")
    err = _load_error(tmp_path, text)
    assert "devices/orange_switch: missing key 'safe_zone' (mapping: " in str(err)
    assert err.line == _line_of(text, "- name: orange_switch")


def test_out_of_range_value(tmp_path):
    """An out-of-range number says the valid range."""
    text = AWARE.replace("map: {resolution: 0.05", "map: {resolution: 5.0")
    err = _load_error(tmp_path, text)
    assert err.line == _line_of(text, "map: {resolution")
    assert "'resolution' must be between 0.01 and 0.5, got 5.0" in str(err)


def test_practice_pose_too_close_to_the_device(tmp_path):
    """A practice pose closer than 0.5 m to its device is refused at its own line."""
    text = AWARE.replace("      - [4.38, 3.38, 58]", "      - [6.0, 5.6, 90]")
    err = _load_error(tmp_path, text)
    assert err.line == _line_of(text, "[6.0, 5.6, 90]")
    assert "must be >= 0.5 m" in str(err)


def test_unknown_home_name_suggests():
    """A misspelt home name lists the shipped homes."""
    with pytest.raises(ConfigError, match="did you mean 'aware_home'"):
        worlds.load_home("awre_home")


def test_show_cli_prints_one_line_and_exits_nonzero_on_a_bad_file(tmp_path, capsys):
    """`python -m worlds.show BAD.yaml` prints the located error as one line and returns 2."""
    from worlds.show import main
    text = AWARE.replace("    light: kitchen\n", "    light: kitchen\n    colour: 3\n")
    code = main([str(_write(tmp_path, text)), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and "unknown key 'colour'" in err
    assert f"home.yaml:{_line_of(text, 'colour: 3')}:" in err
