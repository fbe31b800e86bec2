"""Drawing a tree: indented text, or graphviz ``dot`` source (PNG/SVG when ``dot`` exists)."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import py_trees

__all__ = ["text", "dot_source", "write_image"]

_MARK = {"Sequence": "[->]", "Selector": "[?]", "Parallel": "[=]"}


def _mark(node) -> str:
    for base, mark in _MARK.items():
        if isinstance(node, getattr(py_trees.composites, base)):
            return mark
    if isinstance(node, py_trees.decorators.Decorator):
        return "[^]"
    return "-"


def text(root) -> str:
    """The tree as indented lines: composites marked [->] sequence, [?] selector, [=] parallel,
    [^] decorator; leaves with '-'."""
    lines = []

    def walk(node, depth):
        lines.append(f"{'    ' * depth}{_mark(node)} {node.name}")
        for child in node.children:
            walk(child, depth + 1)
    walk(root, 0)
    return "\n".join(lines)


def dot_source(root) -> str:
    """Graphviz source of the tree."""
    out = ["digraph tree {", '  node [fontname="Helvetica", fontsize=10];']
    ids = {}

    def walk(node):
        ids[id(node)] = f"n{len(ids)}"
        shape = "box" if node.children else "ellipse"
        label = f"{_mark(node)} {node.name}".replace('"', "'")
        out.append(f'  {ids[id(node)]} [label="{label}", shape={shape}];')
        for child in node.children:
            walk(child)
            out.append(f"  {ids[id(node)]} -> {ids[id(child)]};")
    walk(root)
    out.append("}")
    return "\n".join(out)


def write_image(root, path: Path) -> bool:
    """Write PNG/SVG (by suffix) with graphviz; False when ``dot`` is not installed."""
    dot = shutil.which("dot")
    if dot is None:
        return False
    fmt = path.suffix.lstrip(".") or "png"
    subprocess.run([dot, f"-T{fmt}", "-o", str(path)], input=dot_source(root), text=True,
                   check=True)
    return True
