"""Tree nodes by registration: the entry-point group ``homeskills.nodes``.

A YAML task tree may use every node registered there — homeskills' own leaves and subtrees are
registered in that group exactly as a third party's are. A node plugin is one of:

* a **py_trees behaviour class** with ``kind`` (its YAML name, equal to the entry-point name),
  ``parameters`` (a sequence of :class:`skills.Param`) and optionally ``summary`` (one line for
  the docs; default: the first line of its docstring). It is built as
  ``cls(name=NAME, **validated_parameters)`` and gets the runtime handles (robot, store, context,
  ...) as keyword arguments of ``setup()``, like every node. Subclassing
  :class:`executive.nodes.ExecutiveNode` gives the lifecycle, fault reporting and handles;
* a :class:`executive.subtrees.Subtree`: a named builder of a composed subtree.

Register one in your package's ``pyproject.toml``::

    [project.entry-points."homeskills.nodes"]
    wait_for_person = "my_package.nodes:WaitForPerson"
"""
from __future__ import annotations

import inspect
from typing import Any, Sequence

import py_trees

from homeskills.plugins import GROUPS, PluginRegistry, describe_object
from skills.params import Param

__all__ = ["NodeRegistry", "node_problems", "RESERVED_PARAMETERS", "summary_of"]

RESERVED_PARAMETERS = ("name", "children", "child")
"""Keys the loader gives a meaning to; no node may declare them as parameters."""


def summary_of(obj: Any) -> str:
    """The one-line description of a node plugin (its ``summary``, else its docstring's first
    line)."""
    summary = getattr(obj, "summary", "") or ""
    if not summary and inspect.isclass(obj):
        summary = (inspect.getdoc(obj) or "").strip().split("\n", 1)[0]
    return summary


def _parameter_problems(params: Any) -> list[tuple[str, str]]:
    if not (isinstance(params, Sequence) and not isinstance(params, str)
            and all(isinstance(p, Param) for p in params)):
        return [("'parameters' as a sequence of skills.Param", f"{params!r}"[:120])]
    names = [p.name for p in params]
    problems = []
    dupes = sorted({n for n in names if names.count(n) > 1})
    if dupes:
        problems.append(("unique parameter names", f"duplicates {', '.join(dupes)}"))
    reserved = [n for n in names if n in RESERVED_PARAMETERS]
    if reserved:
        problems.append((f"no parameter named {', '.join(map(repr, RESERVED_PARAMETERS))} "
                         f"(the loader's own keys)", f"declares {', '.join(reserved)}"))
    return problems


def node_problems(obj: Any) -> list[tuple[str, str]]:
    """What is wrong with ``obj`` as a tree-node plugin: ``[(expected, found), ...]``."""
    from executive.subtrees import Subtree
    if isinstance(obj, Subtree):
        problems = [] if callable(obj.build) else [("a callable 'build'", f"{obj.build!r}")]
        return problems + _parameter_problems(obj.parameters)
    if not (inspect.isclass(obj) and issubclass(obj, py_trees.behaviour.Behaviour)):
        return [("a py_trees.behaviour.Behaviour subclass or an executive.subtrees.Subtree",
                 describe_object(obj))]
    kind = getattr(obj, "kind", None)
    problems = []
    if not isinstance(kind, str) or not kind.strip():
        problems.append(("a non-empty string class attribute 'kind' (the YAML name)",
                         "none" if kind is None else f"{kind!r}"))
    if inspect.isabstract(obj):
        problems.append(("a concrete class", "abstract methods "
                         + ", ".join(sorted(getattr(obj, "__abstractmethods__", ())))))
    return problems + _parameter_problems(getattr(obj, "parameters", ()))


class NodeRegistry(PluginRegistry[Any]):
    """The tree-node plugins available to this process, by YAML name (``kind``)."""

    kind = "tree node"
    group = GROUPS["nodes"]

    def problems(self, obj: Any) -> list[tuple[str, str]]:
        return node_problems(obj)

    def name_of(self, obj: Any) -> str | None:
        return getattr(obj, "kind", None)
