"""docs/skill-plugins.md stays true: its example code runs and passes the skill contract."""
from __future__ import annotations

import re
from pathlib import Path

from skills.testing import check_skill

DOC = Path(__file__).resolve().parents[1] / "docs" / "skill-plugins.md"


def python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", DOC.read_text(encoding="utf-8"), flags=re.S)


def test_minimal_example_runs_and_meets_the_contract():
    """The 'minimal pair' code block defines a pair that passes check_skill."""
    namespace: dict = {"__name__": "skill_plugins_doc_example"}
    exec(compile(python_blocks()[0], str(DOC), "exec"), namespace)
    on, off = namespace["RockerTapOn"], namespace["RockerTapOff"]
    check_skill(on, complement_cls=off)
    check_skill(off, complement_cls=on)


def test_minimal_example_is_the_example_module():
    """The minimal example in the docs is the example plugin's module, not a drifting copy."""
    example = (DOC.parents[1] / "examples" / "homeskills-rockertap" / "homeskills_rockertap"
               / "tap.py").read_text(encoding="utf-8")
    assert python_blocks()[0].strip() in example
