"""``python -m executive.evaluate``: the paper's evaluation in simulation, with a report.

Per device: home tour → practice until converged → test trials (10 per skill, 5 for the HRL
rocker: 110 over both homes) → the same trials with baselines (open loop, random and
closest-to-boundary learners given the same labels) → learning curves on a held-out set labelled
by execution → lifelong adaptation to a miscalibrated arm. Writes ``report.md`` with Tables 1
and 2 beside the paper's numbers, and pictures.
"""
from __future__ import annotations

import shlex
import sys
import time
from pathlib import Path

from executive.cli import (add_robot_options, candidate_count, check_ground_truth, guard,
                           image_size)

__all__ = ["main", "build_parser", "config_from_args"]

DEFAULT_HOMES = ("hrl_lab", "aware_home")


def build_parser():
    import argparse
    p = argparse.ArgumentParser(prog="python -m executive.evaluate",
                                description=__doc__.split("\n\n")[1].replace("\n", " "))
    p.add_argument("--world", action="append", default=None, metavar="HOME",
                   help="home name (in worlds/homes/) or path to a home file; repeat for "
                        "several (default: hrl_lab and aware_home)")
    p.add_argument("--device", action="append", default=None,
                   help="only this device (repeatable)")
    p.add_argument("--out", "--store", dest="out", default=None, metavar="DIR",
                   help="report folder; the stores go in DIR/stores (default: "
                        "./out/evaluation-<time>)")
    p.add_argument("--seed", type=int, default=0, help="seed of every random choice")
    p.add_argument("--trials", type=int, default=None,
                   help="test trials per skill (default: 10, 5 for the HRL rocker)")
    p.add_argument("--tries", type=int, default=5, help="executions per trial at most")
    p.add_argument("--image-size", type=image_size, default=(640, 480), metavar="WxH",
                   help="camera image size (default 640x480; patch windows scale with it)")
    p.add_argument("--candidates", type=candidate_count, default=None, metavar="N",
                   help="candidates per capture, practice and runtime (default 3000 / 1500)")
    p.add_argument("--runtime-candidates", type=candidate_count, default=None, metavar="N",
                   help="candidates per capture at execution (default: as --candidates)")
    p.add_argument("--max-visits", type=int, default=100, help="practice visits per device")
    p.add_argument("--labels-per-visit", type=int, default=6)
    p.add_argument("--heldout", default="3x40", metavar="VIEWSxN",
                   help="held-out set per skill: views × candidates (0x0 skips the curves)")
    p.add_argument("--adapt-trials", type=int, default=20,
                   help="trials per condition of the lifelong-adaptation run (0 skips it)")
    p.add_argument("--baselines", default="open_loop,random,closest",
                   help="comma-separated: open_loop and any registered query strategy other "
                        "than active (default open_loop,random,closest; 'none' for none)")
    p.add_argument("--no-pictures", action="store_true", help="skip overlays and plots")
    p.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="a setting of the method (repeatable), e.g. --set localize=false; "
                        "see executive.settings.Settings")
    p.add_argument("--nav-error-scale", type=float, default=1.0, metavar="X",
                   help="the simulated base localises X times worse (2: forward 3.6 cm, "
                        "lateral 2 cm, heading 4°)")
    p.add_argument("--traces", action="store_true",
                   help="write each device's tour and training traces to DIR/traces")
    p.add_argument("--prior", choices=("auto", "none"), default=None,
                   help="borrow examples from other devices of a kind (default: the "
                        "executive's setting)")
    p.add_argument("--prior-from", default="", metavar="DIR",
                   help="a previous evaluation's folder whose stores the devices borrow from "
                        "(leave-one-device-out: a device never borrows from itself)")
    p.add_argument("--jobs", type=int, default=1, help="devices evaluated in parallel")
    p.add_argument("--backend", default=None,
                   help="where the devices run: loky (default, local processes), dask (the "
                        "scheduler in $DASK_SCHEDULER_ADDRESS, else a local cluster of --jobs "
                        "workers) or ray ($RAY_ADDRESS, else a local runtime); dask and ray "
                        "need pip install 'homeskills[cluster]'")
    p.add_argument("--seeds", default=None, metavar="A..B|S,S,...",
                   help="run the evaluation once per seed (OUT/seed-S) and aggregate medians "
                        "and spreads across seeds in OUT/sweep.md (replaces --seed)")
    add_robot_options(p)
    return p


def config_from_args(args):
    """The EvalConfig the options describe."""
    from executive.evaluation import EvalConfig
    from homeskills.errors import ConfigError
    try:
        views, per_view = (int(v) for v in args.heldout.lower().split("x"))
    except ValueError:
        raise ConfigError(f"--heldout expects VIEWSxN such as 2x30, got '{args.heldout}'") \
            from None
    names = () if args.baselines in ("", "none") else tuple(args.baselines.split(","))
    from executive.querying import learning_strategy_names
    known = ["open_loop"] + [n for n in learning_strategy_names() if n != "active"]
    unknown = [n for n in names if n not in known]
    if unknown:
        raise ConfigError(f"unknown baseline(s) {', '.join(unknown)}; choose from "
                          f"{', '.join(known)} (a baseline learner is any registered query "
                          f"strategy but active)")
    cfg = EvalConfig(seed=args.seed, image_size=tuple(args.image_size), trials=args.trials,
                     max_tries=args.tries, max_visits=args.max_visits,
                     labels_per_visit=args.labels_per_visit, heldout_views=views,
                     heldout_candidates=per_view, adapt_trials=args.adapt_trials,
                     baselines=names, pictures=not args.no_pictures)
    if args.candidates:
        cfg.candidates_practice = cfg.candidates_runtime = args.candidates
    if args.runtime_candidates:
        cfg.candidates_runtime = args.runtime_candidates
    from executive.settings import parse_overrides
    cfg.method = parse_overrides(args.set or [])
    if args.prior:
        cfg.method["prior"] = args.prior
    cfg.prior_from = args.prior_from
    cfg.nav_error_scale = args.nav_error_scale
    cfg.traces = args.traces
    return cfg


@guard
def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    from executive.evaluation import evaluate, write_report
    from executive.evaluation.report import five_lines
    from executive.evaluation.tables import summarise
    from executive.evaluation.cluster import check_backend
    from executive.evaluation.sweep import parse_seeds
    from homeskills.errors import ConfigError
    check_ground_truth(args.robot, "the evaluation")
    if args.robot != "sim":
        raise ConfigError(f"the evaluation runs on the simulated home (--robot sim); robot "
                          f"'{args.robot}' is not wired into it")
    if args.robot_config:
        from executive.robots import RobotRegistry, load_robot_config
        load_robot_config(args.robot_config, RobotRegistry.discover().get(args.robot))
    check_backend(args.backend)
    if args.seeds is not None:
        parse_seeds(args.seeds)               # a mistake is reported before anything runs
    cfg = config_from_args(args)
    homes = tuple(args.world or DEFAULT_HOMES)
    out = Path(args.out or f"out/evaluation-{time.strftime('%Y%m%d-%H%M%S')}")
    command = "python -m executive.evaluate " + " ".join(
        shlex.quote(a) for a in (sys.argv[1:] if argv is None else argv))
    if args.seeds is not None:
        return _sweep(args, cfg, homes, out, command)
    t0 = time.perf_counter()
    results = evaluate(cfg, out, homes, device=args.device, jobs=args.jobs,
                       backend=args.backend)
    wall = time.perf_counter() - t0
    report = write_report(out, results, command=command, wall_s=wall)
    print()
    for line in five_lines(summarise(results)):
        print(line)
    print(f"report: {report.resolve()}  ({wall:.0f} s)")
    return 0


def _sweep(args, cfg, homes, out: Path, command: str) -> int:
    """The evaluation once per seed of ``--seeds``, then the across-seed table."""
    from executive.evaluation import evaluate, write_report
    from executive.evaluation.sweep import (across_seeds_table, aggregate, parse_seeds,
                                            seed_row, write_sweep)
    from executive.evaluation.tables import summarise
    seeds = parse_seeds(args.seeds)
    rows = []
    t0 = time.perf_counter()
    for k, seed in enumerate(seeds, start=1):
        print(f"=== seed {seed} ({k}/{len(seeds)}) ===", flush=True)
        cfg.seed = seed
        t = time.perf_counter()
        folder = out / f"seed-{seed}"
        results = evaluate(cfg, folder, homes, device=args.device, jobs=args.jobs,
                           backend=args.backend)
        write_report(folder, results, command=f"{command}  # seed {seed}",
                     wall_s=time.perf_counter() - t)
        rows.append(seed_row(seed, summarise(results)))
        write_sweep(out, rows, command=command)       # the table so far survives a Ctrl-C
    path = write_sweep(out, rows, command=command)
    print()
    for line in across_seeds_table(aggregate(rows)):
        print(line)
    print(f"sweep: {path.resolve()}  ({time.perf_counter() - t0:.0f} s, {len(seeds)} seeds)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
