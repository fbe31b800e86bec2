"""The Groot2 / BehaviorTree.CPP / editor verbs of ``python -m executive``:

    python -m executive palette [--out FILE]          # the node catalog as a TreeNodesModel
    python -m executive convert TREE.yaml --out T.xml # YAML -> BT.CPP v4 XML
    python -m executive convert TREE.xml --out T.yaml # and back (checked by the loader)
    python -m executive schema [--out FILE]           # the JSON Schema of tree files
"""
from __future__ import annotations

import sys
from pathlib import Path

from executive.cli import _ArgumentParser, add_logging_options, guard
from homeskills.errors import ConfigError

__all__ = ["palette_main", "convert_main", "schema_main"]


def _parser(verb: str, description: str) -> _ArgumentParser:
    p = _ArgumentParser(prog=f"python -m executive {verb}", description=description)
    add_logging_options(p)
    return p


def _write(text: str, out: str | None, *, overwrite: bool = False) -> None:
    if out is None:
        sys.stdout.write(text)
        return
    path = Path(out)
    if path.exists() and not overwrite:
        raise ConfigError(f"--out {path}: already exists (--force replaces it)")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    print(f"wrote {path}")


@guard
def palette_main(argv: list[str] | None = None) -> int:
    p = _parser("palette", "Write every registered tree node (leaves and subtrees, with their "
                           "ports) as a BehaviorTree.CPP v4 <TreeNodesModel>: import it into "
                           "Groot2 as the palette.")
    p.add_argument("--out", default=None, metavar="FILE", help="write here (default: stdout)")
    p.add_argument("--force", action="store_true", help="replace an existing --out file")
    args = p.parse_args(argv)
    from executive.interop import palette_xml
    _write(palette_xml(), args.out, overwrite=args.force)
    return 0


@guard
def convert_main(argv: list[str] | None = None) -> int:
    p = _parser("convert", "Convert a task tree between homeskills YAML and BehaviorTree.CPP v4 "
                           "XML (by the input's suffix). Both directions are checked: YAML by "
                           "the loader before converting, XML by the loader after.")
    p.add_argument("tree", help="a .yaml/.yml tree (or a shipped tree's name), or a .xml file")
    p.add_argument("--out", default=None, metavar="FILE", help="write here (default: stdout)")
    p.add_argument("--force", action="store_true", help="replace an existing --out file")
    p.add_argument("--world", default=None,
                   help="also check devices and skills against this home (name or file)")
    args = p.parse_args(argv)
    from executive.loader import parse_tree, resolve_tree
    from executive.treelimits import check_tree_file
    home = registry = None
    if args.world:
        from executive.wiring import load_home
        from skills.registry import SkillRegistry
        home, registry = load_home(args.world), SkillRegistry.discover()
    source = resolve_tree(args.tree) if not args.tree.endswith(".xml") else Path(args.tree)
    check_tree_file(source)
    if source.suffix.lower() == ".xml":
        from executive.interop import tree_to_yaml, xml_to_tree
        text = tree_to_yaml(xml_to_tree(source))
        _check_yaml(text, source, home, registry)
    elif source.suffix.lower() in (".yaml", ".yml"):
        from executive.interop import spec_to_xml
        text = spec_to_xml(parse_tree(source, home=home, registry=registry))
    else:
        raise ConfigError(f"{source}: convert reads .yaml, .yml or .xml, not "
                          f"'{source.suffix or '(none)'}'")
    _write(text, args.out, overwrite=args.force)
    return 0


def _check_yaml(text: str, source: Path, home, registry) -> None:
    """Validate converted YAML with the loader; an error names the XML file."""
    import tempfile
    from executive.loader import parse_tree
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / f"{source.stem}.yaml"
        path.write_text(text, encoding="utf-8")
        try:
            parse_tree(path, home=home, registry=registry)
        except ConfigError as exc:
            raise ConfigError(f"the converted tree is not valid: {exc.bare_message}",
                              path=str(source)) from None


@guard
def schema_main(argv: list[str] | None = None) -> int:
    p = _parser("schema", "Print the JSON Schema of task-tree files for the installed nodes "
                          "(for yaml-language-server: '# yaml-language-server: $schema=FILE').")
    p.add_argument("--out", default=None, metavar="FILE", help="write here (default: stdout)")
    p.add_argument("--force", action="store_true", help="replace an existing --out file")
    args = p.parse_args(argv)
    from executive.schema import schema_text
    _write(schema_text(), args.out, overwrite=args.force)
    return 0
