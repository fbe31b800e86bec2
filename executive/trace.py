"""``python -m executive.trace FILE``: a trace as a readable timeline — every status change and,
under it, what the robot decided (candidates, chosen point and its decision value, outcome).

Reads ``homeskills.trace/2`` files and the version-1 traces written before (one JSON object per
status change, no header). ``--follow`` prints a trace that is still being written, as it grows.
"""
from __future__ import annotations

import contextlib
import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Iterator

from executive.cli import guard, parser
from executive.live import event_line
from executive.tracing import TRACE_SCHEMA
from homeskills.errors import ConfigError

__all__ = ["main", "read_trace", "timeline", "Trace", "parse_record", "decision_line"]


@dataclass
class Trace:
    """A whole trace file: its header (empty for v1), tree definitions, status events and
    decisions, in file order."""

    version: int = 2
    header: dict = field(default_factory=dict)
    trees: list[dict] = field(default_factory=list)
    records: list[dict] = field(default_factory=list)     # status and decision records

    @property
    def events(self) -> list[dict]:
        return [r for r in self.records if r.get("type", "status") == "status"]

    @property
    def decisions(self) -> list[dict]:
        return [r for r in self.records if r.get("type") == "decision"]

    def leaf_ids(self) -> set[int]:
        parents = {n["parent"] for t in self.trees for n in t["nodes"]}
        return {n["id"] for t in self.trees for n in t["nodes"] if n["id"] not in parents}


def parse_record(line: str, path: str, number: int) -> dict | None:
    """One line of a trace as a record (None for a blank line); ConfigError naming the line."""
    if not line.strip():
        return None
    try:
        record = json.loads(line)
    except json.JSONDecodeError as exc:
        raise ConfigError(f"not a JSON line: {exc.msg}", path=path, line=number) from None
    if not isinstance(record, dict):
        raise ConfigError("not a trace record (a JSON object)", path=path, line=number)
    kind = record.get("type", "status")
    if kind == "header" and record.get("schema") != TRACE_SCHEMA:
        raise ConfigError(f"trace schema '{record.get('schema')}' is not one this version reads "
                          f"({TRACE_SCHEMA}, or version 1)", path=path, line=number)
    if kind == "status" and ("node" not in record or "status" not in record):
        raise ConfigError("not a trace event (needs 'node' and 'status')", path=path,
                          line=number)
    return record


def read_trace(path: str | Path) -> Trace:
    """A trace file, v2 or v1; ConfigError naming the line of a broken record."""
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise ConfigError(f"cannot read trace: {exc.strerror}", path=str(path)) from None
    trace = Trace()
    for number, line in enumerate(lines, 1):
        record = parse_record(line, str(path), number)
        if record is not None:
            _add(trace, record, first=not (trace.header or trace.trees or trace.records))
    return trace


def _add(trace: Trace, record: dict, *, first: bool) -> None:
    kind = record.get("type")
    if first and kind is None:
        trace.version = 1                  # v1: bare status events, no header
    if kind == "header":
        trace.header = record
    elif kind == "tree":
        trace.trees.append(record)
    elif kind in (None, "status", "decision"):
        trace.records.append(record)


def decision_line(record: dict) -> str:
    """A decision record in one line."""
    step = record.get("step")
    if step == "perceive":
        ref = record.get("reference")
        return (f"saw {len(record.get('candidates') or [])} candidates around "
                f"{ref} (frame {record.get('frame', '')}, {record.get('cloud_points', 0)} "
                f"cloud points)")
    if step == "select":
        decisions = record.get("decisions")
        value = record.get("value")
        judged = ("no classifier yet" if decisions is None else
                  f"{sum(d > 0 for d in decisions)} of {len(decisions)} predicted to succeed")
        shown = "" if value is None else f", decision {value:+.3f}"
        return (f"chose candidate {record.get('candidate')} at {record.get('point')}{shown} "
                f"({judged}): {record.get('reason', '')}")
    if step == "act":
        verdict = "success" if record.get("success") else (
            "refused" if record.get("refused") else "failure")
        return f"outcome: {verdict} at {record.get('point')} — {record.get('reason', '')}"
    return json.dumps(record)


def timeline(records: list[dict], *, leaves_only: bool = False,
             leaf_ids: set[int] | None = None, decisions: bool = True) -> list[str]:
    """One line per status change — time, tick, status, the node indented by depth, the
    message — and, with ``decisions``, one line per decision under its node."""
    if leaves_only and leaf_ids is None:                 # v1: a node no other path extends
        paths = {str(r["node"]) for r in records if r.get("type", "status") == "status"}
        leaf_paths = {p for p in paths if not any(q.startswith(p + "/") for q in paths)}
    out = []
    for r in records:
        if leaves_only:
            if leaf_ids is not None and r.get("id") not in leaf_ids:
                continue
            if leaf_ids is None and str(r.get("node")) not in leaf_paths:
                continue
        if r.get("type", "status") == "status":
            out.append(event_line(r, 0 if leaves_only else None))
        elif decisions:
            depth = 0 if leaves_only else str(r["node"]).count("/") + 1
            out.append(f"{'':10}  {'':6} {'':11} {'  ' * depth}↳ {decision_line(r)}")
    return out


def _follow(path: Path, stream: IO[str], poll: float = 0.25) -> Iterator[dict]:
    """Records of a growing trace file, until its ``end`` record (or Ctrl-C)."""
    number = 0
    buffered = ""
    while True:
        chunk = stream.readline()
        if not chunk:
            time.sleep(poll)
            continue
        buffered += chunk
        if not buffered.endswith("\n"):
            continue                             # a line still being written
        number += 1
        record = parse_record(buffered, str(path), number)
        buffered = ""
        if record is None:
            continue
        if record.get("type") == "end":
            return
        yield record


@guard
def main(argv: list[str] | None = None) -> int:
    p = parser("trace", "Print a trace (written with --trace) as a readable timeline.",
               world=False)
    p.add_argument("file", help="trace file (JSON lines, homeskills.trace/2 or version 1)")
    p.add_argument("--status", default=None,
                   help="only events with this status (SUCCESS, FAILURE, RUNNING, ...)")
    p.add_argument("--leaves-only", action="store_true",
                   help="only the leaves (the actions and conditions), flush left")
    p.add_argument("--no-decisions", action="store_true",
                   help="without the decision lines (candidates, chosen point, outcome)")
    p.add_argument("--follow", "-f", action="store_true",
                   help="keep printing as the trace grows, until the run ends (Ctrl-C stops)")
    args = p.parse_args(argv)
    keep = (lambda r: r.get("type", "status") != "status" or r["status"] == args.status.upper()) \
        if args.status else (lambda r: True)
    if args.follow:
        return _main_follow(Path(args.file), args, keep)
    trace = read_trace(args.file)
    if trace.header:
        h = trace.header
        print(f"# {h.get('command', '')}  (home {h.get('home')}, seed {h.get('seed')}, "
              f"{h.get('created', '')}, homeskills {h.get('versions', {}).get('homeskills')})")
    leaf_ids = trace.leaf_ids() if trace.version == 2 else None
    records = [r for r in trace.records if keep(r)]
    for line in timeline(records, leaves_only=args.leaves_only, leaf_ids=leaf_ids,
                         decisions=not args.no_decisions):
        print(line)
    return 0


@contextlib.contextmanager
def _quiet_interrupt():
    """Ctrl-C ends ``--follow`` without a word: nothing was running."""
    try:
        yield
    except KeyboardInterrupt:
        pass


def _main_follow(path: Path, args, keep) -> int:
    try:
        stream = path.open(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"cannot read trace: {exc.strerror}", path=str(path)) from None
    leaves: set[int] = set()
    parents: set[int] = set()
    with stream, _quiet_interrupt():
        for record in _follow(path, stream):
            if record.get("type") == "tree":
                parents |= {n["parent"] for n in record["nodes"]}
                leaves |= {n["id"] for n in record["nodes"]}
                leaves -= parents
                continue
            if record.get("type") == "header" or not keep(record):
                continue
            lines = timeline([record], leaves_only=args.leaves_only,
                             leaf_ids=leaves if "id" in record else None,
                             decisions=not args.no_decisions)
            for line in lines:
                print(line, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
