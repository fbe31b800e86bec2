"""The open node catalog: built-ins and user behaviours through `homeskills.nodes`."""
import importlib.metadata as metadata

import py_trees
import pytest

from executive import docs
from executive.catalog import STRUCTURE, node_catalog
from executive.interop import palette_xml
from executive.loader import load_tree, parse_tree
from executive.noderegistry import NodeRegistry
from executive.nodes import LEAF_NODES
from executive.runner import run_tree
from executive.schema import tree_schema
from executive.subtrees import SUBTREES
from executive.wiring import load_home
from homeskills.errors import ConfigError
from skills.params import REQUIRED
from skills.registry import SkillRegistry

GROUP = "homeskills.nodes"


def registry_with(*extra):
    """The installed nodes plus hand-made entry points (name, value)."""
    eps = [*metadata.entry_points(group=GROUP),
           *(metadata.EntryPoint(n, v, GROUP) for n, v in extra)]
    return NodeRegistry(eps)


def tree_file(tmp_path, text):
    path = tmp_path / "tree.yaml"
    path.write_text(text)
    return path


def test_the_built_in_leaves_and_subtrees_come_through_the_entry_points():
    """Every leaf class and subtree is registered by homeskills itself, nothing is broken."""
    nodes = NodeRegistry.discover()
    assert nodes.broken == []
    assert set(nodes.names()) == {c.kind for c in LEAF_NODES} | set(SUBTREES)
    assert {str(nodes.source(n)).split()[0] for n in nodes} == {"homeskills"}
    assert set(node_catalog()) == set(STRUCTURE) | set(nodes.names())


def test_a_user_behaviour_is_usable_in_a_yaml_tree(tmp_path):
    """Registered by entry point, it is validated, built, set up with the handles and run."""
    nodes = registry_with(("wait_ticks", "_node_plugins:WaitTicks"))
    path = tree_file(tmp_path, "tree:\n  sequence:\n    memory: true\n    children:\n"
                               "      - wait_ticks: {ticks: 3, name: pause}\n")
    root = load_tree(path, nodes=nodes)
    result = run_tree(root)
    leaf = root.children[0]
    assert result.ok and result.ticks == 3 and leaf.name == "pause"
    assert {"robot", "store", "context", "home"} <= set(leaf.seen_handles)
    bad = tree_file(tmp_path, "tree:\n  wait_ticks: {tiks: 3}\n")
    with pytest.raises(ConfigError, match=r"tree.yaml:2:16: .*parameter 'tiks' is not known to "
                                          r"node 'wait_ticks' — did you mean 'ticks'\?"):
        parse_tree(bad, nodes=nodes)


def test_a_broken_node_plugin_is_named_installed_but_broken(tmp_path):
    """A tree using a plugin that fails to import says so, instead of 'not a registered node'."""
    nodes = registry_with(("gone_node", "no_such_module:Gone"))
    path = tree_file(tmp_path, "tree:\n  gone_node: {}\n")
    with pytest.raises(ConfigError) as err:
        parse_tree(path, nodes=nodes)
    text = str(err.value)
    assert "tree.yaml:2:3" in text and "tree node 'gone_node' is installed but broken" in text
    assert "ModuleNotFoundError" in text


@pytest.mark.parametrize("name, value, expected", [
    ("reserved_name", "_node_plugins:ReservedName", "no parameter named"),
    ("no_kind", "_node_plugins:NoKind", "class attribute 'kind'"),
    ("not_a_node", "_node_plugins:NOT_A_NODE", "py_trees.behaviour.Behaviour subclass"),
    ("other_name", "_node_plugins:WaitTicks", "entry-point name 'other_name'"),
])
def test_the_node_contract_is_checked_at_discovery(name, value, expected):
    nodes = registry_with((name, value))
    assert name not in nodes
    assert any(b.name == name and expected in b.reason for b in nodes.broken), nodes.broken


def test_docs_schema_and_palette_list_a_registered_plugin():
    """The generated reference, the JSON Schema and the Groot2 palette include the plugin."""
    catalog = node_catalog(registry_with(("wait_ticks", "_node_plugins:WaitTicks")))
    page = docs.render(catalog)
    assert "### `wait_ticks`" in page and "`ticks` (integer, default 2" in page
    assert "*Registered by the `(not installed)` distribution.*" in page
    kinds = tree_schema(catalog)["$defs"]["node"]["properties"]
    assert kinds["wait_ticks"]["anyOf"][0]["properties"]["ticks"]["maximum"] == 100
    assert '<Action ID="wait_ticks">' in palette_xml(catalog)


def _example(param, home):
    if param.name == "device":
        return "orange_switch"
    if param.name == "skill":
        return "light_switch.down"
    if param.choices:
        return param.choices[0]
    return {int: 1, float: 0.5, bool: True, str: "x", list: [0.0, 0.0, 0.0], dict: {}}[param.type]


@pytest.mark.parametrize("kind", sorted(NodeRegistry.discover().names()))
def test_every_registered_node_builds_from_its_declared_parameters(kind):
    """The contract over every registered node: built with its required parameters only, it is
    a py_trees behaviour with a name, and every declared default (but None) passes its own
    check."""
    home, registry = load_home("aware_home"), SkillRegistry.discover()
    node = node_catalog()[kind]
    for p in node.parameters:
        if not p.required and p.default is not None:          # None: "not given"
            assert p.check(p.default) == p.default
    config = {p.name: (_example(p, home) if p.required else p.default) for p in node.parameters}
    from executive.subtrees import BuildEnv
    built = node.build(BuildEnv(home, registry), "", config, [])
    assert isinstance(built, py_trees.behaviour.Behaviour) and built.name
    assert REQUIRED not in config.values()
