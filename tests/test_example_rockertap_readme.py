"""The task tree in examples/homeskills-rockertap/README.md works as written."""
import importlib.metadata as metadata
import re
import sys
from pathlib import Path

import yaml

from executive.loader import load_tree, parse_tree
from executive.wiring import load_home
from skills.registry import SkillRegistry

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "homeskills-rockertap"


def test_the_readme_tour_stop_and_tree_load_with_the_plugin(tmp_path, monkeypatch):
    """The README's tour stop, spliced into hrl_lab, and its tree validate and build with the
    rocker_tap pair registered; the tree's params reach the skill."""
    monkeypatch.syspath_prepend(str(EXAMPLE))
    blocks = re.findall(r"```yaml\n(.*?)```", (EXAMPLE / "README.md").read_text(), flags=re.S)
    stop_block, tree_block = blocks
    home_data = yaml.safe_load(load_home("hrl_lab").path.read_text())
    home_data["tour"] = yaml.safe_load(stop_block)["tour"]
    home_file = tmp_path / "my_lab.yaml"
    home_file.write_text(yaml.safe_dump(home_data, sort_keys=False))
    tree = tmp_path / "tap.yaml"
    tree.write_text(tree_block)
    eps = [*metadata.entry_points(group="homeskills.skills"),
           metadata.EntryPoint("rocker_tap.on", "homeskills_rockertap.tap:RockerTapOn",
                               "homeskills.skills"),
           metadata.EntryPoint("rocker_tap.off", "homeskills_rockertap.tap:RockerTapOff",
                               "homeskills.skills")]
    registry = SkillRegistry(eps)
    assert "rocker_tap.on" in registry, registry.broken
    home = load_home(home_file)
    root = load_tree(tree, home=home, registry=registry)
    acts = [n for n in root.iterate() if type(n).__name__ == "Act"
            and n.config["skill"] == "rocker_tap.on"]
    assert acts and acts[0].config["params"] == {"tap_speed": 0.3, "press_depth": 0.015}
    assert parse_tree(tree, home=home, registry=registry).config["tries"] == 3
    assert "homeskills_rockertap" in sys.modules
