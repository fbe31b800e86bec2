"""``python -m executive.docs``: write the generated reference — ``docs/task-trees.md`` (every
node and its parameters) and ``executive/task-tree.schema.json`` (the JSON Schema of tree files)
— from the node catalog."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from executive.catalog import NAME_PARAM, node_catalog
from executive.interop import BTCPP_NAMES
from executive.loader import TREES_DIR
from executive.schema import SCHEMA_PATH, schema_text

__all__ = ["render", "main", "DOC_PATH", "generated_files"]

DOC_PATH = Path(__file__).resolve().parent.parent / "docs" / "task-trees.md"
_TITLES = {"composite": "Composites", "decorator": "Decorators",
           "subtree": "Subtrees (the paper's algorithm)", "leaf": "Leaf nodes"}

_INTRO = """\
A task tree is a YAML file with one node under `tree:`. A node is a mapping with one key, its
type; the value holds its parameters, `children:` (a list of nodes) for composites, `child:` (one
node) for decorators. `include: FILE` stands for another file's tree (relative path; cycles are an
error). Every node also takes `{name}`. The loader checks the whole file — node types,
parameters, devices and skills against the home and the installed skills — before building
anything, and names `file:line:column` and the node's path on an error. A tree file is at most
1 MB, nested at most 200 mappings/lists deep and 32 includes deep.""".replace("\n", " ")

_PLUGINS = """\
## Your own nodes

Any py_trees behaviour can be a node of a YAML tree. Give the class a `kind` (its YAML name),
`parameters` (a tuple of `skills.Param`: name, type, default, one-line description, range or
choices) and a `summary`, and register it in the entry-point group `homeskills.nodes` of your
package's `pyproject.toml`:

```python
import py_trees
from skills import Param

class WaitForPerson(py_trees.behaviour.Behaviour):
    \"\"\"Wait until a person says go (here: a fixed number of ticks).\"\"\"
    kind = "wait_for_person"
    summary = "RUNNING for `ticks` ticks, then SUCCESS."
    parameters = (Param("ticks", int, 10, "ticks to wait", low=1),)

    def __init__(self, name=None, ticks=10):
        super().__init__(name=name or self.kind)
        self.ticks = ticks

    def initialise(self):
        self.count = 0

    def update(self):
        self.count += 1
        self.feedback_message = f"waited {self.count}/{self.ticks}"
        done = self.count >= self.ticks
        return py_trees.common.Status.SUCCESS if done else py_trees.common.Status.RUNNING
```

```toml
[project.entry-points."homeskills.nodes"]
wait_for_person = "my_package.nodes:WaitForPerson"
```

The loader then checks its parameters like any other node's (`wait_for_person: {ticks: 5}`),
this page lists it when regenerated (`python -m executive.docs`), the Groot2 palette and the
JSON Schema include it. Its `setup(**handles)` receives the runtime handles (`robot`, `store`,
`context`, `home`, `rng`, `settings`, ...); subclass `executive.nodes.ExecutiveNode` to get them
as properties, a derived default name, and faults reported as FAILURE with the reason. A
composed subtree registers an `executive.subtrees.Subtree` (kind, summary, parameters, build)
instead. A plugin that fails to import or breaks this contract is listed with its reason by
`python -m executive plugins`, and a tree that uses it gets "tree node 'x' is installed but
broken: ...".
"""

_TOOLS = """\
## Editors, Groot2 and BehaviorTree.CPP

- **Completion and checking in an editor**: start a tree file with
  `# yaml-language-server: $schema=PATH/task-tree.schema.json` (the shipped trees point at
  `../task-tree.schema.json`); `python -m executive schema` prints the schema, which ships in the
  package as `executive/task-tree.schema.json`.
- **Groot2's palette**: `python -m executive palette --out homeskills-nodes.xml` writes every
  node below as a BehaviorTree.CPP `<TreeNodesModel>` (ports with type, default and description).
- **BehaviorTree.CPP v4 XML**: `python -m executive convert TREE.yaml --out TREE.xml` and back
  (`convert TREE.xml --out TREE.yaml`); an `include:` becomes a `<SubTree>` and its own
  `<BehaviorTree>`. The structural nodes map to BT.CPP's own:
"""


def _node_section(node) -> list[str]:
    out = [f"### `{node.kind}`", "", node.summary or "(no summary)", ""]
    if node.source != "homeskills":
        out += [f"*Registered by the `{node.source}` distribution.*", ""]
    params = list(node.parameters)
    if node.takes_children:
        out.append("- `children` (list of nodes, required)")
    if node.takes_child:
        out.append("- `child` (one node, required)")
    out += [f"- {p.describe().replace(p.name, f'`{p.name}`', 1)}" for p in params]
    if not params and not (node.takes_children or node.takes_child):
        out.append("- no parameters")
    return out + [""]


def render(catalog=None) -> str:
    """The whole reference page as Markdown (deterministic for one set of installed nodes)."""
    catalog = catalog if catalog is not None else node_catalog()
    out = ["# Task trees", "",
           "<!-- generated by `python -m executive.docs` from the declared node parameters; "
           "do not edit -->", "", _INTRO.format(name=NAME_PARAM.name), "",
           "```yaml", "tree:", "  sequence:", "    memory: true", "    children:",
           "      - operate: {device: orange_switch, skill: light_switch.down, tries: 3}",
           "      - include: close_drawers.yaml", "```", "",
           "Check a file with `python -m executive.show FILE` or `python -m executive.run FILE "
           "--check`. Leaves and subtrees are plugins of the entry-point group "
           "`homeskills.nodes` — homeskills registers its own there exactly as a third-party "
           "package registers a py_trees behaviour with declared parameters (see "
           "[Your own nodes](#your-own-nodes)); `python -m executive plugins` lists them "
           "all.", ""]
    for category, title in _TITLES.items():
        out += [f"## {title}", ""]
        for node in catalog.values():
            if node.category == category:
                out += _node_section(node)
    out.append(_PLUGINS)
    out.append(_TOOLS)
    out += ["| homeskills | BehaviorTree.CPP v4 |", "|---|---|"]
    out += [f"| {ours} | {theirs} |" for ours, theirs in BTCPP_NAMES]
    out += ["", "## Shipped trees (`executive/trees/`)", ""]
    for path in sorted(TREES_DIR.glob("*.yaml")):
        out += [f"### `{path.name}`", "", "```yaml", path.read_text(encoding="utf-8").rstrip(),
                "```", ""]
    return "\n".join(out).rstrip() + "\n"


def generated_files() -> dict[Path, str]:
    """Every generated file and the text it must hold."""
    return {DOC_PATH: render(), SCHEMA_PATH: schema_text()}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m executive.docs", description=__doc__)
    p.add_argument("--check", action="store_true", help="exit 1 if a committed file is stale")
    args = p.parse_args(argv)
    stale = 0
    for path, text in generated_files().items():
        current = path.read_text(encoding="utf-8") if path.exists() else ""
        if args.check:
            if current != text:
                print(f"{path} is out of date: run python -m executive.docs", file=sys.stderr)
                stale += 1
            continue
        path.write_text(text, encoding="utf-8")
        print(f"wrote {path}")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
