"""YAML task trees: the bad-file corpus through the CLI, the shipped trees, the docs page."""
import re
import subprocess
import sys
from pathlib import Path

import pytest

from executive import docs
from executive.loader import TREES_DIR, load_tree
from executive.wiring import load_home
from skills.registry import SkillRegistry

CORPUS = sorted((Path(__file__).parent / "trees").glob("*.yaml"))


def expected(path: Path) -> tuple[str, int]:
    m = re.match(r"# expect-line: (\d+)(?: in (\S+))?", path.read_text().splitlines()[0])
    return (m.group(2) or path.name), int(m.group(1))


def test_the_corpus_is_large_enough():
    """At least 15 bad files, each stating its expected line."""
    assert len(CORPUS) >= 15 and all(expected(p) for p in CORPUS)


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: p.stem)
def test_bad_file_gives_one_line_naming_file_and_line(path):
    """The CLI exits non-zero with exactly one stderr line naming file:line, no traceback."""
    proc = subprocess.run([sys.executable, "-m", "executive.run", str(path), "--check"],
                          capture_output=True, text=True, timeout=120)
    lines = proc.stderr.strip().splitlines()
    name, line = expected(path)
    assert proc.returncode != 0
    assert len(lines) == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    assert f"{name}:{line}:" in lines[0] or lines[0].endswith(f"{name}:{line}"), lines[0]


def test_shipped_trees_load_against_aware_home():
    """Every shipped tree validates and builds against aware_home and the installed skills."""
    home, registry = load_home("aware_home"), SkillRegistry.discover()
    for path in TREES_DIR.glob("*.yaml"):
        root = load_tree(path, home=home, registry=registry)
        assert root.name and list(root.iterate())


def test_show_prints_the_tree():
    """`show` renders the operate tree with its retry loop."""
    proc = subprocess.run([sys.executable, "-m", "executive.show", "operate"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and "retry light_switch.down" in proc.stdout
    assert "act(orange_switch, light_switch.down)" in proc.stdout


def test_docs_page_is_up_to_date():
    """docs/task-trees.md equals what `python -m executive.docs` generates."""
    assert docs.DOC_PATH.read_text(encoding="utf-8") == docs.render()
