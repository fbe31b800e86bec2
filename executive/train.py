"""``python -m executive.train``: practise until every practice pose has converged."""
from __future__ import annotations

import sys

from executive.cli import add_watch_options, guard, open_from_args, parser, tracer_from_args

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
    p.add_argument("--strategy", default=None,
                   help="label selection: any registered query strategy (default active; "
                        "'homeskills plugins strategies' lists them)")
    add_watch_options(p)
    args = p.parse_args(argv)
    from executive.api import check_strategy, train
    check_strategy(args.strategy)             # before the store is opened or created
    session = open_from_args(args)
    tracer = tracer_from_args(args, session, verb="train", argv=argv)
    live = next((s for s in tracer.sinks if getattr(s, "mode", "") == "tree"), None)
    tty = sys.stdout.isatty() and live is None
    visits: dict[str, int] = {}

    def on_visit(state):
        visits[state.device] = visits.get(state.device, 0) + 1
        text = _line(state, visits[state.device])
        if live is not None:               # the live tree's title shows the progress
            live.note = text
            return
        print(f"\r{text}\033[K" if tty else text, end="" if tty else "\n", flush=True)

    try:
        states = train(session, args.device, max_visits=args.max_visits,
                       strategy=args.strategy, trace=tracer, on_visit=on_visit)
    finally:
        if tty:
            print()
        tracer.close()
        session.close()
    print(f"{'device':<20} {'skill':<20} {'pos':>4} {'neg':>4} {'poses':>6}")
    for state in states:
        for skill, (neg, pos) in state.labels.items():
            flags = state.converged.get(skill, ())
            print(f"{state.device:<20} {skill:<20} {pos:>4} {neg:>4} {sum(flags):>3}/{len(flags)}")
    return 0 if all(s.poses_done == s.poses_total for s in states) else 1


if __name__ == "__main__":
    sys.exit(main())
