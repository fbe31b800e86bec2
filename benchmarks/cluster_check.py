"""``python -m benchmarks.cluster_check`` (``make cluster-check``): the same small two-device
evaluation on the local process pool (loky), a Dask ``LocalCluster`` and a local Ray runtime,
and whether their reports are identical (they must be: every random choice is seeded per
device, never by the worker that runs it).

Needs the cluster extra: ``pip install -e '.[cluster]'``. Exit status 1 when a report differs,
2 when a backend is not installed. Writes ``OUT/<backend>/`` (default ``out/cluster``).
"""
from __future__ import annotations

import argparse
import shutil
import sys
import time
from pathlib import Path

__all__ = ["main", "SMALL", "TINY", "run_backend"]

TWO_DEVICES = ["--world", "hrl_lab", "--world", "aware_home", "--device", "rocker_switch"]
SMALL = ["--image-size", "160x120", "--candidates", "80", "--trials", "2", "--tries", "2",
         "--max-visits", "3", "--heldout", "1x6", "--adapt-trials", "2", "--baselines",
         "none", "--no-pictures"]
"""Each device: tour, ≤ 3 practice visits, 2 trials per skill, a small held-out curve, 2
adaptation trials."""
TINY = ["--image-size", "80x60", "--candidates", "40", "--trials", "1", "--tries", "2",
        "--max-visits", "1", "--heldout", "0x0", "--adapt-trials", "0", "--baselines", "none",
        "--no-pictures"]
"""Each device: tour, one practice visit, one trial per skill (the test suite's version)."""


def run_backend(backend: str, out: Path, options: list[str], seed: int = 0) -> float:
    """Evaluate the two devices on ``backend`` into ``out`` (replaced); wall seconds."""
    from executive.evaluate import main as evaluate
    shutil.rmtree(out, ignore_errors=True)
    t0 = time.perf_counter()
    code = evaluate([*TWO_DEVICES, *options, "--seed", str(seed), "--jobs", "2",
                     "--backend", backend, "--out", str(out)])
    if code != 0:
        raise SystemExit(code)
    return time.perf_counter() - t0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.cluster_check",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="out/cluster", help="folder of the runs (out/cluster)")
    p.add_argument("--backends", default="dask,ray", help="compared with loky (dask,ray)")
    p.add_argument("--tiny", action="store_true", help="the test suite's tiny settings")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    from executive.evaluation.reproduce import differences
    from executive.evaluation.report import load_results
    from executive.evaluation.tables import summarise
    options = TINY if args.tiny else SMALL
    out = Path(args.out)
    rows, failed = [], False
    for backend in ["loky", *args.backends.split(",")]:
        print(f"--- {backend} ---", flush=True)
        wall = run_backend(backend, out / backend, options, args.seed)
        s = summarise(load_results(out / backend))
        found = [] if backend == "loky" else differences(out / "loky", out / backend)
        failed |= bool(found)
        active = s["methods"].get("active", {})
        rows.append(f"| {backend} | {wall:.0f} | {s['median_examples']} | "
                    f"{active.get('first_try')}/{active.get('trials')} | "
                    f"{'(reference)' if backend == 'loky' else 'yes' if not found else 'NO'} |")
        for line in found:
            print(f"DIFFERS {backend}: {line}")
    print("\n| backend | wall s | examples median | first try | report = loky's |")
    print("|---|---|---|---|---|")
    print("\n".join(rows))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
