"""``python -m executive.trace FILE``: a JSON-lines trace as a readable timeline."""
from __future__ import annotations

import json
import sys
from pathlib import Path

from executive.cli import guard, parser
from homeskills.errors import ConfigError

__all__ = ["main", "read_trace", "timeline"]


def read_trace(path: str | Path) -> list[dict]:
    """The events of a trace file; ConfigError naming the line of a broken one."""
    events = []
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise ConfigError(f"cannot read trace: {exc.strerror}", path=str(path)) from None
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            event = json.loads(line)
        except json.JSONDecodeError as exc:
            raise ConfigError(f"not a JSON line: {exc.msg}", path=str(path), line=number) from None
        if not isinstance(event, dict) or "node" not in event or "status" not in event:
            raise ConfigError("not a trace event (needs 'node' and 'status')", path=str(path),
                              line=number)
        events.append(event)
    return events


def timeline(events: list[dict], *, leaves_only: bool = False) -> list[str]:
    """One line per event: time, tick, status, the node indented by depth, the message."""
    out = []
    for e in events:
        parts = str(e["node"]).split("/")
        t = e.get("time")
        stamp = f"{t:10.2f}" if isinstance(t, (int, float)) else " " * 10
        message = f"  — {e['message']}" if e.get("message") else ""
        out.append(f"{stamp}  #{e.get('tick', ''):<5} {e['status']:<11} "
                   f"{'  ' * (len(parts) - 1)}{parts[-1]}{message}")
    return out


@guard
def main(argv: list[str] | None = None) -> int:
    p = parser("trace", "Print a trace (written with --trace) as a readable timeline.",
               world=False)
    p.add_argument("file", help="trace file (JSON lines)")
    p.add_argument("--status", default=None,
                   help="only events with this status (SUCCESS, FAILURE, RUNNING, ...)")
    args = p.parse_args(argv)
    events = read_trace(args.file)
    if args.status:
        events = [e for e in events if e["status"] == args.status.upper()]
    for line in timeline(events):
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
