"""SkillRegistry: discovery through (faked) entry points, and every way a plugin can be broken."""
from __future__ import annotations

import importlib.metadata as metadata
import textwrap
from pathlib import Path

import pytest

from homeskills.errors import ConfigError

from skills.errors import PluginError
from skills.registry import ENTRY_POINT_GROUP, SkillRegistry
from skills.testing import TouchOff, TouchOn

GOOD_MODULE = """
    import numpy as np
    from skills import Outcome, Param, Skill

    class _Base(Skill):
        search_sigma = (0.01, 0.02, 0.03)
        parameters = (Param("speed", float, 0.1, "m/s", low=0.0),)
        def run(self, robot, point):
            yield
            return Outcome(False, None, "scripted miss")
        def verify(self, before, after):
            return False

    class Press(_Base):
        name, complement = "button.press", "button.release"

    class Release(_Base):
        name, complement = "button.release", "button.press"

    class Lonely(_Base):
        name, complement = "lonely.on", "lonely.of"

    class Unfaithful(_Base):
        name, complement = "unfaithful.on", "button.press"

    class NoSigma(Skill):
        name, complement = "nosigma.on", "nosigma.on"
        def run(self, robot, point):
            yield
        def verify(self, before, after):
            return False

    class Abstract(Skill):
        name, complement, search_sigma = "abstract.on", "abstract.on", (0.1, 0.1, 0.1)

    class Toggle(_Base):
        name, complement = "toggle.flip", "toggle.flip"

    def not_a_class():
        pass
"""


def make_distribution(root: Path, dist: str, version: str, entry_points: dict[str, str],
                      modules: dict[str, str]) -> list[metadata.EntryPoint]:
    """Write modules and a .dist-info under ``root``; return its entry points, as installed."""
    for module, source in modules.items():
        (root / f"{module}.py").write_text(textwrap.dedent(source))
    info = root / f"{dist.replace('-', '_')}-{version}.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: {version}\n")
    lines = "\n".join(f"{name} = {value}" for name, value in entry_points.items())
    (info / "entry_points.txt").write_text(f"[{ENTRY_POINT_GROUP}]\n{lines}\n")
    (found,) = [d for d in metadata.distributions(path=[str(root)]) if d.metadata["Name"] == dist]
    return list(found.entry_points.select(group=ENTRY_POINT_GROUP))


@pytest.fixture
def plugin_dir(tmp_path, monkeypatch):
    monkeypatch.syspath_prepend(str(tmp_path))
    return tmp_path


def registry_of(plugin_dir: Path, entry_points: dict[str, str], *, dist: str = "fake-plugins",
                version: str = "2.1", module: str = "fake_skills_good") -> SkillRegistry:
    eps = make_distribution(plugin_dir, dist, version, entry_points, {module: GOOD_MODULE})
    return SkillRegistry(eps)


def test_good_pair_is_registered_with_its_source(plugin_dir):
    """A pair registered through entry points is listed, paired and traced to its distribution."""
    reg = registry_of(plugin_dir, {"button.press": "fake_skills_good:Press",
                                   "button.release": "fake_skills_good:Release"})
    assert reg.names() == ["button.press", "button.release"]
    assert reg.broken == []
    assert reg.pair("button.press") == ("button.press", "button.release")
    assert reg.get("button.release").__name__ == "Release"
    src = reg.source("button.press")
    assert (src.distribution, src.version) == ("fake-plugins", "2.1")
    assert str(src) == "fake-plugins 2.1"
    assert "button.press" in reg and len(reg) == 2
    assert reg.pairs() == [("button.press", "button.release")]


def test_create_validates_parameters(plugin_dir):
    """create() builds an instance with its parameters; a bad one is a ConfigError naming it."""
    reg = registry_of(plugin_dir, {"button.press": "fake_skills_good:Press",
                                   "button.release": "fake_skills_good:Release"})
    assert reg.create("button.press", speed=0.3).config == {"speed": 0.3}
    with pytest.raises(ConfigError, match="'sped'.*did you mean 'speed'"):
        reg.create("button.press", sped=0.3)
    with pytest.raises(ConfigError, match="'speed'"):
        reg.create("button.press", speed="fast")


def test_validate_checks_params_with_file_and_line(plugin_dir):
    """validate() checks a tree's params without building the skill; errors carry file:line."""
    reg = registry_of(plugin_dir, {"button.press": "fake_skills_good:Press",
                                   "button.release": "fake_skills_good:Release"})
    assert reg.validate("button.press", {}) == {"speed": 0.1}
    with pytest.raises(ConfigError, match=r"^tree.yaml:12: parameter 'speed' of skill "
                                          r"'button.press' must be >= 0.0"):
        reg.validate("button.press", {"speed": -1.0}, path="tree.yaml", lines={"speed": 12})


def test_unknown_name_lists_valid_names_and_suggests(plugin_dir):
    """get() of an unknown name raises PluginError with a did-you-mean and the valid names."""
    reg = registry_of(plugin_dir, {"button.press": "fake_skills_good:Press",
                                   "button.release": "fake_skills_good:Release"})
    with pytest.raises(PluginError) as err:
        reg.get("button.pres")
    assert "did you mean 'button.press'" in str(err.value)
    assert "button.release" in str(err.value)


def test_import_failure_is_reported_not_raised(plugin_dir):
    """A plugin whose module raises at import lands in broken with the exception text."""
    (plugin_dir / "fake_skills_crash.py").write_text("raise RuntimeError('no driver for the arm')\n")
    (plugin_dir / "fake_skills_exit.py").write_text("import sys\nsys.exit(3)\n")
    reg = registry_of(plugin_dir, {"crash.on": "fake_skills_crash:On",
                                   "missing.on": "fake_skills_nowhere:On",
                                   "exits.on": "fake_skills_exit:On"})
    reasons = {b.name: b for b in reg.broken}
    assert reg.names() == []
    assert "RuntimeError: no driver for the arm" in reasons["crash.on"].found
    assert "ModuleNotFoundError" in reasons["missing.on"].found
    assert "SystemExit" in reasons["exits.on"].found
    assert reasons["crash.on"].entry_point == "crash.on = fake_skills_crash:On"
    assert reasons["crash.on"].dist == "fake-plugins 2.1"
    assert "importable" in reasons["crash.on"].expected


@pytest.mark.parametrize("entry, expected, found", [
    ("fake_skills_good:not_a_class", "subclass of skills.Skill", "function"),
    ("fake_skills_good:NoSigma", "search_sigma", "none"),
    ("fake_skills_good:Abstract", "verify() implemented", "abstract methods"),
    ("fake_skills_good", "subclass of skills.Skill", "module fake_skills_good"),
])
def test_malformed_plugin_says_expected_and_found(plugin_dir, entry, expected, found):
    """Not a Skill subclass, no search_sigma, still abstract: broken with expected/found."""
    reg = registry_of(plugin_dir, {"x.on": entry})
    assert reg.names() == []
    assert any(expected in b.expected and found in b.found for b in reg.broken), reg.broken


def test_name_must_match_entry_point(plugin_dir):
    """An entry point whose name differs from the class's name is broken."""
    reg = registry_of(plugin_dir, {"button.push": "fake_skills_good:Press",
                                   "button.release": "fake_skills_good:Release"})
    (b, *rest) = [b for b in reg.broken if b.name == "button.push"]
    assert "entry-point name 'button.push'" in b.expected and "'button.press'" in b.found
    assert "button.push" not in reg


def test_missing_complement_is_broken_with_suggestion(plugin_dir):
    """A skill whose complement is not registered is broken; the message suggests a name."""
    reg = registry_of(plugin_dir, {"lonely.on": "fake_skills_good:Lonely",
                                   "button.press": "fake_skills_good:Press",
                                   "button.release": "fake_skills_good:Release"})
    (b,) = reg.broken
    assert b.name == "lonely.on"
    assert b.expected == "complement 'lonely.of' registered"
    assert "button.press" in b.found
    assert reg.names() == ["button.press", "button.release"]
    with pytest.raises(PluginError, match="installed but broken"):
        reg.get("lonely.on")


def test_complement_that_does_not_point_back_is_broken(plugin_dir):
    """A skill whose complement's complement is another skill is broken; the pair stays."""
    reg = registry_of(plugin_dir, {"unfaithful.on": "fake_skills_good:Unfaithful",
                                   "button.press": "fake_skills_good:Press",
                                   "button.release": "fake_skills_good:Release"})
    (b,) = reg.broken
    assert b.name == "unfaithful.on"
    assert "complement of 'button.press' to be 'unfaithful.on'" in b.expected
    assert "'button.release'" in b.found


def test_broken_complement_cascades(plugin_dir):
    """When one half of a pair is broken, the other half is reported broken too, with why."""
    reg = registry_of(plugin_dir, {"button.press": "fake_skills_good:Press",
                                   "button.release": "fake_skills_nowhere:Release"})
    assert reg.names() == []
    press = [b for b in reg.broken if b.name == "button.press"][0]
    assert "broken plugin" in press.found and "ModuleNotFoundError" in press.found


def test_duplicate_name_keeps_the_builtin(plugin_dir):
    """Two distributions registering one name: the homeskills built-in wins, the other is broken."""
    theirs = make_distribution(plugin_dir, "aaa-thirdparty", "9.0",
                               {"touch.on": "fake_skills_dupe:TouchOn"},
                               {"fake_skills_dupe": "from skills.testing import TouchOn\n"})
    home = plugin_dir / "home"
    home.mkdir()
    ours = make_distribution(home, "homeskills", "0.1.0",
                             {"touch.on": "skills.testing:TouchOn",
                              "touch.off": "skills.testing:TouchOff"}, {})
    reg = SkillRegistry(theirs + ours)
    assert reg.names() == ["touch.off", "touch.on"]
    assert reg.source("touch.on").distribution == "homeskills"
    (b,) = reg.broken
    assert b.dist == "aaa-thirdparty 9.0" and "unique skill name" in b.expected
    assert "homeskills" in b.found


def test_self_complementary_toggle_is_allowed(plugin_dir):
    """A skill that is its own complement (a push-button toggle) registers."""
    reg = registry_of(plugin_dir, {"toggle.flip": "fake_skills_good:Toggle"})
    assert reg.names() == ["toggle.flip"] and reg.pair("toggle.flip") == ("toggle.flip",) * 2


def test_hand_made_entry_points_and_classes():
    """Entry points built by hand (no distribution) and from_classes() both register."""
    eps = [metadata.EntryPoint("touch.on", "skills.testing:TouchOn", ENTRY_POINT_GROUP),
           metadata.EntryPoint("touch.off", "skills.testing:TouchOff", ENTRY_POINT_GROUP)]
    reg = SkillRegistry(eps)
    assert reg.names() == ["touch.off", "touch.on"]
    assert reg.source("touch.on").distribution == "(not installed)"
    assert SkillRegistry.from_classes([TouchOn, TouchOff]).names() == ["touch.off", "touch.on"]
    assert SkillRegistry.from_classes([TouchOn]).broken[0].name == "touch.on"


def test_discover_reads_installed_metadata_without_raising():
    """discover() over the real installation never raises; every entry is usable or explained."""
    reg = SkillRegistry.discover()
    installed = {ep.name for ep in metadata.entry_points(group=ENTRY_POINT_GROUP)}
    explained = set(reg.names()) | {b.name for b in reg.broken}
    assert installed <= explained
    assert all(b.expected and b.found for b in reg.broken)
