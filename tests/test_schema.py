"""homeskills.schema: one way to declare fields and one located error template for every file."""
from __future__ import annotations

import copy
import pickle
from pathlib import Path

import pytest

from homeskills.errors import ConfigError
from homeskills.located import load_located
from homeskills.schema import REQUIRED, At, Field, Invalid, ListOf, Schema, Section, Vector
from skills.params import Param, validate_params

LIGHT = Schema([Field("position", Vector(3), REQUIRED, "where it hangs"),
                Field("ambient", float, 0.3, "ambient share", low=0.0, high=1.5)])
ROOM = Schema([Field("name", str, REQUIRED, "the room's name"),
               Field("light", Section(LIGHT), None, "its ceiling light")], name_key="name")
HOME = Schema([Field("floor", str, "wood", "texture", choices=("wood", "tiles")),
               Field("rooms", ListOf(Section(ROOM), 1), REQUIRED, "the rooms"),
               Field("poses", ListOf(Vector(3), 0, 2), (), "poses")])


def _validate(tmp_path: Path, text: str):
    path = tmp_path / "home.yaml"
    path.write_text(text)
    return HOME.validate(load_located(path), At(file="home.yaml"))


def _error(tmp_path: Path, text: str) -> str:
    with pytest.raises(ConfigError) as info:
        _validate(tmp_path, text)
    message = str(info.value)
    assert "\n" not in message
    return message


def test_defaults_are_filled_and_values_read_as_attributes(tmp_path):
    """Missing optional fields take their defaults; nested sections are Values too."""
    v = _validate(tmp_path, "rooms:\n  - name: hall\n    light: {position: [1, 2, 3]}\n")
    assert v.floor == "wood" and v.poses == ()
    assert v.rooms[0].name == "hall" and v.rooms[0].light.ambient == 0.3
    assert v.rooms[0].light.position == (1.0, 2.0, 3.0)
    with pytest.raises(AttributeError, match="no field 'flor' — did you mean 'floor'"):
        v.flor


def test_unknown_key_is_located_with_the_section_path_and_a_suggestion(tmp_path):
    """file:line:col: path: unknown key — did you mean ...? (valid: ...)."""
    message = _error(tmp_path, "rooms:\n  - name: hall\n    light: {position: [1, 2, 3], "
                               "ambiant: 0.2}\n")
    assert message == ("home.yaml:3:34: rooms/hall/light: unknown key 'ambiant' — did you mean "
                       "'ambient'? (valid: position, ambient)")


def test_wrong_types_and_ranges_never_name_internal_classes(tmp_path):
    """A mapping where a string belongs is a 'mapping', not a LocatedDict."""
    message = _error(tmp_path, "floor: {a: 1}\nrooms: [{name: x}]\n")
    assert message == "home.yaml:1:1: 'floor' must be a string, got mapping {a: 1}"
    assert "Located" not in _error(tmp_path, "rooms: {name: x}\n")
    message = _error(tmp_path, "rooms:\n  - name: x\n    light: {position: [1, 2, 3], "
                               "ambient: 9}\n")
    assert message.endswith("rooms/x/light: 'ambient' must be between 0.0 and 1.5, got 9.0")


def test_choices_suggest_the_closest(tmp_path):
    """A misspelt choice lists the choices and suggests the closest."""
    message = _error(tmp_path, "floor: tils\nrooms: [{name: x}]\n")
    assert "'floor' must be one of 'wood', 'tiles', got 'tils' — did you mean 'tiles'?" in message


def test_vector_items_are_located_at_the_item(tmp_path):
    """A bad item of a vector points at that item's column."""
    message = _error(tmp_path, "rooms: [{name: x}]\nposes:\n  - [1, 2, 3]\n  - [1, oops, 3]\n")
    assert message == "home.yaml:4:9: 'poses' item 2, value 2 must be a number, got string 'oops'"


def test_list_lengths_and_missing_fields(tmp_path):
    """Too many items and a missing required field each say what is expected."""
    message = _error(tmp_path, "rooms: [{name: x}]\nposes: [[1, 2, 3], [1, 2, 3], [1, 2, 3]]\n")
    assert "'poses' must hold 0 to 2 items, got 3" in message
    message = _error(tmp_path, "rooms:\n  - light: {position: [1, 2, 3]}\n")
    assert message == "home.yaml:2:5: rooms[1]: missing key 'name' (string: the room's name)"


def test_values_locate_checks_that_span_fields(tmp_path):
    """Values.error points a cross-field check at the key's own line and column."""
    v = _validate(tmp_path, "rooms:\n  - name: x\n    light: {position: [1, 2, 3]}\n")
    err = v.rooms[0].error("light", "this room may not have a light")
    assert str(err) == "home.yaml:3:5: rooms/x: this room may not have a light"


def test_param_is_a_field_and_validate_params_keeps_its_wording():
    """skills.Param is the schema's Field; parameter errors keep the parameter wording."""
    assert Param is Field
    declared = (Param("speed", float, 0.1, "m/s", 0.0, 1.0), Param("mode", str, REQUIRED, "how"))
    assert validate_params(declared, {"mode": "a"}, owner="skill 's'") == {"speed": 0.1,
                                                                          "mode": "a"}
    with pytest.raises(ConfigError, match=r"^t.yaml:4: parameter 'spede' is not known to skill "
                                          r"'s' — did you mean 'speed'\? \(valid: speed, mode\)"):
        validate_params(declared, {"spede": 1, "mode": "a"}, owner="skill 's'", path="t.yaml",
                        lines={"spede": 4})
    with pytest.raises(ConfigError, match="skill 's' needs parameter 'mode'"):
        validate_params(declared, {}, owner="skill 's'")
    with pytest.raises(Invalid, match=r"^must be between 0.0 and 1.0, got 2.0$"):
        declared[0].check(2)
    with pytest.raises(Invalid, match=r"^must be >= 0.0, got -1.0$"):
        Param("depth", float, 0.0, "m", low=0.0).check(-1)
    assert declared[0].check(1) == 1.0 and isinstance(declared[0].check(1), float)


def test_booleans_are_not_numbers():
    """true is not accepted where a number belongs, nor 1 where a boolean does."""
    with pytest.raises(ValueError, match="must be a number, got boolean True"):
        Field("x", float).check(True)
    with pytest.raises(ValueError, match=r"must be a boolean \(true or false\), got integer 1"):
        Field("x", bool).check(1)


def test_values_survive_copy_and_pickle(tmp_path):
    """Validated values can be copied and pickled (joblib workers, dataclasses.replace)."""
    v = _validate(tmp_path, "rooms: [{name: x}]\n")
    assert copy.deepcopy(v) is v
    back = pickle.loads(pickle.dumps(v))
    assert back == v and back.rooms[0].name == "x"


def test_a_schema_declares_each_field_once():
    """Two fields of one name are a programming error, caught when the schema is made."""
    with pytest.raises(ValueError, match="twice: a"):
        Schema([Field("a", int), Field("a", float)])
