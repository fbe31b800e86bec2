"""``python -m executive.demo`` (``make demo``): the whole method on the default home.

Home tour, autonomous practice and the evaluation (test trials with retry, baselines, learning
curves, lifelong adaptation, pictures) of every device of ``aware_home``, two devices at a time,
with settings that finish in well under 15 minutes on 2 cores. Prints where the report and the
(fresh) stores are, and a five-line summary. The full-size run is ``python -m
executive.evaluate``.
"""
from __future__ import annotations

import argparse
import shutil
import sys
import time
from pathlib import Path

from executive.cli import guard

__all__ = ["main", "DEMO_ARGS"]

DEMO_ARGS = ["--image-size", "320x240", "--candidates", "600", "--runtime-candidates", "300",
             "--trials", "10", "--max-visits", "60", "--heldout", "2x30", "--adapt-trials", "10"]
"""The evaluation options of the demo (measured to fit the 15-minute budget; BENCHMARKS.md)."""


@guard
def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m executive.demo", description=__doc__.split(
        "\n\n")[1].replace("\n", " "))
    p.add_argument("--world", default="aware_home", help="home (default aware_home)")
    p.add_argument("--out", default="out/demo", metavar="DIR",
                   help="report folder; its stores/ and results/ are replaced (default "
                        "./out/demo)")
    p.add_argument("--jobs", type=int, default=2, help="devices in parallel (default 2)")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    out = Path(args.out)
    for part in ("stores", "results", "pictures"):       # a fresh store for every demo
        shutil.rmtree(out / part, ignore_errors=True)
    print(f"homeskills demo: tour, practice and evaluation of every device of {args.world}; "
          f"fresh stores in {(out / 'stores').resolve()}", flush=True)
    from executive.evaluate import main as evaluate
    t0 = time.perf_counter()
    code = evaluate(["--world", args.world, "--out", str(out), "--jobs", str(args.jobs),
                     "--seed", str(args.seed), *DEMO_ARGS])
    print(f"demo wall time: {time.perf_counter() - t0:.0f} s; stores: "
          f"{(out / 'stores').resolve()}")
    return code


if __name__ == "__main__":
    sys.exit(main())
