"""``python -m executive.run TREE.yaml``: operate devices as a task tree says."""
from __future__ import annotations

import sys

from executive.cli import guard, open_from_args, parser

__all__ = ["main"]


@guard
def main(argv: list[str] | None = None) -> int:
    p = parser("run", "Run a YAML task tree in the simulated home. Every outcome is stored "
                      "(origin 'runtime'), so the next run starts from what this one learned.")
    p.add_argument("tree", help="tree file, or the name of a shipped tree (operate, "
                                "evening_routine, ...)")
    p.add_argument("--check", action="store_true",
                   help="only validate the tree against the home and the skills, run nothing")
    args = p.parse_args(argv)
    from executive.loader import parse_tree, resolve_tree
    from executive.wiring import load_home
    from skills.registry import SkillRegistry
    path = resolve_tree(args.tree)
    if args.check:
        parse_tree(path, home=load_home(args.world), registry=SkillRegistry.discover())
        print(f"{path}: ok")
        return 0
    from executive.api import run_file
    session = open_from_args(args)
    try:
        result, context = run_file(session, path, trace=args.trace)
    finally:
        session.close()
    for entry in context.log:
        print(f"recorded {'success' if entry['label'] else 'failure'}: {entry['skill']} on "
              f"{entry['device']} (frame {entry['frame']})")
    if result.interrupted:
        raise KeyboardInterrupt
    if result.fault:
        print(f"error: {result.fault}", file=sys.stderr)
        return 1
    print(f"{path.name}: {result.status.value} after {result.ticks} ticks")
    return 0 if result.ok else 1


if __name__ == "__main__":
    sys.exit(main())
