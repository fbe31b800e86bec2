"""Groot2 / BehaviorTree.CPP v4 XML both ways, the palette, and the JSON Schema of tree files."""
import json
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import jsonschema
import pytest
import yaml

from executive import docs
from executive.catalog import node_catalog
from executive.interop import palette_xml, spec_to_xml, tree_to_yaml, xml_to_tree
from executive.loader import TREES_DIR, parse_tree
from executive.schema import SCHEMA_PATH
from executive.wiring import load_home
from homeskills.errors import ConfigError
from skills.registry import SkillRegistry

SHIPPED = sorted(TREES_DIR.glob("*.yaml"))


def shape(spec):
    """A spec without where it was written: kind, name, parameters, children."""
    return (spec.kind, spec.name, spec.config, [shape(c) for c in spec.children])


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_every_shipped_tree_survives_yaml_to_xml_and_back(path, tmp_path):
    """YAML -> BT.CPP v4 XML -> YAML gives the same tree (includes become SubTrees and come
    back inlined), valid against aware_home and the installed skills."""
    home, registry = load_home("aware_home"), SkillRegistry.discover()
    spec = parse_tree(path, home=home, registry=registry)
    xml_path = tmp_path / f"{path.stem}.xml"
    xml_path.write_text(spec_to_xml(spec))
    root = ET.parse(xml_path).getroot()
    assert root.get("BTCPP_format") == "4" and root.get("main_tree_to_execute") == path.stem
    back = tmp_path / f"{path.stem}.yaml"
    back.write_text(tree_to_yaml(xml_to_tree(xml_path)))
    assert shape(parse_tree(back, home=home, registry=registry)) == shape(spec)


def test_an_include_becomes_a_subtree_with_its_own_behavior_tree():
    xml = spec_to_xml(parse_tree(TREES_DIR / "evening_routine.yaml"))
    root = ET.fromstring(xml)
    assert [t.get("ID") for t in root.findall("BehaviorTree")] == ["evening_routine",
                                                                   "close_drawers"]
    assert root.find(".//SubTree").get("ID") == "close_drawers"
    assert [m.get("ID") for m in root.find("TreeNodesModel")] == ["operate"]


def test_the_palette_declares_every_leaf_and_subtree_with_its_ports():
    """Groot2's TreeNodesModel: one model per registered node, a port per parameter with its
    type, default and description; conditions as Condition."""
    models = ET.fromstring(palette_xml()).find("TreeNodesModel")
    by_id = {m.get("ID"): m for m in models}
    catalog = node_catalog()
    assert set(by_id) == {k for k, n in catalog.items() if n.category in ("leaf", "subtree")}
    assert by_id["converged"].tag == "Condition" and by_id["act"].tag == "Action"
    ports = {p.get("name"): p for p in by_id["operate"].findall("input_port")}
    assert set(ports) == {p.name for p in catalog["operate"].parameters}
    assert ports["tries"].get("type") == "int" and ports["tries"].get("default") == "3"
    assert ports["skip_if_done"].get("default") == "true"
    assert "device" in ports and ports["device"].get("default") is None       # required
    assert ports["tries"].text == "executions at most"


@pytest.mark.parametrize("body, message", [
    ('<BehaviorTree ID="m"><Sequence><Delay delay_msec="5"><AlwaysSuccess/></Delay>'
     '</Sequence></BehaviorTree>', r"t.xml:1: <Delay> has no homeskills equivalent"),
    ('<BehaviorTree ID="m">\n<operate device="{dev}" skill="drawer.open"/></BehaviorTree>',
     r"t.xml:2: <operate> port 'device' reads the blackboard"),
    ('<BehaviorTree ID="m">\n\n<operate device="d" skill="s" tries="many"/></BehaviorTree>',
     r"t.xml:3: <operate>: attribute 'tries'=\"many\" is not a valid integer"),
    ('<BehaviorTree ID="m"><operate device="d" skill="s" colour="red"/></BehaviorTree>',
     r"attribute 'colour' is not supported"),
    ('<BehaviorTree ID="m"><SubTree ID="m"/></BehaviorTree>', r"SubTree cycle: m -> m"),
    ('<BehaviorTree ID="m"><Sequence>', r"t.xml:1:\d+: XML syntax error"),
])
def test_xml_that_homeskills_cannot_run_is_one_located_error(tmp_path, body, message):
    path = tmp_path / "t.xml"
    path.write_text(f'<root BTCPP_format="4" main_tree_to_execute="m">{body}</root>')
    with pytest.raises(ConfigError, match=message):
        xml_to_tree(path)


def test_convert_cli_both_ways_and_never_overwrites(tmp_path):
    run = lambda *a: subprocess.run([sys.executable, "-m", "executive", "convert", *a],  # noqa
                                    capture_output=True, text=True, timeout=120)
    xml, back = tmp_path / "op.xml", tmp_path / "op.yaml"
    first = run("operate", "--out", str(xml), "--world", "aware_home")
    assert first.returncode == 0 and xml.exists(), first.stderr
    second = run(str(xml), "--out", str(back))
    assert second.returncode == 0, second.stderr
    assert yaml.safe_load(back.read_text())["tree"]["operate"]["device"] == "orange_switch"
    again = run("operate", "--out", str(xml))
    assert again.returncode == 2 and "already exists" in again.stderr
    assert again.stderr.count("\n") == 1


def test_the_schema_accepts_every_shipped_tree_and_rejects_mistakes():
    """yaml-language-server's view: shipped trees validate; a typo, a missing required
    parameter, an out-of-range value and an unknown kind do not."""
    schema = json.loads(SCHEMA_PATH.read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    for path in SHIPPED:
        assert not list(validator.iter_errors(yaml.safe_load(path.read_text()))), path
        assert path.read_text().startswith("# yaml-language-server: $schema=../task-tree")
    for bad in ("tree: {operate: {device: x, skil: y}}", "tree: {operate: {device: x}}",
                "tree: {operate: {device: x, skill: y, tries: 0}}", "tree: {operat: {}}",
                "tree: {sequence: {children: [{verify: {device: a, skill: b}}]}}",
                "tree: {inverter: {}, verify: {device: a, skill: b}}"):
        assert list(validator.iter_errors(yaml.safe_load(bad))), bad


def test_generated_files_are_up_to_date():
    """docs/task-trees.md and executive/task-tree.schema.json equal what the code generates."""
    for path, text in docs.generated_files().items():
        assert Path(path).read_text(encoding="utf-8") == text, f"{path}: python -m executive.docs"
