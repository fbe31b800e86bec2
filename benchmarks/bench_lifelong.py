"""Lifelong adaptation over many draws: every trained device of an evaluation, its arm drifted.

Run ``python -m benchmarks.bench_lifelong EVALUATION_DIR [--seeds 0..2] [--compare NAME=VALUE]``.
The evaluation's lifelong stage is one sample per device (one seed of the world and the plan);
this runs it again from each of the folder's trained stores (as they were before that stage: the
lifelong trials' examples removed from a copy, the folder untouched), once per seed: the arm
miscalibrated by ``--offset`` (default the evaluation's 2 cm drop), ``--trials`` trials
alternating the device's skill pair with runtime learning, and reports how many trials pass
before first-try success is back to >= 90 % over a window of 10. With ``--compare``, each draw
runs again with that setting changed (same store, seed and plan: like with like).
"""
from __future__ import annotations

import argparse
import json
import shutil
import sqlite3
import statistics
import tempfile
from pathlib import Path

__all__ = ["trained_copy", "run_draw", "run", "to_markdown", "main"]

WINDOW = 10


def trained_copy(store: Path, folder: Path) -> Path:
    """A copy of ``store`` without the evaluation's trial examples (its state after training)."""
    target = folder / store.name
    for suffix in ("", "-wal", "-shm"):
        source = Path(str(store) + suffix)
        if source.exists():
            shutil.copy(source, str(target) + suffix)
    with sqlite3.connect(target) as db:
        db.execute("DELETE FROM examples WHERE tag LIKE 'trial:%'")
    return target


def run_draw(store: Path, config: dict, seed: int, *, trials: int, offset, method: dict
             ) -> list[bool]:
    """First-try success of each lifelong trial from ``store`` (a trained copy: it is written
    to), for one seed, with the evaluation's ``config`` and the settings overrides ``method``."""
    from executive.evaluation.config import EvalConfig, derive_seed
    from executive.evaluation.device import make_settings
    from executive.evaluation.lifelong import adaptation_plan, run_adaptation
    from executive.wiring import open_session
    home, device = store.stem.split("__")
    cfg = EvalConfig.from_dict({**config, "method": {**config.get("method", {}), **method}})
    session = open_session(home, store, seed=derive_seed(seed, "device", home, device),
                           image_size=tuple(cfg.image_size), settings=make_settings(cfg),
                           persist_world=False)
    try:
        stop = session.home.tour_stop(device)
        pair = tuple(stop.skills)
        plan = adaptation_plan(seed, home, device, pair, trials, len(stop.practice_poses))
        runs = run_adaptation(session, plan, kind=session.home.devices[device].kind, pair=pair,
                              tries=cfg.max_tries, offset=offset, learn=True)
    finally:
        session.close()
    return [bool(r["success"] and r["tries"] == 1) for r in runs]


def run(folder: Path, seeds, *, trials: int = 20, offset=None, compare: dict | None = None,
        devices=(), progress=print) -> list[dict]:
    """One row per (device, seed, condition): first tries and trials to recover."""
    from executive.evaluation.lifelong import trials_to_recover
    conditions = {"default": {}}
    if compare:
        conditions[", ".join(f"{k}={v}" for k, v in compare.items())] = dict(compare)
    rows = []
    stores = sorted(p for p in (folder / "stores").glob("*.sqlite") if p.stem.count("__") == 1
                    and (not devices or p.stem.split("__")[1] in devices))
    for store in stores:
        config = json.loads((folder / "results" / f"{store.stem}.json").read_text())["config"]
        drift = offset if offset is not None else config.get("calibration_offset",
                                                              [0.0, 0.0, -0.02])
        for seed in seeds:
            for name, method in conditions.items():
                with tempfile.TemporaryDirectory() as tmp:
                    first = run_draw(trained_copy(store, Path(tmp)), config, seed,
                                     trials=trials, offset=drift, method=method)
                row = {"device": store.stem.replace("__", "/"), "seed": seed, "condition": name,
                       "first": first,
                       "recovered": trials_to_recover(first, min(WINDOW, len(first)))}
                rows.append(row)
                if progress is not None:
                    progress(f"{row['device']} seed {seed} {name}: {sum(first)}/{len(first)} "
                             f"first tries, recovered after {row['recovered']}")
    return rows


def to_markdown(rows: list[dict]) -> str:
    """Per condition: devices back within 10 trials per seed, and the trials each took."""
    lines = ["| condition | seed | back to ≥ 90 % within 10 | trials before, per device | "
             "first tries |", "|---|---|---|---|---|"]
    for name in dict.fromkeys(r["condition"] for r in rows):
        for seed in dict.fromkeys(r["seed"] for r in rows):
            mine = [r for r in rows if r["condition"] == name and r["seed"] == seed]
            back = sum(r["recovered"] is not None and r["recovered"] <= WINDOW for r in mine)
            each = ", ".join("–" if r["recovered"] is None else str(r["recovered"]) for r in mine)
            first = sum(sum(r["first"]) for r in mine)
            total = sum(len(r["first"]) for r in mine)
            lines.append(f"| {name} | {seed} | {back} of {len(mine)} | {each} | "
                         f"{first}/{total} |")
        mine = [r for r in rows if r["condition"] == name]
        took = [r["recovered"] if r["recovered"] is not None else float("inf") for r in mine]
        back = sum(t <= WINDOW for t in took)
        median = statistics.median(took)
        lines.append(f"| {name} | all | {back} of {len(mine)} | median "
                     f"{'–' if median == float('inf') else f'{median:g}'} | "
                     f"{sum(sum(r['first']) for r in mine)}/{sum(len(r['first']) for r in mine)} |")
    devices = ", ".join(dict.fromkeys(r["device"] for r in rows))
    return "\n".join(lines) + f"\n\nDevices, in order: {devices}.\n"


def _seeds(text: str) -> list[int]:
    if ".." in text:
        a, b = text.split("..")
        return list(range(int(a), int(b) + 1))
    return [int(s) for s in text.split(",") if s]


def main(argv: list[str] | None = None) -> int:
    from executive.settings import parse_overrides
    p = argparse.ArgumentParser(prog="python -m benchmarks.bench_lifelong",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("folder", type=Path, help="an evaluation's folder (its stores/ and results/)")
    p.add_argument("--seeds", default="0..2", help="A..B or S,S,... (default 0..2)")
    p.add_argument("--trials", type=int, default=20, help="lifelong trials per draw")
    p.add_argument("--offset", default=None,
                   help="the arm's drift x,y,z in metres (default: the evaluation's)")
    p.add_argument("--compare", action="append", default=[], metavar="NAME=VALUE",
                   help="also run each draw with this setting (repeatable)")
    p.add_argument("--device", action="append", default=[], help="only this device (repeatable)")
    p.add_argument("--out", type=Path, default=None, help="write the table here too")
    args = p.parse_args(argv)
    if not (args.folder / "stores").is_dir():
        p.error(f"{args.folder}: no stores/ folder — give an evaluation's output folder")
    offset = None if args.offset is None else [float(v) for v in args.offset.split(",")]
    rows = run(args.folder, _seeds(args.seeds), trials=args.trials, offset=offset,
               compare=parse_overrides(args.compare) if args.compare else None,
               devices=tuple(args.device))
    page = to_markdown(rows)
    print(page)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(page)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
