"""Groot2 and BehaviorTree.CPP: the node catalog as a ``<TreeNodesModel>`` palette, and task
trees as BT.CPP v4 XML — both ways.

The structure maps to BT.CPP's own nodes (:data:`BTCPP_NAMES`); a leaf or subtree becomes an
element named after its YAML kind with its parameters as attributes (lists and mappings as
BT.CPP's ``json:`` values); an ``include:`` becomes a ``<SubTree ID=...>`` with its own
``<BehaviorTree>``. XML read back is checked element by element and fails with one located line
(``file:line``) on anything homeskills cannot run.
"""
from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from xml.parsers import expat
from pathlib import Path
from typing import Any, Mapping

import yaml

from executive.catalog import NodeType, node_catalog
from executive.loader import NodeSpec
from homeskills.errors import ConfigError

__all__ = ["palette_xml", "spec_to_xml", "xml_to_tree", "tree_to_yaml", "BTCPP_NAMES",
           "CONDITION_KINDS"]

BTCPP_NAMES = (
    ("`sequence` (memory: true)", "`Sequence`"),
    ("`sequence` (memory: false)", "`ReactiveSequence`"),
    ("`selector` (memory: true)", "`Fallback`"),
    ("`selector` (memory: false)", "`ReactiveFallback`"),
    ("`parallel` (policy: all / one)",
     '`Parallel` success_count="-1" failure_count="1" / success_count="1" failure_count="-1"'),
    ("`retry` (tries)", "`RetryUntilSuccessful` (num_attempts)"),
    ("`repeat` (times)", "`Repeat` (num_cycles)"),
    ("`timeout` (seconds)", "`Timeout` (msec)"),
    ("`inverter`", "`Inverter`"),
    ("`force_success`", "`ForceSuccess`"),
    ("`include: FILE`", '`<SubTree ID="FILE-stem"/>` + `<BehaviorTree ID="FILE-stem">`'),
    ("any other node `kind`", "`<kind param=\"value\" .../>` (an Action or Condition)"),
)

CONDITION_KINDS = ("converged", "labelled", "applicable", "already_done", "all_poses_converged",
                   "practising")
"""Built-in leaves that only ask a question (Groot2 draws them as Conditions)."""

_CPP_TYPES = {str: "std::string", int: "int", float: "double", bool: "bool", list: "std::string",
              dict: "std::string"}
_DECORATORS = {"retry": ("RetryUntilSuccessful", "tries", "num_attempts"),
               "repeat": ("Repeat", "times", "num_cycles")}


# --- values -----------------------------------------------------------------------------------
def _text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, dict)):
        return "json:" + json.dumps(value, separators=(",", ":"))
    return str(value)


def _value(param, text: str) -> Any:
    """An attribute's text as the parameter's type; ValueError saying what was expected."""
    if param.type is bool:
        if text not in ("true", "false"):
            raise ValueError("expected true or false")
        return text == "true"
    if param.type in (list, dict):
        if not text.startswith("json:"):
            raise ValueError(f"expected a json: {param.type_name}")
        try:
            value = json.loads(text[5:])
        except json.JSONDecodeError as exc:
            raise ValueError(f"bad JSON: {exc.msg}") from None
        if not isinstance(value, param.type):
            raise ValueError(f"expected a json: {param.type_name}")
        return value
    try:
        return param.type(text) if param.type in (int, float) else text
    except ValueError:
        raise ValueError(f"expected {'an' if param.type is int else 'a'} "
                         f"{param.type_name}") from None


# --- palette ----------------------------------------------------------------------------------
def _bt_type(node: NodeType) -> str:
    declared = getattr(node.plugin, "bt_type", None)
    if declared in ("Action", "Condition"):
        return declared
    return "Condition" if node.kind in CONDITION_KINDS else "Action"


def _model(node: NodeType) -> ET.Element:
    element = ET.Element(_bt_type(node), {"ID": node.kind})
    for p in node.parameters:
        attrs = {"name": p.name, "type": _CPP_TYPES.get(p.type, "std::string")}
        if not p.required:
            attrs["default"] = _text(p.default) if p.default is not None else ""
        port = ET.SubElement(element, "input_port", attrs)
        port.text = p.description
    if node.summary:
        meta = ET.SubElement(element, "MetadataFields")
        ET.SubElement(meta, "Metadata", {"description": node.summary})
    return element


def _document(root: ET.Element) -> str:
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="unicode") + "\n"


def palette_xml(catalog: Mapping[str, NodeType] | None = None) -> str:
    """Every registered leaf and subtree as a BT.CPP v4 ``<TreeNodesModel>`` (Groot2 imports it
    as its palette); the structural nodes are BT.CPP built-ins and not repeated."""
    catalog = catalog if catalog is not None else node_catalog()
    root = ET.Element("root", {"BTCPP_format": "4"})
    models = ET.SubElement(root, "TreeNodesModel")
    for kind in sorted(catalog):
        if catalog[kind].category in ("leaf", "subtree"):
            models.append(_model(catalog[kind]))
    return _document(root)


# --- YAML spec -> XML -------------------------------------------------------------------------
class _Writer:
    def __init__(self, catalog: Mapping[str, NodeType]):
        self.catalog = catalog
        self.trees: dict[str, ET.Element] = {}      # BehaviorTree ID -> element
        self.ids: dict[str, str] = {}               # file -> BehaviorTree ID
        self.used: set[str] = set()

    def tree_id(self, file: str) -> str:
        if file not in self.ids:
            stem, n = Path(file).stem, 1
            taken = set(self.ids.values())
            tid = stem
            while tid in taken:
                n += 1
                tid = f"{stem}_{n}"
            self.ids[file] = tid
        return self.ids[file]

    def add_tree(self, spec: NodeSpec) -> str:
        tid = self.tree_id(spec.file)
        if tid not in self.trees:
            element = ET.Element("BehaviorTree", {"ID": tid})
            self.trees[tid] = element
            element.append(self.node(spec, spec.file))
        return tid

    def node(self, spec: NodeSpec, file: str) -> ET.Element:
        if spec.file != file:                          # the root of an included file
            return ET.Element("SubTree", {"ID": self.add_tree(spec)})
        attrs = {"name": spec.name} if spec.name else {}
        c = spec.config
        if spec.kind in ("sequence", "selector"):
            names = {("sequence", True): "Sequence", ("sequence", False): "ReactiveSequence",
                     ("selector", True): "Fallback", ("selector", False): "ReactiveFallback"}
            element = ET.Element(names[(spec.kind, c["memory"])], attrs)
        elif spec.kind == "parallel":
            counts = ("-1", "1") if c["policy"] == "all" else ("1", "-1")
            element = ET.Element("Parallel", {**attrs, "success_count": counts[0],
                                              "failure_count": counts[1]})
        elif spec.kind in _DECORATORS:
            tag, ours, theirs = _DECORATORS[spec.kind]
            element = ET.Element(tag, {**attrs, theirs: str(c[ours])})
        elif spec.kind == "timeout":
            element = ET.Element("Timeout", {**attrs, "msec": str(round(c["seconds"] * 1000))})
        elif spec.kind == "inverter":
            element = ET.Element("Inverter", attrs)
        elif spec.kind == "force_success":
            element = ET.Element("ForceSuccess", attrs)
        else:
            self.used.add(spec.kind)
            node = self.catalog[spec.kind]
            defaults = {p.name: p.default for p in node.parameters if not p.required}
            given = {k: v for k, v in c.items() if k not in defaults or v != defaults[k]}
            element = ET.Element(spec.kind, {**attrs, **{k: _text(v) for k, v in given.items()}})
        for child in spec.children:
            element.append(self.node(child, file))
        return element


def spec_to_xml(spec: NodeSpec, catalog: Mapping[str, NodeType] | None = None) -> str:
    """A validated tree (``loader.parse_tree``) as a BT.CPP v4 XML document, with the models of
    the nodes it uses."""
    writer = _Writer(catalog if catalog is not None else node_catalog())
    main = writer.add_tree(spec)
    root = ET.Element("root", {"BTCPP_format": "4", "main_tree_to_execute": main})
    for tid in sorted(writer.trees, key=lambda t: (t != main, t)):
        root.append(writer.trees[tid])
    models = ET.SubElement(root, "TreeNodesModel")
    for kind in sorted(writer.used):
        models.append(_model(writer.catalog[kind]))
    return _document(root)


# --- XML -> YAML tree -------------------------------------------------------------------------
def _parse_with_lines(data: bytes, lines: dict[int, int]) -> ET.Element:
    """Parse XML into ElementTree elements, remembering the line each element starts on
    (ElementTree does not). Entity declarations are refused: a tree file needs none."""
    parser = expat.ParserCreate()
    builder = ET.TreeBuilder()

    def start(tag, attrs):
        lines[id(builder.start(tag, attrs))] = parser.CurrentLineNumber

    def refuse(*_):
        raise ET.ParseError("entity declarations are not allowed")
    parser.StartElementHandler = start
    parser.EndElementHandler = builder.end
    parser.CharacterDataHandler = builder.data
    parser.EntityDeclHandler = refuse
    parser.ordered_attributes = False
    parser.Parse(data, True)
    return builder.close()


_STRUCTURE_IN = {"Sequence": ("sequence", True), "SequenceWithMemory": ("sequence", True),
                 "ReactiveSequence": ("sequence", False), "Fallback": ("selector", True),
                 "ReactiveFallback": ("selector", False)}


class _Reader:
    def __init__(self, path: str, root: ET.Element, lines: dict[int, int],
                 catalog: Mapping[str, NodeType]):
        self.path, self.lines, self.catalog = path, lines, catalog
        self.trees = {t.get("ID", ""): t for t in root.findall("BehaviorTree")}

    def error(self, element: ET.Element, message: str) -> ConfigError:
        return ConfigError(message, path=self.path, line=self.lines.get(id(element)))

    def tree(self, tid: str, stack: tuple[str, ...], at: ET.Element) -> dict:
        if tid not in self.trees:
            raise self.error(at, f"no <BehaviorTree ID=\"{tid}\"> in the file (trees: "
                                 f"{', '.join(self.trees) or 'none'})")
        if tid in stack:
            raise self.error(at, f"SubTree cycle: {' -> '.join((*stack, tid))}")
        body = [c for c in self.trees[tid] if isinstance(c.tag, str)]
        if len(body) != 1:
            raise self.error(self.trees[tid], f"<BehaviorTree ID=\"{tid}\"> must hold exactly "
                                              f"one node, found {len(body)}")
        return self.node(body[0], (*stack, tid))

    def node(self, e: ET.Element, stack: tuple[str, ...]) -> dict:
        attrs = {k: v for k, v in e.attrib.items() if not k.startswith("_")}
        name = attrs.pop("name", "")
        for key, text in attrs.items():
            if text.startswith("{") and text.endswith("}"):
                raise self.error(e, f"<{e.tag}> port '{key}' reads the blackboard ({text}); "
                                    f"homeskills trees take literal values only")
        children = [c for c in e if isinstance(c.tag, str)]
        if e.tag == "SubTree":
            return self.tree(attrs.get("ID", ""), stack, e)
        if e.tag in _STRUCTURE_IN:
            kind, memory = _STRUCTURE_IN[e.tag]
            body = {"memory": memory}
            self.only(e, attrs, ())
        elif e.tag == "Parallel":
            self.only(e, attrs, ("success_count", "failure_count"))
            ok = attrs.get("success_count", "-1")
            if ok not in ("1", "-1", str(len(children))):
                raise self.error(e, f"<Parallel success_count=\"{ok}\">: homeskills has "
                                    f"'all' (-1) and 'one' (1)")
            kind, body = "parallel", {"policy": "one" if ok == "1" and len(children) > 1
                                      else "all"}
        elif e.tag in ("RetryUntilSuccessful", "Repeat", "Timeout", "Inverter", "ForceSuccess"):
            kind, body = self.decorator(e, attrs)
        elif e.tag in self.catalog and self.catalog[e.tag].category in ("leaf", "subtree"):
            kind, body = e.tag, self.params(e, attrs, self.catalog[e.tag])
        else:
            known = sorted(k for k, n in self.catalog.items() if n.category in ("leaf", "subtree"))
            raise self.error(e, f"<{e.tag}> has no homeskills equivalent (structure: "
                                f"{', '.join(_STRUCTURE_IN)}, Parallel, RetryUntilSuccessful, "
                                f"Repeat, Timeout, Inverter, ForceSuccess, SubTree; nodes: "
                                f"{', '.join(known)})")
        if name:
            body = {"name": name, **body}
        node_type = self.catalog[kind]
        if node_type.takes_children:
            if not children:
                raise self.error(e, f"<{e.tag}> needs at least one child")
            body["children"] = [self.node(c, stack) for c in children]
        elif node_type.takes_child:
            if len(children) != 1:
                raise self.error(e, f"<{e.tag}> needs exactly one child, found {len(children)}")
            body["child"] = self.node(children[0], stack)
        elif children:
            raise self.error(e, f"<{e.tag}> takes no children")
        return {kind: body}

    def decorator(self, e: ET.Element, attrs: dict) -> tuple[str, dict]:
        if e.tag == "Timeout":
            self.only(e, attrs, ("msec",))
            return "timeout", {"seconds": int(self.number(e, attrs, "msec")) / 1000}
        if e.tag in ("Inverter", "ForceSuccess"):
            self.only(e, attrs, ())
            return ("inverter" if e.tag == "Inverter" else "force_success"), {}
        kind = "retry" if e.tag == "RetryUntilSuccessful" else "repeat"
        _, ours, theirs = _DECORATORS[kind]
        self.only(e, attrs, (theirs,))
        return kind, {ours: int(self.number(e, attrs, theirs))}

    def number(self, e: ET.Element, attrs: dict, key: str) -> float:
        try:
            return float(attrs[key])
        except KeyError:
            raise self.error(e, f"<{e.tag}> needs the attribute '{key}'") from None
        except ValueError:
            raise self.error(e, f"<{e.tag} {key}=\"{attrs[key]}\">: not a number") from None

    def only(self, e: ET.Element, attrs: dict, allowed: tuple[str, ...]) -> None:
        extra = sorted(set(attrs) - set(allowed))
        if extra:
            raise self.error(e, f"<{e.tag}>: attribute '{extra[0]}' is not supported "
                                f"(allowed: {', '.join(('name', *allowed))})")

    def params(self, e: ET.Element, attrs: dict, node: NodeType) -> dict:
        declared = {p.name: p for p in node.parameters}
        self.only(e, attrs, tuple(declared))
        values = {}
        for key, text in attrs.items():
            try:
                values[key] = _value(declared[key], text)
            except ValueError as exc:
                raise self.error(e, f"<{e.tag}>: attribute '{key}'=\"{text}\" is not a valid "
                                    f"{declared[key].type_name} ({exc})") from None
        return values


def xml_to_tree(path: str | Path, catalog: Mapping[str, NodeType] | None = None) -> dict:
    """A BT.CPP v4 XML file as a homeskills tree document (``{"tree": ...}``), SubTrees
    inlined. Validate the result with the loader (it knows the home and the skills)."""
    path = str(path)
    lines: dict[int, int] = {}
    try:
        root = _parse_with_lines(Path(path).read_bytes(), lines)
    except OSError as exc:
        raise ConfigError(f"cannot read: {exc.strerror}", path=path) from None
    except expat.ExpatError as exc:
        raise ConfigError(f"XML syntax error: {expat.errors.messages[exc.code]}", path=path,
                          line=exc.lineno, column=exc.offset + 1) from None
    except ET.ParseError as exc:
        raise ConfigError(f"XML error: {exc}", path=path) from None
    if root.tag != "root" or root.get("BTCPP_format") != "4":
        raise ConfigError("expected <root BTCPP_format=\"4\"> (BehaviorTree.CPP v4 XML)",
                          path=path, line=lines.get(id(root)))
    reader = _Reader(path, root, lines, catalog if catalog is not None else node_catalog())
    if not reader.trees:
        raise ConfigError("no <BehaviorTree> in the file", path=path, line=lines.get(id(root)))
    main = root.get("main_tree_to_execute") or next(iter(reader.trees))
    return {"description": f"converted from {Path(path).name} (BehaviorTree.CPP v4)",
            "tree": reader.tree(main, (), root)}


class _Flow(dict):
    """A mapping written on one line (a leaf's parameters)."""


class _Dumper(yaml.SafeDumper):
    pass


_Dumper.add_representer(_Flow, lambda d, data: d.represent_mapping(
    "tag:yaml.org,2002:map", data, flow_style=True))


def _styled(node: dict) -> dict:
    """Structure in block style, each leaf's parameters on one line."""
    kind, body = next(iter(node.items()))
    if "children" in body:
        body = {**body, "children": [_styled(c) for c in body["children"]]}
    elif "child" in body:
        body = {**body, "child": _styled(body["child"])}
    else:
        body = _Flow(body)
    return {kind: body}


def tree_to_yaml(document: dict) -> str:
    """A tree document as YAML in the shipped trees' style (leaves on one line)."""
    out = {"description": document.get("description", ""),
           "tree": _styled(document["tree"])}
    return yaml.dump(out, Dumper=_Dumper, sort_keys=False, allow_unicode=True, width=100)
