"""What every ``python -m executive.<verb>`` shares: common options, logging, the live view
and the trace, and the error guard.

Logging goes to the ``homeskills`` logger (stderr); it is configured here, when a command's
arguments are parsed (``-v`` more, ``-q`` less), never when a module is imported.
"""
from __future__ import annotations

import argparse
import logging
import shlex
import sys
from typing import Callable

from homeskills.errors import HomeskillsError

__all__ = ["parser", "guard", "image_size", "open_from_args", "add_robot_options",
           "check_ground_truth", "add_watch_options", "add_logging_options", "setup_logging",
           "tracer_from_args", "LOGGER"]

LOGGER = "homeskills"


class _Formatter(logging.Formatter):
    """``message`` for INFO, ``level: message`` otherwise (one line each)."""

    def format(self, record: logging.LogRecord) -> str:
        message = record.getMessage()
        if record.levelno == logging.INFO:
            return message
        return f"{record.levelname.lower()}: {message}"


def setup_logging(verbosity: int = 0) -> logging.Logger:
    """Configure the ``homeskills`` logger for a command: INFO (0), DEBUG (>0), WARNING (<0)."""
    logger = logging.getLogger(LOGGER)
    level = logging.DEBUG if verbosity > 0 else logging.WARNING if verbosity < 0 else logging.INFO
    logger.setLevel(level)
    for handler in list(logger.handlers):
        if getattr(handler, "_homeskills", False):
            logger.removeHandler(handler)
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(_Formatter())
    handler._homeskills = True
    logger.addHandler(handler)
    logger.propagate = False
    return logger


def add_logging_options(p: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """``-v``/``-q`` (repeatable) and ``--version``."""
    from homeskills import __version__
    p.add_argument("-v", "--verbose", action="count", default=0,
                   help="more log lines on stderr (debug details)")
    p.add_argument("-q", "--quiet", action="count", default=0,
                   help="fewer lines on stderr: warnings and errors only, no live view")
    p.add_argument("--version", action="version", version=f"homeskills {__version__}")
    return p


class _ArgumentParser(argparse.ArgumentParser):
    """Parses, then configures logging from ``-v``/``-q`` (a command's entry point)."""

    def parse_args(self, args=None, namespace=None):        # type: ignore[override]
        parsed = super().parse_args(args, namespace)
        verbosity = getattr(parsed, "verbose", 0) - getattr(parsed, "quiet", 0)
        if verbosity or not _configured():    # keep what `homeskills -v VERB` set up
            setup_logging(verbosity)
        return parsed


def _configured() -> bool:
    return any(getattr(h, "_homeskills", False) for h in logging.getLogger(LOGGER).handlers)



def image_size(text: str) -> tuple[int, int]:
    """``WxH`` → (W, H)."""
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WxH such as 640x480, got '{text}'") from None
    if w < 8 or h < 8:
        raise argparse.ArgumentTypeError(f"image size {w}x{h} is too small (at least 8x8)")
    return w, h


def candidate_count(text: str) -> int:
    """A number of candidates per capture: an integer, at least 2 (a classifier needs a choice)."""
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got '{text}'") from None
    if n < 2:
        raise argparse.ArgumentTypeError(f"{n} candidates per capture are too few (at least 2)")
    return n


def parser(prog: str, description: str, *, world: bool = True) -> argparse.ArgumentParser:
    """An argument parser with the options every verb takes."""
    p = _ArgumentParser(prog=f"python -m executive.{prog}", description=description)
    add_logging_options(p)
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
        p.add_argument("--candidates", type=candidate_count, default=None,
                       help="candidates per capture (default: 3000 practising, 1500 running)")
        add_method_options(p)
        add_robot_options(p)
    return p


def add_method_options(p: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """``--prior auto|none`` and ``--set NAME=VALUE``: the method's settings
    (``executive.settings.Settings``; docs/method.md)."""
    p.add_argument("--prior", choices=("auto", "none"), default=None,
                   help="borrow examples from the other devices of a device's kind (default: "
                        "auto)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a setting of the method (repeatable), e.g. --set localize=false")
    return p


def add_robot_options(p: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """``--robot NAME`` and ``--robot-config FILE``: which robot plugin (entry-point group
    ``homeskills.robots``) a command drives, and that robot's own settings."""
    p.add_argument("--robot", default="sim", metavar="NAME",
                   help="robot plugin to drive (default: sim, the simulated home); "
                        "'python -m executive.robots' lists the installed ones")
    p.add_argument("--robot-config", default=None, metavar="FILE",
                   help="the robot's own settings, a YAML or TOML file (see the robot's docs)")
    return p


def check_ground_truth(robot: str, what: str) -> None:
    """ConfigError unless ``robot`` can tell and set the true device states (a simulator):
    ``what`` (the evaluation, tuning) needs them."""
    from executive.robots import RobotRegistry
    from homeskills.errors import ConfigError
    plugin = RobotRegistry.discover().get(robot)
    if not plugin.ground_truth:
        raise ConfigError(f"{what} needs the true device states and control of them, which only "
                          f"a simulator has; robot '{robot}' has neither (use --robot sim)")


def add_watch_options(p: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """``--view`` (the live tree) and ``--record`` (a Rerun recording) for verbs that run
    trees."""
    p.add_argument("--view", default="auto", choices=("auto", "tree", "lines", "off"),
                   help="live view on stderr: the tree redrawn in place with every node's "
                        "status (tree), one line per status change (lines), or none; auto: "
                        "tree on a terminal, lines otherwise (-q: off)")
    p.add_argument("--record", default=None, metavar="FILE.rrd",
                   help="write a Rerun recording (camera image, point cloud, candidates by SVM "
                        "decision value, chosen point, outcome, tree status); needs the 'viz' "
                        "extra; open it with 'rerun FILE.rrd'")
    return p


def tracer_from_args(args, session, *, verb: str, argv: list[str] | None = None):
    """The Tracer of a command: the ``--trace`` file (header: home, seed, command, store), the
    live view and the ``--record`` recording."""
    from executive.tracing import Tracer
    sinks = []
    view = getattr(args, "view", "off")
    if getattr(args, "quiet", 0):
        view = "off"
    if view != "off":
        from executive.live import LiveView
        sinks.append(LiveView(sys.stderr, mode=view))
    if getattr(args, "record", None):
        from executive.recording import Recorder
        sinks.append(Recorder(args.record))
    robot = session.robot
    clock = robot.time if robot is not None and hasattr(robot, "time") else None
    words = sys.argv[1:] if argv is None else argv
    store = getattr(session.store, "path", None)
    meta = {"home": session.home.name, "seed": args.seed,
            "command": f"python -m executive.{verb} " + " ".join(shlex.quote(w) for w in words),
            "store": str(store) if store is not None else None}
    return Tracer(getattr(args, "trace", None), clock=clock, meta=meta, sinks=sinks)


def open_from_args(args, *, simulate: bool = True, home=None):
    """A Session from the common options (``home``: the home, when already loaded)."""
    from executive.settings import Settings, parse_overrides
    from executive.wiring import open_session
    overrides = parse_overrides(getattr(args, "set", None) or [])
    if getattr(args, "prior", None):
        overrides["prior"] = args.prior
    settings = Settings.for_image(args.image_size[0], **overrides)
    if args.candidates:
        settings.candidates_practice = settings.candidates_runtime = args.candidates
    return open_session(args.world if home is None else home, args.store, seed=args.seed,
                        image_size=args.image_size,
                        settings=settings, simulate=simulate,
                        robot=getattr(args, "robot", None),
                        robot_config=getattr(args, "robot_config", None))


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
