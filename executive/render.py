"""Drawing a tree with py_trees' own display: text in its standard notation, and graphviz
(``py_trees.display.dot_tree``) for DOT, PNG and SVG."""
from __future__ import annotations

import shutil
from pathlib import Path

import py_trees

__all__ = ["text", "dot_source", "write_image", "IMAGE_FORMATS"]

IMAGE_FORMATS = ("png", "svg")


def text(root: py_trees.behaviour.Behaviour, *, ascii_only: bool = False,
         show_status: bool = False) -> str:
    """The tree as py_trees draws it: ``[-]`` sequence, ``[o]`` selector, ``/_/`` parallel,
    ``-^-`` decorator, ``-->`` leaf (unicode; ``ascii_only`` for plain terminals); with
    ``show_status`` every node's status and feedback message too."""
    draw = py_trees.display.ascii_tree if ascii_only else py_trees.display.unicode_tree
    return draw(root, show_status=show_status).rstrip("\n")


def dot_source(root: py_trees.behaviour.Behaviour) -> str:
    """Graphviz source of the tree (py_trees' shapes and colours)."""
    return py_trees.display.dot_tree(root).to_string()


def write_image(root: py_trees.behaviour.Behaviour, path: Path) -> bool:
    """Write PNG or SVG (by suffix) with graphviz; False when its ``dot`` program is missing."""
    if shutil.which("dot") is None:
        return False
    fmt = path.suffix.lstrip(".").lower() or "png"
    if fmt not in IMAGE_FORMATS:
        raise ValueError(f"image format must be one of {', '.join(IMAGE_FORMATS)}, got '{fmt}'")
    py_trees.display.dot_tree(root).write(str(path), format=fmt)
    return True
