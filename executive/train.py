"""``python -m executive.train``: practise until every practice pose has converged."""
from __future__ import annotations

import sys

from executive.cli import guard, open_from_args, parser

__all__ = ["main"]


def _line(state, visit: int) -> str:
    labels = "  ".join(f"{s} {pos}+/{neg}-" for s, (neg, pos) in state.labels.items())
    return (f"{state.device}: visit {visit}  {labels}  poses converged "
            f"{state.poses_done}/{state.poses_total}")


@guard
def main(argv: list[str] | None = None) -> int:
    p = parser("train", "Practise every toured device (or --device) until all its practice "
                        "poses have converged. Resumable: a second run continues.")
    p.add_argument("--device", default=None, help="only this device")
    p.add_argument("--max-visits", type=int, default=100, help="visits per device at most")
    p.add_argument("--strategy", default=None, choices=("active", "closest", "random"),
                   help="label selection (default active learning)")
    args = p.parse_args(argv)
    from executive.api import train
    session = open_from_args(args)
    tty = sys.stdout.isatty()
    visits: dict[str, int] = {}

    def on_visit(state):
        visits[state.device] = visits.get(state.device, 0) + 1
        text = _line(state, visits[state.device])
        print(f"\r{text}\033[K" if tty else text, end="" if tty else "\n", flush=True)

    try:
        states = train(session, args.device, max_visits=args.max_visits,
                       strategy=args.strategy, trace=args.trace, on_visit=on_visit)
    finally:
        if tty:
            print()
        session.close()
    print(f"{'device':<20} {'skill':<20} {'pos':>4} {'neg':>4} {'poses':>6}")
    for state in states:
        for skill, (neg, pos) in state.labels.items():
            flags = state.converged.get(skill, ())
            print(f"{state.device:<20} {skill:<20} {pos:>4} {neg:>4} {sum(flags):>3}/{len(flags)}")
    return 0 if all(s.poses_done == s.poses_total for s in states) else 1


if __name__ == "__main__":
    sys.exit(main())
