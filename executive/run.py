"""``python -m executive.run TREE.yaml``: operate devices as a task tree says."""
from __future__ import annotations

import logging
import sys

from executive.cli import add_watch_options, guard, open_from_args, parser, tracer_from_args

__all__ = ["main"]

log = logging.getLogger("homeskills.run")


@guard
def main(argv: list[str] | None = None) -> int:
    p = parser("run", "Run a YAML task tree in the simulated home. Every outcome is stored "
                      "(origin 'runtime'), so the next run starts from what this one learned. "
                      "The tree is checked completely before the world is built or the store "
                      "is opened.")
    p.add_argument("tree", help="tree file, or the name of a shipped tree (operate, "
                                "evening_routine, ...)")
    p.add_argument("--check", action="store_true",
                   help="only validate the tree against the home and the skills, run nothing")
    add_watch_options(p)
    args = p.parse_args(argv)
    from executive.treelimits import check_tree_file
    from executive.loader import resolve_tree
    path = resolve_tree(args.tree)
    check_tree_file(path)                 # a huge file is refused before anything is imported
    from executive.loader import parse_tree
    from executive.wiring import load_home
    from skills.registry import SkillRegistry
    home = load_home(args.world)
    parse_tree(path, home=home, registry=SkillRegistry.discover())
    if args.check:
        print(f"{path}: ok")
        return 0
    log.debug("tree %s is valid for home %s", path, home.name)
    from executive.api import run_file
    session = open_from_args(args, home=home)
    try:
        tracer = tracer_from_args(args, session, verb="run", argv=argv)
        try:
            result, context = run_file(session, path, trace=tracer)
        finally:
            tracer.close()
    finally:
        session.close()
    for entry in context.log:
        print(f"recorded {'success' if entry['label'] else 'failure'}: {entry['skill']} on "
              f"{entry['device']} (frame {entry['frame']})")
    if args.trace:
        log.debug("trace: %s (read it with python -m executive.trace %s)", args.trace, args.trace)
    if args.record:
        log.debug("recording: %s (open it with rerun %s)", args.record, args.record)
    if result.interrupted:
        raise KeyboardInterrupt
    if result.fault:
        print(f"error: {result.fault}", file=sys.stderr)
        return 1
    print(f"{path.name}: {result.status.value} after {result.ticks} ticks")
    return 0 if result.ok else 1


if __name__ == "__main__":
    sys.exit(main())
