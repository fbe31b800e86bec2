"""YAML task trees: validate a whole file, then build a py_trees tree from it.

The shape::

    tree:
      sequence:
        memory: true
        children:
          - operate: {device: orange_switch, skill: light_switch.down, tries: 3}
          - include: close_drawers.yaml

A node is a mapping with one key, its type; the value holds its parameters (and ``children:``
for composites, ``child:`` for decorators). ``include: FILE`` (relative to the including file)
stands for that file's tree. Everything is checked before anything is built: node types,
parameters (names, types, ranges, required ones), device and skill names against the home and
the skill registry, and include cycles. Errors are one-line ``ConfigError``s naming
``file:line:column``, the node's path (``root/sequence[2]/operate``) and the closest valid name.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import py_trees

from executive.catalog import NAME_PARAM, NodeType, installed_nodes, node_catalog
from executive.subtrees import BuildEnv
from executive.treelimits import MAX_INCLUDE_DEPTH, check_tree_file
from homeskills.errors import ConfigError, HomeskillsError
from skills.params import did_you_mean, validate_params
from skills.yamlsource import LocatedDict, LocatedList, load_located

__all__ = ["NodeSpec", "parse_tree", "build_tree", "load_tree", "TREES_DIR", "resolve_tree"]

TREES_DIR = Path(__file__).resolve().parent / "trees"
_TOP_KEYS = ("tree", "description")


@dataclass
class NodeSpec:
    """A validated node: its type, parameters, children and where it was written."""

    kind: str
    name: str
    config: dict[str, Any]
    path: str                      # root/sequence[2]/operate
    file: str
    line: int
    column: int
    children: list["NodeSpec"] = field(default_factory=list)


def resolve_tree(name: str | Path) -> Path:
    """A tree file by path, or by name among the shipped trees (``operate`` → trees/operate.yaml)."""
    path = Path(name)
    if path.exists() or path.suffix in (".yaml", ".yml") and path.parent != Path("."):
        return path
    shipped = TREES_DIR / (path.name if path.suffix else f"{path.name}.yaml")
    return shipped if shipped.exists() else path


class _Parser:
    def __init__(self, env: BuildEnv, nodes: Any = None):
        self.env = env
        self.nodes = nodes if nodes is not None else installed_nodes()
        self.catalog = node_catalog(self.nodes)

    def error(self, message: str, file: str, where: Any, node_path: str,
              key: str | None = None) -> ConfigError:
        line = column = None
        if isinstance(where, LocatedDict):
            line, column = where.where(key)
        elif isinstance(where, LocatedList):
            line, column = where.line, where.column
        elif isinstance(where, tuple):
            line, column = where
        return ConfigError(f"{node_path}: {message}", path=file, line=line, column=column, key=key)

    # --- files --------------------------------------------------------------------------------
    def parse_file(self, path: Path, stack: tuple[Path, ...], node_path: str) -> NodeSpec:
        check_tree_file(path)
        data = load_located(path)
        file = str(path)
        if data is None:
            raise ConfigError("the file is empty: expected a mapping with a 'tree:' key",
                              path=file, line=1)
        if not isinstance(data, LocatedDict):
            raise ConfigError(f"expected a mapping with a 'tree:' key, got "
                              f"{type(data).__name__}", path=file, line=1)
        for key in data:
            if key not in _TOP_KEYS:
                raise self.error(f"unknown top-level key '{key}'{did_you_mean(str(key), _TOP_KEYS)}"
                                 f" (valid: {', '.join(_TOP_KEYS)})", file, data, node_path, key)
        if "tree" not in data:
            raise ConfigError("no 'tree:' key: a task tree file holds one tree under 'tree:'",
                              path=file, line=data.line)
        if data["tree"] is None:
            raise self.error("'tree:' is empty: give it one node", file, data, node_path, "tree")
        return self.parse_node(data["tree"], file, (data, "tree"), stack, node_path)

    # --- nodes --------------------------------------------------------------------------------
    def parse_node(self, raw: Any, file: str, at: tuple, stack: tuple[Path, ...],
                   node_path: str) -> NodeSpec:
        parent, key = at
        where = parent.where(key) if isinstance(parent, LocatedDict) else \
            parent.item_lines[key] if isinstance(parent, LocatedList) else (None, None)
        if isinstance(raw, str):
            raise self.error(f"a node must be a mapping like '{raw}: {{...}}', got the string "
                             f"'{raw}'{did_you_mean(raw, self.catalog)}", file, where, node_path)
        if not isinstance(raw, LocatedDict) or len(raw) != 1:
            found = (f"a mapping with {len(raw)} keys ({', '.join(map(str, raw))})"
                     if isinstance(raw, dict) else _type_name(raw))
            raise self.error(f"a node is a mapping with exactly one key, its type; found {found}",
                             file, raw if isinstance(raw, LocatedDict) else where, node_path)
        kind = next(iter(raw))
        value = raw[kind]
        here = f"{node_path}/{kind}"
        if kind == "include":
            return self.parse_include(value, file, raw, stack, node_path)
        if kind not in self.catalog:
            if self.nodes.is_broken(kind):
                try:
                    self.nodes.get(kind)
                except HomeskillsError as exc:
                    raise self.error(str(exc), file, raw, here, kind) from None
            raise self.error(f"'{kind}' is not a registered node"
                             f"{did_you_mean(str(kind), self.catalog)}", file, raw, here, kind)
        node_type = self.catalog[kind]
        if value is None:
            value = LocatedDict()
            value.line, value.column = raw.where(kind)
            value.key_lines = {}
        if not isinstance(value, LocatedDict):
            raise self.error(f"the parameters of '{kind}' must be a mapping, got "
                             f"{_type_name(value)} {_plain(value)!r}", file, raw, here, kind)
        return self.parse_typed(node_type, value, file, stack, here, raw.where(kind))

    def parse_typed(self, node_type: NodeType, value: LocatedDict, file: str,
                    stack: tuple[Path, ...], here: str, key_at: tuple[int, int]) -> NodeSpec:
        given = dict(value)
        name = given.pop("name", "")
        if not isinstance(name, str):
            raise self.error(f"parameter 'name' of node '{node_type.kind}' must be a string",
                             file, value, here, "name")
        structural = "children" if node_type.takes_children else \
            "child" if node_type.takes_child else None
        raw_children = given.pop(structural, None) if structural else None
        declared = tuple(node_type.parameters)
        for key in given:
            if key in ("children", "child"):
                raise self.error(f"node '{node_type.kind}' takes no '{key}'", file, value, here,
                                 key)
        given = {key: _plain(v) for key, v in given.items()}
        try:
            config = validate_params(declared, given, owner=f"node '{node_type.kind}'")
        except ConfigError as exc:
            valid = [p.name for p in declared] + [NAME_PARAM.name] + ([structural] if structural
                                                                       else [])
            message = exc.bare_message
            if exc.key is not None and exc.key not in {p.name for p in declared}:
                message = (f"parameter '{exc.key}' is not known to node '{node_type.kind}'"
                           f"{did_you_mean(exc.key, valid)} (valid: {', '.join(valid)})")
            if exc.key == "skill" and isinstance(given.get("skill"), dict) and \
                    "params" in {p.name for p in declared}:
                message = (f"'skill' of node '{node_type.kind}' is the skill's name; its "
                           f"parameters go in 'params:' beside it, e.g. skill: "
                           f"{given['skill'].get('name', 'NAME')}, params: {{...}}")
            if exc.key in value:
                raise self.error(message, file, value, here, exc.key) from None
            raise self.error(message, file, key_at, here) from None
        self.check_names(node_type, config, value, file, here)
        spec = NodeSpec(node_type.kind, name, config, here, file, *value.where())
        if structural == "children":
            spec.children = self.parse_children(raw_children, value, file, stack, here, key_at)
        elif structural == "child":
            if raw_children is None:
                raise self.error(f"node '{node_type.kind}' needs a 'child:' node", file, key_at,
                                 here)
            spec.children = [self.parse_node(raw_children, file, (value, "child"), stack, here)]
        return spec

    def parse_children(self, raw: Any, value: LocatedDict, file: str, stack: tuple[Path, ...],
                       here: str, key_at: tuple[int, int]) -> list[NodeSpec]:
        if raw is None:
            raise self.error("needs 'children:', a list of nodes", file, key_at, here)
        if not isinstance(raw, LocatedList):
            raise self.error(f"'children' must be a list of nodes (each '- kind: {{...}}'), got "
                             f"{_type_name(raw)}", file, value, here, "children")
        if not raw:
            raise self.error("'children' is empty: give at least one node", file, value, here,
                             "children")
        return [self.parse_node(child, file, (raw, i), stack, f"{here}[{i + 1}]")
                for i, child in enumerate(raw)]

    def parse_include(self, value: Any, file: str, raw: LocatedDict, stack: tuple[Path, ...],
                      node_path: str) -> NodeSpec:
        if not isinstance(value, str) or not value.strip():
            raise self.error("'include' takes a file name (relative to this file)", file, raw,
                             f"{node_path}/include", "include")
        target = (Path(file).parent / value).resolve()
        here = f"{node_path}/include({value})"
        if target in stack:
            chain = " -> ".join(p.name for p in (*stack[stack.index(target):], target))
            raise self.error(f"include cycle: {chain}", file, raw, here, "include")
        if not target.exists():
            raise self.error(f"included file '{value}' not found (looked for {target})", file,
                             raw, here, "include")
        if len(stack) > MAX_INCLUDE_DEPTH:
            raise self.error(f"includes nested more than {MAX_INCLUDE_DEPTH} files deep", file,
                             raw, here, "include")
        return self.parse_file(target, (*stack, target), here)

    # --- names the home and the registry know ------------------------------------------------
    def check_names(self, node_type: NodeType, config: dict, value: LocatedDict, file: str,
                    here: str) -> None:
        home, registry = self.env.home, self.env.registry
        device = config.get("device")
        if device and home is not None and device not in home.devices:
            raise self.error(f"unknown device '{device}'{did_you_mean(device, home.devices)} "
                             f"(devices of home '{home.name}': {', '.join(sorted(home.devices))})",
                             file, value, here, "device")
        needs_pair = node_type.category == "subtree" and "skill" not in config
        if needs_pair and device and home is not None:
            try:
                self.env.pair(device)
            except ConfigError as exc:
                raise self.error(exc.bare_message, file, value, here, "device") from None
        skill = config.get("skill")
        if not skill:
            return
        if registry is not None and skill not in registry:
            if getattr(registry, "is_broken", lambda name: False)(skill):
                try:
                    registry.get(skill)
                except HomeskillsError as exc:     # "skill 'x' is installed but broken: ..."
                    raise self.error(str(exc), file, value, here, "skill") from None
            raise self.error(f"unknown skill '{skill}'{did_you_mean(skill, registry.names())} "
                             f"(registered: {', '.join(registry.names())})", file, value, here,
                             "skill")
        if device and home is not None:
            usable = usable_skills(home, device)
            if usable and skill not in usable:
                kind = getattr(home.devices[device], "kind", "?")
                raise self.error(f"skill '{skill}' is not usable on device '{device}' (a {kind});"
                                 f" its skills: {', '.join(usable)}", file, value, here, "skill")
        if registry is not None and "params" in config and config["params"]:
            try:
                registry.create(skill, **config["params"])
            except HomeskillsError as exc:
                raise self.error(str(exc), file, value, here, "params") from None


def _plain(value: Any) -> Any:
    """``value`` with the loader's located containers turned into plain dicts and lists, so
    that messages and node configurations never show the loader's own types."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return value


def _type_name(value: Any) -> str:
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    return "nothing" if value is None else type(value).__name__


def usable_skills(home: Any, device: str) -> tuple[str, ...]:
    """The skills the home's tour pairs with ``device`` (empty when it is not on the tour)."""
    for stop in getattr(home, "tour", ()):
        if stop.device == device:
            return tuple(stop.skills)
    return ()


def parse_tree(path: str | Path, *, home: Any = None, registry: Any = None,
               nodes: Any = None) -> NodeSpec:
    """Validate a tree file completely (and the files it includes); return its spec.

    ``registry`` is the skill registry, ``nodes`` the node registry (default: the installed
    ``homeskills.nodes``)."""
    path = Path(path).resolve() if Path(path).exists() else Path(path)
    return _Parser(BuildEnv(home, registry), nodes).parse_file(path, (path,), "root")


def build_tree(spec: NodeSpec, *, home: Any = None, registry: Any = None,
               nodes: Any = None) -> py_trees.behaviour.Behaviour:
    """Build the py_trees tree of a validated spec."""
    env = BuildEnv(home, registry)
    catalog = node_catalog(nodes)

    def build(node: NodeSpec):
        children = [build(c) for c in node.children]
        return catalog[node.kind].build(env, node.name, dict(node.config), children)
    return build(spec)


def load_tree(path: str | Path, *, home: Any = None, registry: Any = None,
              nodes: Any = None) -> py_trees.behaviour.Behaviour:
    """Validate, then build: the root behaviour of the tree in ``path``."""
    return build_tree(parse_tree(path, home=home, registry=registry, nodes=nodes), home=home,
                      registry=registry, nodes=nodes)
