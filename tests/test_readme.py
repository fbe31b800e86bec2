"""The README's examples work as printed."""
import re
from pathlib import Path

from executive.loader import load_tree
from skills.registry import SkillRegistry
from skills.testing import check_skill
from worlds import load_home

README = Path(__file__).resolve().parents[1] / "README.md"


def _blocks(lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", README.read_text(), flags=re.S)


def test_readme_skill_example_passes_the_contract():
    """The plugin in the README is a complete skill that passes skills.testing.check_skill."""
    namespace: dict = {}
    exec(compile(_blocks("python")[0], "README.md", "exec"), namespace)
    check_skill(namespace["DoorbellPress"])


def test_readme_task_tree_loads_against_aware_home(tmp_path):
    """The task tree in the README is valid for aware_home and the built-in skills."""
    path = tmp_path / "tree.yaml"
    path.write_text(_blocks("yaml")[0])
    root = load_tree(path, home=load_home("aware_home"), registry=SkillRegistry.discover())
    assert len(list(root.iterate())) > 3
