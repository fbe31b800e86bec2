"""``python -m executive.demo`` (``make demo``): the whole method on the default home.

Home tour, autonomous practice and the evaluation (test trials with retry, the open-loop
baselines, pictures) of every device of ``aware_home``, two devices at a time;
then the devices of a kind that borrows and has a sibling (the two toggle switches) learned once
more from fresh stores that borrow the other toggle's examples (cross-device priors). Settings
fit 15 minutes on a slow 2-core machine. Prints where the report and the (fresh) stores are, a
summary and the priors table. The full-size run is ``python -m executive.evaluate``.
"""
from __future__ import annotations

import argparse
import shutil
import sys
import time
from pathlib import Path

from executive.cli import guard

__all__ = ["main", "DEMO_ARGS", "PRIOR_ARGS", "priors_table"]

DEMO_ARGS = ["--image-size", "320x240", "--candidates", "600", "--runtime-candidates", "300",
             "--trials", "5", "--max-visits", "60", "--heldout", "0x0", "--adapt-trials", "0",
             "--baselines", "open_loop"]
"""The evaluation options of the demo, measured to fit 15 minutes on a slow 2-core machine
(BENCHMARKS.md): the learning curves, the random and closest-to-boundary learners and the
lifelong run are left to ``python -m executive.evaluate``."""

PRIOR_ARGS = ["--image-size", "320x240", "--candidates", "600", "--runtime-candidates", "300",
              "--trials", "5", "--max-visits", "60", "--heldout", "0x0", "--adapt-trials", "0",
              "--baselines", "none", "--no-pictures"]
"""The priors pass: learning and test trials only."""


@guard
def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m executive.demo", description=__doc__.split(
        "\n\n")[1].replace("\n", " "))
    p.add_argument("--world", default="aware_home",
                   help="home name or path to a home file (default aware_home)")
    p.add_argument("--out", default="out/demo", metavar="DIR",
                   help="report folder; its stores/ and results/ are replaced (default "
                        "./out/demo)")
    p.add_argument("--jobs", type=int, default=2, help="devices in parallel (default 2)")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    borrowers = _borrowing_devices(args.world)          # reads the home file: a bad one stops here
    out = Path(args.out)
    for part in ("stores", "results", "pictures"):       # a fresh store for every demo
        shutil.rmtree(out / part, ignore_errors=True)
    print(f"homeskills demo: tour, practice and evaluation of every device of {args.world}; "
          f"fresh stores in {(out / 'stores').resolve()}", flush=True)
    from executive.evaluate import main as evaluate
    t0 = time.perf_counter()
    code = evaluate(["--world", args.world, "--out", str(out), "--jobs", str(args.jobs),
                     "--seed", str(args.seed), *DEMO_ARGS])
    if code == 0 and borrowers:
        print(f"priors: {', '.join(borrowers)} again from a fresh store, borrowing from the "
              f"other devices of their kind …", flush=True)
        shutil.rmtree(out / "priors", ignore_errors=True)
        code = evaluate(["--world", args.world, "--out", str(out / "priors"), "--jobs",
                         str(args.jobs), "--seed", str(args.seed), "--prior-from", str(out),
                         *[a for d in borrowers for a in ("--device", d)], *PRIOR_ARGS])
        if code == 0:
            print("\n".join(priors_table(out, out / "priors")))
    if code == 0:
        _record(args.world, out, args.seed)
    print(f"demo wall time: {time.perf_counter() - t0:.0f} s; stores: "
          f"{(out / 'stores').resolve()}")
    return code


def _borrowing_devices(world: str) -> list[str]:
    """The devices of the home with another device of their kind, of a kind that borrows
    (``Settings.prior_kinds``)."""
    from collections import Counter
    from executive.settings import Settings
    from executive.wiring import load_home
    home = load_home(world)
    kinds = {stop.device: home.devices[stop.device].kind for stop in home.tour}
    count = Counter(kinds.values())
    borrow = Settings().prior_kinds
    return [d for d, k in kinds.items() if count[k] > 1 and (not borrow or k in borrow)]


def priors_table(scratch: Path, borrowed: Path) -> list[str]:
    """Per skill: examples to converge from scratch and with the other devices' examples
    borrowed, and first-try success with them (two evaluations' results folders)."""
    import json
    lines = ["| device | skill | examples, from scratch | examples, with priors | "
             "first try, with priors |", "|---|---|---|---|---|"]
    totals = []
    for path in sorted((borrowed / "results").glob("*.json")):
        with_prior = json.loads(path.read_text())
        own = scratch / "results" / path.name
        if with_prior.get("error") or not own.exists():
            continue
        alone = json.loads(own.read_text())
        for skill in with_prior["pair"]:
            a, b = alone["table1"][skill]["total"], with_prior["table1"][skill]["total"]
            runs = [t for t in with_prior["trials"].get("active", []) if t["skill"] == skill]
            first = sum(1 for t in runs if t["success"] and t["tries"] == 1)
            lines.append(f"| {with_prior['device']} | {skill} | {a} | {b} | "
                         f"{first}/{len(runs)} |")
            totals.append((a, b))
    if totals:
        import statistics
        lines.append(f"| **median** | | {statistics.median(a for a, _ in totals)} | "
                     f"{statistics.median(b for _, b in totals)} | |")
    return lines


def _record(world: str, out: Path, seed: int) -> None:
    """One more operation of the first toured device with the trained store, recorded for the
    Rerun viewer (with the 'viz' extra) and traced."""
    from executive.recording import contents, rerun_available
    from executive.wiring import load_home
    if not rerun_available():
        print("no recording: the Rerun SDK is not installed (pip install 'homeskills[viz]')")
        return
    home = load_home(world)
    device = home.tour[0].device
    store = out / "stores" / f"{home.name}__{device}.sqlite"
    if not store.exists():
        print(f"no recording: {store} is missing")
        return
    from executive.showcase import record_operation
    rrd, trace, line = record_operation(world, store, device, out, seed=seed,
                                        image_size=(320, 240), candidates=300)
    entities = contents(rrd)
    print(f"recording: {rrd.resolve()} ({len(entities)} entities; open it with 'rerun {rrd}'), "
          f"trace: {trace.resolve()} — {line}")


if __name__ == "__main__":
    sys.exit(main())
