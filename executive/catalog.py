"""Every node type a YAML task tree may use, with its declared parameters.

Four categories: leaf behaviours and the paper's subtrees — both registered in the entry-point
group ``homeskills.nodes``, homeskills' own exactly like a third party's
(:mod:`executive.noderegistry`) — and the structure every tree is made of: composites
(sequence / selector / parallel) and decorators (retry / repeat / timeout / inverter /
force_success). The loader validates against these declarations, ``python -m executive.docs``
writes the reference from them and :mod:`executive.interop` exports them as a Groot2 palette.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any, Callable, Sequence

import py_trees
from py_trees.common import ParallelPolicy

from executive.noderegistry import NodeRegistry, summary_of
from executive.pacing import RobotTimeout
from executive.subtrees import BuildEnv, Subtree
from skills.params import REQUIRED, Param

__all__ = ["NodeType", "NAME_PARAM", "STRUCTURE", "node_catalog", "node_type_of",
           "installed_nodes"]

NAME_PARAM = Param("name", str, "", "name shown in renders and traces (default: derived)")
"""Every node accepts ``name``."""


@dataclass(frozen=True)
class NodeType:
    """One YAML node type: how it is written and how it is built."""

    kind: str
    category: str                 # 'leaf' | 'subtree' | 'composite' | 'decorator'
    summary: str
    parameters: Sequence[Param]   # without 'name', 'children', 'child'
    build: Callable[..., py_trees.behaviour.Behaviour]   # (env, name, config, children)
    source: str = "homeskills"    # the distribution that registered it
    plugin: Any = None            # the registered class or Subtree (None: structure)

    @property
    def takes_children(self) -> bool:
        return self.category == "composite"

    @property
    def takes_child(self) -> bool:
        return self.category == "decorator"


def _leaf(cls, source: str) -> NodeType:
    from executive.nodes.base import ExecutiveNode
    derives_name = issubclass(cls, ExecutiveNode)

    unset = {p.name for p in getattr(cls, "parameters", ()) if p.default is None}

    def build(env: BuildEnv, name: str, config: dict, children: list) -> Any:
        # a parameter whose default None means "not given" is left out, not passed as None
        given = {k: v for k, v in config.items() if not (v is None and k in unset)}
        return cls(name=name or (None if derives_name else cls.kind), **given)
    return NodeType(cls.kind, "leaf", summary_of(cls), tuple(getattr(cls, "parameters", ())),
                    build, source, cls)


def _subtree(sub: Subtree, source: str) -> NodeType:
    def build(env: BuildEnv, name: str, config: dict, children: list) -> Any:
        node = sub.build(env, **config)
        if name:
            node.name = name
        return node
    return NodeType(sub.kind, "subtree", sub.summary, tuple(sub.parameters), build, source, sub)


def node_type_of(plugin: Any, source: str = "homeskills") -> NodeType:
    """The NodeType of a registered node plugin (a behaviour class or a Subtree)."""
    return _subtree(plugin, source) if isinstance(plugin, Subtree) else _leaf(plugin, source)


_MEMORY = Param("memory", bool, REQUIRED, "true: a child that finished is not ticked again "
                "while the composite runs; false: re-tick from the first child every tick")


def _sequence(env, name, config, children):
    return py_trees.composites.Sequence(name or "sequence", memory=config["memory"],
                                        children=children)


def _selector(env, name, config, children):
    return py_trees.composites.Selector(name or "selector", memory=config["memory"],
                                        children=children)


def _parallel(env, name, config, children):
    policy = (ParallelPolicy.SuccessOnAll(synchronise=True) if config["policy"] == "all"
              else ParallelPolicy.SuccessOnOne())
    return py_trees.composites.Parallel(name or f"parallel ({config['policy']})", policy=policy,
                                        children=children)


def _retry(env, name, config, children):
    return py_trees.decorators.Retry(name or f"retry ≤{config['tries']}", children[0],
                                     num_failures=config["tries"])


def _repeat(env, name, config, children):
    return py_trees.decorators.Repeat(name or f"repeat ×{config['times']}", children[0],
                                      num_success=config["times"])


def _timeout(env, name, config, children):
    return RobotTimeout(name or f"timeout {config['seconds']:g}s", children[0],
                        duration=config["seconds"])


def _inverter(env, name, config, children):
    return py_trees.decorators.Inverter(name or "inverter", children[0])


def _force_success(env, name, config, children):
    return py_trees.decorators.FailureIsSuccess(name or "force success", children[0])


_STRUCTURE = (
    NodeType("sequence", "composite", "Tick children in order; FAILURE at the first that fails.",
             (_MEMORY,), _sequence),
    NodeType("selector", "composite", "Tick children in order; SUCCESS at the first that "
             "succeeds (a fallback).", (_MEMORY,), _selector),
    NodeType("parallel", "composite", "Tick all children every tick.",
             (Param("policy", str, "all", "SUCCESS when all succeed, or when one does",
                    choices=("all", "one")),), _parallel),
    NodeType("retry", "decorator", "Re-run the child after a failure, up to `tries` runs.",
             (Param("tries", int, REQUIRED, "runs at most", low=1, high=10000),), _retry),
    NodeType("repeat", "decorator", "Run the child `times` times in a row (FAILURE stops it).",
             (Param("times", int, REQUIRED, "successes needed (-1: forever)", low=-1,
                    high=1000000),), _repeat),
    NodeType("timeout", "decorator", "FAILURE when the child runs longer than `seconds` of "
             "robot time (simulated time in the simulator).",
             (Param("seconds", float, REQUIRED, "time limit", low=0.0),), _timeout),
    NodeType("inverter", "decorator", "Swap the child's SUCCESS and FAILURE.", (), _inverter),
    NodeType("force_success", "decorator", "SUCCESS when the child fails too (the step was "
             "tried; the tree goes on).", (), _force_success),
)

STRUCTURE: dict[str, NodeType] = {t.kind: t for t in _STRUCTURE}
"""The composites and decorators: part of the tree language, not plugins."""


@functools.lru_cache(maxsize=1)
def _installed() -> NodeRegistry:
    return NodeRegistry.discover()


def node_catalog(nodes: NodeRegistry | None = None) -> dict[str, NodeType]:
    """Every node type a tree may use: the structure, then the registered nodes (``nodes``, or
    those installed in ``homeskills.nodes``), by YAML name. A plugin may not take a structural
    name."""
    registry = nodes if nodes is not None else _installed()
    catalog = dict(STRUCTURE)
    for kind, plugin in registry.items():
        if kind not in catalog:
            catalog[kind] = node_type_of(plugin, registry.source(kind).distribution)
    return catalog


def installed_nodes() -> NodeRegistry:
    """The node registry of this installation (discovered once per process)."""
    return _installed()
