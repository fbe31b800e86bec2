"""``python -m executive.show TREE.yaml``: validate a task tree and draw it."""
from __future__ import annotations

import logging
import sys
from pathlib import Path

from executive.cli import guard, parser

__all__ = ["main"]

log = logging.getLogger("homeskills.show")


@guard
def main(argv: list[str] | None = None) -> int:
    p = parser("show", "Validate a YAML task tree against the home and the installed skills, "
                       "and draw it with py_trees' display (text; DOT, PNG or SVG through "
                       "graphviz).")
    p.add_argument("tree", help="tree file, or the name of a shipped tree (operate, tour, ...)")
    p.add_argument("--out", default=None, metavar="FILE",
                   help="also write the drawing: .dot always, .png/.svg when graphviz's 'dot' "
                        "is installed")
    p.add_argument("--ascii", action="store_true", help="ASCII instead of unicode symbols")
    args = p.parse_args(argv)
    from executive import render
    from executive.loader import load_tree, resolve_tree
    from executive.treelimits import check_tree_file
    from executive.wiring import load_home
    from homeskills.errors import ConfigError
    from skills.registry import SkillRegistry
    path = resolve_tree(args.tree)
    check_tree_file(path)
    home = load_home(args.world)
    root = load_tree(path, home=home, registry=SkillRegistry.discover())
    log.debug("%s: %d nodes, valid for home %s", path, len(list(root.iterate())), home.name)
    print(render.text(root, ascii_only=args.ascii))
    if args.out:
        out = Path(args.out)
        suffix = out.suffix.lower()
        if suffix not in (".dot", ".png", ".svg"):
            raise ConfigError(f"--out {out}: the drawing is .dot, .png or .svg, not "
                              f"'{suffix or '(none)'}'")
        if suffix == ".dot":
            out.write_text(render.dot_source(root), encoding="utf-8")
        elif not render.write_image(root, out):
            out = out.with_suffix(".dot")
            out.write_text(render.dot_source(root), encoding="utf-8")
            log.warning("graphviz 'dot' is not installed: wrote %s instead (apt-get install "
                        "graphviz)", out)
            return 0
        print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
