"""``python -m benchmarks.run`` (``make bench``): every benchmark, one markdown page.

The world (render and skill execution times), the learning hot path against one render, the
safety fuzz (how far the tool ever got outside a device's safe zone), the arm check's accuracy
on a drifted arm (and a picture of one check), and the evaluation's
headline numbers (a small evaluation, or ``--evaluation DIR`` to summarise a full
one). Prints the page and writes it to ``--out`` (default ``out/bench/results.md``).
``--soak KILLS`` adds the kill -9 soak of training (:mod:`benchmarks.bench_soak`).
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

__all__ = ["main"]


def _world(home: str, repeats: int) -> str:
    from benchmarks.bench_world import render_ms, skill_ms
    from worlds.home import load_home
    lines = ["| measurement | median ms | note |", "|---|---|---|"]
    renders = render_ms(home, repeats=repeats)
    lines.append(f"| render 640×480 ({home}) | {statistics.median(renders):.1f} | "
                 f"{len(renders)} captures |")
    for stop in load_home(home).tour:
        runs = skill_ms(home, device=stop.device, repeats=max(1, repeats // 2))
        ok = sum(s for _, s in runs)
        lines.append(f"| skill {stop.skills[0]} on {stop.device} (160×120) | "
                     f"{statistics.median(t for t, _ in runs):.1f} | {ok}/{len(runs)} "
                     f"succeeded at the hint |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.run", description=__doc__.split(
        "\n\n")[0])
    p.add_argument("--home", default="aware_home", help="home of the world benchmark")
    p.add_argument("--repeats", type=int, default=6)
    p.add_argument("--evaluation", default=None, metavar="DIR",
                   help="summarise this finished evaluation instead of running a small one")
    p.add_argument("--out", default="out/bench/results.md", metavar="FILE")
    p.add_argument("--soak", type=int, default=0, metavar="KILLS",
                   help="also run the kill -9 soak of training with this many kills (about "
                        "10 minutes for 24; 0: skip it)")
    args = p.parse_args(argv)
    from benchmarks import bench_evaluation, bench_learning
    sections = [f"# homeskills benchmarks — {time.strftime('%Y-%m-%d %H:%M %Z')}", "",
                f"Command: `python -m benchmarks.run {' '.join(argv or sys.argv[1:])}` on "
                f"{os.cpu_count()} CPUs (load average {os.getloadavg()[0]:.2f} at start)", ""]
    t = time.perf_counter()
    print("world benchmark …", flush=True)
    sections += ["## World", "", _world(args.home, args.repeats), ""]
    print("learning benchmark …", flush=True)
    sections += ["## Decision compute vs one render", "",
                 bench_learning.to_markdown(bench_learning.run(repeats=max(5, args.repeats))),
                 ""]
    print("safety fuzz …", flush=True)
    from benchmarks import bench_safety
    sections += ["## Safety fuzz (the tool's true excursion outside the safe zone)", "",
                 f"`python -m benchmarks.bench_safety --home {args.home}`", "",
                 bench_safety.to_markdown(bench_safety.fuzz(args.home)), ""]
    print("arm check …", flush=True)
    from benchmarks import bench_arm_check
    picture = Path(args.out).parent / "armcheck.png"
    sections += ["## Arm check (a drifted arm seen by the head camera)", "",
                 f"`python -m benchmarks.bench_arm_check --home {args.home} --drifts 2 "
                 f"--picture {picture}`", "",
                 bench_arm_check.to_markdown(bench_arm_check.run(
                     [args.home], count=2, picture=picture, progress=None)), ""]
    if args.soak:
        print("kill -9 soak …", flush=True)
        from benchmarks import bench_soak
        sections += ["## Kill -9 soak of training", "",
                     bench_soak.to_markdown(bench_soak.run(kills=args.soak)), ""]
    print("evaluation benchmark …", flush=True)
    if args.evaluation:
        summary = bench_evaluation.summarise_dir(args.evaluation)
        where = f"summary of `{args.evaluation}`"
    else:
        summary = bench_evaluation.run()
        where = f"`{summary['command']}`"
    sections += ["## Evaluation", "", where, "", bench_evaluation.to_markdown(summary), "",
                 f"(all benchmarks: {time.perf_counter() - t:.0f} s)"]
    page = "\n".join(sections) + "\n"
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(page)
    print(page)
    print(f"written to {out.resolve()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
