"""``homeskills VERB ...`` and ``python -m executive VERB ...``: every command in one place.

Without a verb it lists them all. Each verb is also ``python -m executive.<verb>`` (for the
verbs that live in their own module) with the same options.
"""
from __future__ import annotations

import argparse
import importlib
import sys

__all__ = ["main", "VERBS"]

VERBS = {
    "tour": ("executive.tour:main", "home tour: initialize every device (or --device)"),
    "train": ("executive.train:main", "practise until every practice pose has converged"),
    "run": ("executive.run:main", "run a YAML task tree (live view, --trace, --record)"),
    "show": ("executive.show:main", "validate a tree and draw it (text, DOT/PNG/SVG)"),
    "trace": ("executive.trace:main", "a trace as a readable timeline (--follow, --leaves-only)"),
    "store": ("executive.store:main", "what the store holds; export, backup, forget"),
    "evaluate": ("executive.evaluate:main", "reproduce the paper's tables, with baselines"),
    "tune": ("executive.tune:main", "grid-search the SVM's (C, gamma) as the paper did"),
    "demo": ("executive.demo:main", "tour, practice and evaluation of aware_home (make demo)"),
    "propose": ("executive.propose:main", "propose a parking pose and practice poses for a "
                                          "device from the map"),
    "plugins": ("executive.plugins:main", "every registered plugin of every extension point"),
    "robots": ("executive.robots:main", "the installed robot plugins and their settings"),
    "palette": ("executive.interop_cli:palette_main", "the node catalog as a Groot2 palette "
                                                      "(BT.CPP TreeNodesModel)"),
    "convert": ("executive.interop_cli:convert_main", "YAML tree <-> BehaviorTree.CPP v4 XML"),
    "schema": ("executive.interop_cli:schema_main", "the JSON Schema of tree files (editors)"),
    "docs": ("executive.docs:main", "regenerate docs/task-trees.md and the tree schema"),
    "recording": ("executive.recording:main", "list what a --record .rrd file holds"),
}
"""verb -> ("module:function", one line of help)."""


def _usage() -> str:
    from homeskills import __version__
    width = max(map(len, VERBS))
    lines = [f"homeskills {__version__}: a behavior-tree executive whose skills learn where "
             f"they succeed", "",
             "usage: homeskills [-v | -q] VERB [options]   (or: python -m executive VERB ...)",
             "", "verbs:"]
    lines += [f"  {verb:<{width}}  {text}" for verb, (_, text) in VERBS.items()]
    lines += ["", "'homeskills VERB --help' tells a verb's options; -v: debug log lines, "
                  "-q: warnings and errors only; --version."]
    return "\n".join(lines)


def _function(verb: str):
    module, _, name = VERBS[verb][0].partition(":")
    return getattr(importlib.import_module(module), name)


_LOGGING_FLAGS = {"tour", "train", "run", "show", "trace", "store", "plugins", "palette",
                  "convert", "schema", "propose"}
"""Verbs whose own parser takes -v/-q (the others get the logging set up here only)."""


def main(argv: list[str] | None = None) -> int:
    """Dispatch to a verb; without one, list them. Options before the verb are homeskills'
    own (-v, -q, --version, --help); everything after it belongs to the verb."""
    from homeskills import __version__
    from homeskills.plugins import did_you_mean
    words = list(sys.argv[1:] if argv is None else argv)
    at = next((i for i, w in enumerate(words) if not w.startswith("-")), len(words))
    globals_, verb, rest = words[:at], (words[at] if at < len(words) else None), words[at + 1:]
    p = argparse.ArgumentParser(prog="homeskills", add_help=False)
    p.add_argument("-v", "--verbose", action="count", default=0)
    p.add_argument("-q", "--quiet", action="count", default=0)
    p.add_argument("--version", action="store_true")
    p.add_argument("-h", "--help", action="store_true")
    args, unknown = p.parse_known_args(globals_)
    if args.version:
        print(f"homeskills {__version__}")
        return 0
    if unknown:
        print(f"error: unknown option {unknown[0]} before the verb (homeskills VERB --help "
              f"lists a verb's options)", file=sys.stderr)
        return 2
    if verb is None:
        print(_usage())
        return 0
    if verb not in VERBS:
        print(f"error: no verb '{verb}'{did_you_mean(verb, VERBS)} (verbs: "
              f"{', '.join(VERBS)})", file=sys.stderr)
        return 2
    from executive.cli import setup_logging
    setup_logging(args.verbose - args.quiet)
    if verb in _LOGGING_FLAGS:
        rest = ["-v"] * args.verbose + ["-q"] * args.quiet + rest
    return int(_function(verb)(rest) or 0)


if __name__ == "__main__":
    sys.exit(main())
