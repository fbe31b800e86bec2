"""Every node type a YAML task tree may use, with its declared parameters.

Four categories: leaf behaviours (``executive.nodes``), the paper's subtrees
(``executive.subtrees``), composites (sequence / selector / parallel) and decorators
(retry / repeat / timeout / inverter). The loader validates against these declarations and
``python -m executive.docs`` writes the reference from them.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Sequence

import py_trees
from py_trees.common import ParallelPolicy

from executive.nodes import LEAF_NODES
from executive.subtrees import SUBTREES, BuildEnv
from skills.params import REQUIRED, Param

__all__ = ["NodeType", "CATALOG", "NAME_PARAM"]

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

    @property
    def takes_children(self) -> bool:
        return self.category == "composite"

    @property
    def takes_child(self) -> bool:
        return self.category == "decorator"


def _leaf(cls) -> NodeType:
    def build(env: BuildEnv, name: str, config: dict, children: list) -> Any:
        return cls(name=name or None, **config)
    return NodeType(cls.kind, "leaf", cls.summary, tuple(cls.parameters), build)


def _subtree(sub) -> NodeType:
    def build(env: BuildEnv, name: str, config: dict, children: list) -> Any:
        node = sub.build(env, **config)
        if name:
            node.name = name
        return node
    return NodeType(sub.kind, "subtree", sub.summary, tuple(sub.parameters), build)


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
    return py_trees.decorators.Timeout(name or f"timeout {config['seconds']:g}s", children[0],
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
    NodeType("timeout", "decorator", "FAILURE when the child runs longer than `seconds` (wall "
             "clock).", (Param("seconds", float, REQUIRED, "time limit", low=0.0),), _timeout),
    NodeType("inverter", "decorator", "Swap the child's SUCCESS and FAILURE.", (), _inverter),
    NodeType("force_success", "decorator", "SUCCESS when the child fails too (the step was "
             "tried; the tree goes on).", (), _force_success),
)

CATALOG: dict[str, NodeType] = {t.kind: t for t in (
    *_STRUCTURE, *(_subtree(s) for s in SUBTREES.values()), *(_leaf(c) for c in LEAF_NODES))}
