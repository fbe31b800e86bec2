"""``python -m benchmarks.bench_soak``: kill -9 a training again and again — does learning survive?

One device is toured once; two copies of that store then train with the same seed: one
uninterrupted for ``--visits`` practice visits, one killed with SIGKILL at seeded random moments
(``--kills`` times) and restarted after each kill, as a crash or a pulled plug would, until it
has at least as many practice labels as the uninterrupted run. After
every kill the store is checked (SQLite's integrity check; every example committed before the
kill is still there). At the end the two runs are compared per skill: positives, usable
negatives, wrong-state failures (kept out of the classifier), and practice labels per pose.

A restart cannot replay the random state the killed process had reached (it starts again from
the seed), so the two runs do not label the same points: they are compared as two samples of
the same training, not example by example.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
from collections import Counter
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["run", "matches", "to_markdown", "open_cost", "main", "MATCH_TOLERANCE"]


@dataclass
class Snapshot:
    """What a store holds, read after its process ended."""

    ids: set[int]
    balance: dict[str, dict[str, int]]              # skill -> positive / negative / wrong_state
    visits: int
    practice_labels: int
    per_pose: dict[str, int]                        # practice labels by pose index
    integrity: bool


@dataclass
class Soak:
    command: str
    kills: int
    visits: int
    uninterrupted_s: float
    soak_s: float
    restarts: int
    integrity_failures: int
    lost_examples: int
    uninterrupted: dict = field(default_factory=dict)
    killed: dict = field(default_factory=dict)


def _cli(verb: str, store: Path, common: list[str], *extra: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", f"executive.{verb}", *common,
                             "--store", str(store), *extra], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)


def _snapshot(store: Path, device: str) -> Snapshot:
    from learning import DeviceStore
    with DeviceStore.open(store, read_only=True) as s:
        skills = s.device(device).skills
        examples = [e for skill in skills for e in s.examples(device, skill)]
        practice = [e for e in examples if e.origin == "practice"]
        return Snapshot({e.id for e in examples},
                        {skill: s.label_balance(device, skill) for skill in skills},
                        sum(s.visit_counts(device).values()), len(practice),
                        dict(sorted(Counter("reset/check" if e.pose_id is None else
                                            str(e.pose_id) for e in practice).items())),
                        s.integrity_ok())


def _copy_store(src: Path, dst: Path, home: str) -> None:
    """The store (with SQLite's backup) and the simulated home's state file beside it."""
    from learning import DeviceStore
    with DeviceStore.open(src, read_only=True) as s:
        s.backup(dst, overwrite=True)
    world = src.with_name(f"{src.stem}.{home}.world.json")
    if world.exists():
        shutil.copy(world, dst.with_name(f"{dst.stem}.{home}.world.json"))


def _wait(proc: subprocess.Popen, what: str) -> None:
    _, err = proc.communicate()
    if proc.returncode not in (0, 1):               # 1: not converged yet, resumable
        raise RuntimeError(f"{what} exited {proc.returncode}: {err.strip()}")


def run(*, kills: int = 24, visits: int = 20, seed: int = 0, world: str = "hrl_lab",
        device: str = "rocker_switch", image_size: str = "160x120", candidates: int = 120,
        workdir: str | Path = "out/bench/soak", progress=print) -> Soak:
    """Tour, then the uninterrupted and the killed training; returns both runs' snapshots."""
    workdir = Path(workdir)
    if workdir.exists():
        shutil.rmtree(workdir)
    workdir.mkdir(parents=True)
    common = ["--world", world, "--seed", str(seed), "--image-size", image_size,
              "--candidates", str(candidates)]
    toured = workdir / "toured.sqlite"
    progress(f"tour of {device} …")
    _wait(_cli("tour", toured, common, "--device", device), "tour")
    plain, soaked = workdir / "uninterrupted.sqlite", workdir / "killed.sqlite"
    for store in (plain, soaked):
        _copy_store(toured, store, world)
    progress(f"uninterrupted training, {visits} visits …")
    t = time.perf_counter()
    _wait(_cli("train", plain, common, "--device", device, "--max-visits", str(visits)),
          "uninterrupted train")
    uninterrupted_s = time.perf_counter() - t
    target = _snapshot(plain, device).practice_labels
    per_visit = max(1.0, target / max(1, visits))
    t = time.perf_counter()
    _wait(_cli("train", toured, common, "--device", device, "--max-visits", "0"), "startup")
    startup_s = time.perf_counter() - t
    # from half-way through start-up (opening the store, restoring the home) to a few visits in
    window = (0.5 * startup_s, startup_s + 2.0 * uninterrupted_s / max(1, visits))
    rng = np.random.default_rng(seed)
    before = _snapshot(soaked, device)
    done_kills = restarts = integrity_failures = lost = 0
    t = time.perf_counter()
    while before.practice_labels < target:
        left = max(1, math.ceil((target - before.practice_labels) / per_visit))
        proc = _cli("train", soaked, common, "--device", device, "--max-visits", str(left))
        restarts += 1
        if done_kills < kills:
            delay = float(rng.uniform(*window))
            try:
                proc.wait(timeout=delay)
            except subprocess.TimeoutExpired:
                os.kill(proc.pid, signal.SIGKILL)
                proc.wait()
                done_kills += 1
        if proc.returncode != -signal.SIGKILL:
            _wait(proc, "train")
        after = _snapshot(soaked, device)
        integrity_failures += not after.integrity
        lost += len(before.ids - after.ids)
        progress(f"  run {restarts}: {'killed' if proc.returncode == -signal.SIGKILL else 'ended'}"
                 f" ({done_kills}/{kills} kills), practice labels {after.practice_labels}/"
                 f"{target}, visits {after.visits}, {len(after.ids)} examples, integrity "
                 f"{'ok' if after.integrity else 'FAILED'}")
        if proc.returncode != -signal.SIGKILL and after.practice_labels == before.practice_labels:
            break                                    # converged: nothing left to practise
        before = after
    soak_s = time.perf_counter() - t
    command = (f"python -m benchmarks.bench_soak --kills {kills} --visits {visits} --seed {seed} "
               f"--world {world} --device {device} --image-size {image_size} "
               f"--candidates {candidates}")
    return Soak(command, done_kills, visits, uninterrupted_s, soak_s, restarts,
                integrity_failures, lost, asdict(_snapshot(plain, device)),
                asdict(_snapshot(soaked, device)))


MATCH_TOLERANCE = 0.10
"""Largest difference in a skill's positive rate (among usable labels) that still matches."""


def _rate(balance: dict) -> float | None:
    usable = balance["positive"] + balance["negative"]
    return balance["positive"] / usable if usable else None


def matches(soak: Soak) -> dict[str, float | None]:
    """Per skill: |positive rate killed − uninterrupted| (None when a run has no labels)."""
    out = {}
    for skill, b in soak.uninterrupted["balance"].items():
        a, k = _rate(b), _rate(soak.killed["balance"][skill])
        out[skill] = None if a is None or k is None else abs(a - k)
    return out


def to_markdown(soak: Soak) -> str:
    """The comparison as markdown tables plus the soak's checks."""
    diffs = matches(soak)
    ok = all(d is not None and d <= MATCH_TOLERANCE for d in diffs.values())
    lines = [f"`{soak.command}` — {soak.kills} kills, {soak.restarts} starts, "
             f"{soak.uninterrupted_s:.0f} s uninterrupted, {soak.soak_s:.0f} s killed-and-"
             f"restarted; integrity failures {soak.integrity_failures}, examples lost "
             f"{soak.lost_examples}; label balance {'matches' if ok else 'DIFFERS'} "
             f"(positive rate within {MATCH_TOLERANCE:.2f} per skill)", "",
             "| skill | run | positive | negative | wrong-state | positive rate (usable) |",
             "|---|---|---|---|---|---|"]
    for skill in soak.uninterrupted["balance"]:
        for name, snap in (("uninterrupted", soak.uninterrupted), ("killed", soak.killed)):
            b = snap["balance"][skill]
            rate = _rate(b)
            lines.append(f"| {skill} | {name} | {b['positive']} | {b['negative']} | "
                         f"{b['wrong_state']} | {'–' if rate is None else f'{rate:.2f}'} |")
    lines += ["", "| run | visits | practice labels | by practice pose |", "|---|---|---|---|"]
    for name, snap in (("uninterrupted", soak.uninterrupted), ("killed", soak.killed)):
        poses = ", ".join(f"{p}: {n}" for p, n in snap["per_pose"].items())
        lines.append(f"| {name} | {snap['visits']} | {snap['practice_labels']} | {poses} |")
    return "\n".join(lines)


def open_cost(examples: int = 600, dim: int = 11532, repeats: int = 5,
              workdir: str | Path = "out/bench/soak-open") -> dict:
    """What checking a store at open costs (quick_check + every example's checksum): a store of
    ``examples`` paper-sized feature vectors, opened ``repeats`` times."""
    from learning import DeviceStore, Example
    workdir = Path(workdir)
    shutil.rmtree(workdir, ignore_errors=True)
    workdir.mkdir(parents=True)
    path = workdir / "s.sqlite"
    rng = np.random.default_rng(0)
    with DeviceStore.open(path, synchronous="NORMAL") as store:
        for i in range(examples):
            store.append("d", "s", Example(rng.normal(size=dim).astype(np.float32), i % 3 == 0,
                                           np.zeros(3)))
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        DeviceStore.open(path).close()
        times.append(time.perf_counter() - t)
    return {"examples": examples, "megabytes": path.stat().st_size / 1e6,
            "open_ms_median": 1000 * float(np.median(times)), "open_ms": [1000 * t for t in times]}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.bench_soak",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--kills", type=int, default=24)
    p.add_argument("--visits", type=int, default=20,
                   help="practice visits of the uninterrupted run")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--world", default="hrl_lab")
    p.add_argument("--device", default="rocker_switch")
    p.add_argument("--image-size", default="160x120")
    p.add_argument("--candidates", type=int, default=120)
    p.add_argument("--out", default="out/bench/soak", help="working folder (replaced)")
    p.add_argument("--open-cost", action="store_true",
                   help="instead: measure what checking a 600-example store at open costs")
    args = p.parse_args(argv)
    if args.open_cost:
        print(json.dumps(open_cost(), indent=1))
        return 0
    soak = run(kills=args.kills, visits=args.visits, seed=args.seed, world=args.world,
               device=args.device, image_size=args.image_size, candidates=args.candidates,
               workdir=args.out)
    (Path(args.out) / "soak.json").write_text(json.dumps(asdict(soak), indent=1, default=list))
    print(to_markdown(soak))
    ok = all(d is not None and d <= MATCH_TOLERANCE for d in matches(soak).values())
    return 0 if ok and soak.integrity_failures == 0 and soak.lost_examples == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
