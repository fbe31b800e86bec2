"""``python -m executive.show TREE.yaml``: validate a task tree and draw it."""
from __future__ import annotations

import sys
from pathlib import Path

from executive.cli import guard, parser

__all__ = ["main"]


@guard
def main(argv: list[str] | None = None) -> int:
    p = parser("show", "Validate a YAML task tree against the home and the installed skills, "
                       "and print it (or write PNG/SVG/dot).")
    p.add_argument("tree", help="tree file, or the name of a shipped tree (operate, tour, ...)")
    p.add_argument("--out", default=None,
                   help="also write the drawing: .dot always, .png/.svg when graphviz is installed")
    args = p.parse_args(argv)
    from executive import render
    from executive.loader import load_tree, resolve_tree
    from executive.wiring import load_home
    from skills.registry import SkillRegistry
    home = load_home(args.world)
    root = load_tree(resolve_tree(args.tree), home=home, registry=SkillRegistry.discover())
    print(render.text(root))
    if args.out:
        out = Path(args.out)
        if out.suffix == ".dot":
            out.write_text(render.dot_source(root) + "\n", encoding="utf-8")
        elif not render.write_image(root, out):
            out = out.with_suffix(".dot")
            out.write_text(render.dot_source(root) + "\n", encoding="utf-8")
            print(f"graphviz 'dot' is not installed: wrote {out} instead", file=sys.stderr)
            return 0
        print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
