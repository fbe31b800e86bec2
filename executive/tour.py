"""``python -m executive.tour``: the home tour — initialize every device (or ``--device``)."""
from __future__ import annotations

import sys

from executive.cli import add_watch_options, guard, open_from_args, parser, tracer_from_args

__all__ = ["main"]


@guard
def main(argv: list[str] | None = None) -> int:
    p = parser("tour", "Initialize the devices of the home's tour: store each device, fit its "
                       "PCA basis, and run its skill pair until each skill has a success and a "
                       "failure.")
    p.add_argument("--device", default=None, help="only this device")
    p.add_argument("--max-attempts", type=int, default=100, help="attempts per device (100)")
    add_watch_options(p)
    args = p.parse_args(argv)
    from executive.api import tour
    session = open_from_args(args)
    tracer = None
    try:
        tracer = tracer_from_args(args, session, verb="tour", argv=argv)
        for state in tour(session, args.device, max_attempts=args.max_attempts,
                          trace=tracer):
            info = session.store.device(state.device)
            labels = ", ".join(f"{s}: {pos} success / {neg} failure"
                               for s, (neg, pos) in state.labels.items())
            print(f"stored {state.device}: parking pose {tuple(round(v, 2) for v in info.parking_pose)}, "
                  f"{len(info.practice_poses)} practice poses, PCA basis, {labels}")
    finally:
        if tracer is not None:
            tracer.close()
        session.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
