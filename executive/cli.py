"""What every ``python -m executive.<verb>`` shares: common options and the error guard."""
from __future__ import annotations

import argparse
import sys
from typing import Callable

from homeskills.errors import HomeskillsError

__all__ = ["parser", "guard", "image_size", "open_from_args"]


def image_size(text: str) -> tuple[int, int]:
    """``WxH`` → (W, H)."""
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WxH such as 640x480, got '{text}'") from None
    if w < 8 or h < 8:
        raise argparse.ArgumentTypeError(f"image size {w}x{h} is too small (at least 8x8)")
    return w, h


def parser(prog: str, description: str, *, world: bool = True) -> argparse.ArgumentParser:
    """An argument parser with the options every verb takes."""
    p = argparse.ArgumentParser(prog=f"python -m executive.{prog}", description=description)
    if world:
        p.add_argument("--world", default="aware_home",
                       help="home name (in worlds/homes/) or path to a home file "
                            "(default: aware_home)")
        p.add_argument("--store", default=None,
                       help="device store file (default: $HOMESKILLS_STORE, else store.sqlite "
                            "in the per-user data directory)")
        p.add_argument("--seed", type=int, default=0, help="seed of every random choice")
        p.add_argument("--trace", default=None, metavar="FILE",
                       help="write a JSON-lines trace of every node status change")
        p.add_argument("--image-size", type=image_size, default=(640, 480), metavar="WxH",
                       help="camera image size (default 640x480)")
        p.add_argument("--candidates", type=int, default=None,
                       help="candidates per capture (default: 3000 practising, 1500 running)")
    return p


def open_from_args(args, *, simulate: bool = True):
    """A Session from the common options."""
    from executive.settings import Settings
    from executive.wiring import open_session
    settings = Settings.for_image(args.image_size[0])
    if args.candidates:
        settings.candidates_practice = settings.candidates_runtime = args.candidates
    return open_session(args.world, args.store, seed=args.seed, image_size=args.image_size,
                        settings=settings, simulate=simulate)


def guard(main: Callable[[list[str] | None], int]) -> Callable[[list[str] | None], int]:
    """Run ``main``; a HomeskillsError or Ctrl-C becomes one line on stderr and exit 2 / 130."""
    def wrapped(argv: list[str] | None = None) -> int:
        try:
            return main(argv)
        except HomeskillsError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:
            print("interrupted: the running skill was stopped; what was recorded is kept",
                  file=sys.stderr)
            return 130
    wrapped.__doc__ = main.__doc__
    return wrapped
