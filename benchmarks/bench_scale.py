"""Lifelong scale: what one label costs when a skill's store has grown for years (not a test).

Run ``python -m benchmarks.bench_scale``. A store is filled with synthetic examples of one
skill (a disk-shaped success region 2 cm across on a device, 5 % of the labels flipped, each
example with its located reference, as the executive records them) — 100, 1,000 and 10,000 of
them. After each label the executive refits the skill's classifier (:class:`learning.models.
SkillModels`, reading the store) and, when it acts, evaluates it on the capture's candidates
and picks the deepest predicted success (:func:`learning.choice.deepest_point`). Both are
timed with the training window off (every example), at 1,000 and at the default 400 (the
newest 200 successes and 200 failures), and compared with one render of the home's head
camera at the run's image size, measured in the same process.
"""
from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

__all__ = ["fill_store", "label_cost_ms", "run", "to_markdown"]

SIZES = (100, 1000, 10000)
REGION_RADIUS = 0.01
SKILL = "light_switch.up"


def fill_store(store, count: int, rng: np.random.Generator, device: str = "switch") -> None:
    """Append ``count`` synthetic examples of ``SKILL`` on ``device`` to ``store``."""
    from learning.store import Example
    reference = np.array([1.0, 0.0, 1.1])
    for _ in range(count):
        offset = rng.uniform(-0.04, 0.04, 3) * (1.0, 1.0, 0.1)
        label = bool(np.linalg.norm(offset[:2]) < REGION_RADIUS) != (rng.random() < 0.05)
        located = reference + rng.normal(0.0, 0.003, 3)
        store.append(device, SKILL, Example(rng.normal(size=16).astype(np.float32), label,
                                            located + offset, origin="runtime",
                                            reference=located))


def label_cost_ms(store, candidates: int, window: int, rng: np.random.Generator,
                  repeats: int = 5, device: str = "switch") -> dict[str, float]:
    """Median milliseconds of a refit after a new label and of one execution decision."""
    from learning.choice import deepest_point
    from learning.models import FeatureSpace, SkillModels
    from learning.store import Example
    models = SkillModels(store, FeatureSpace("geometry"), window=window)
    fits, decisions = [], []
    reference = np.array([1.0, 0.0, 1.1])
    for _ in range(repeats):
        store.append(device, SKILL, Example(np.zeros(16, np.float32), bool(rng.random() < 0.5),
                                            reference + rng.uniform(-0.04, 0.04, 3),
                                            origin="runtime", reference=reference))
        t = time.perf_counter()
        svm = models.get(device, SKILL)
        fits.append((time.perf_counter() - t) * 1000.0)
        offsets = rng.uniform(-0.04, 0.04, (candidates, 3)) * (1.0, 1.0, 0.1)
        t = time.perf_counter()
        decision = svm.decision_function(models.space.transform(None, offsets, None))
        deepest_point(reference + offsets, decision)
        decisions.append((time.perf_counter() - t) * 1000.0)
    return {"fit": statistics.median(fits), "decision": statistics.median(decisions)}


def run(sizes=SIZES, windows=(0, 1000, 400), candidates: int = 300, image_size=(320, 240),
        home: str = "aware_home", repeats: int = 5, seed: int = 0) -> dict:
    """Cost per label for every store size and window, and the render it is compared with."""
    from benchmarks.bench_world import render_ms
    from learning.store import DeviceStore
    rng = np.random.default_rng(seed)
    render = statistics.median(render_ms(home, repeats=max(5, repeats), image_size=image_size))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        with DeviceStore.open(Path(tmp) / "scale.sqlite") as store:
            have = 0
            for size in sizes:
                fill_store(store, size - have, rng)
                have = size
                for window in windows:
                    cost = label_cost_ms(store, candidates, window, rng, repeats)
                    rows.append({"examples": size, "window": window, **cost,
                                 "ratio": (cost["fit"] + cost["decision"]) / render})
                    have += repeats
    return {"render_ms": render, "image_size": image_size, "home": home,
            "candidates": candidates, "rows": rows}


def to_markdown(result: dict) -> str:
    w, h = result["image_size"]
    lines = [f"One {w}×{h} render of {result['home']}'s head camera: "
             f"{result['render_ms']:.1f} ms (median). Decision: {result['candidates']} "
             f"candidates.", "",
             "| examples of the skill | training window | refit after a label (ms) | "
             "one decision (ms) | (refit + decision) / render |", "|---|---|---|---|---|"]
    for r in result["rows"]:
        window = "all" if not r["window"] else f"newest {r['window']:,}"
        lines.append(f"| {r['examples']:,} | {window} | {r['fit']:.1f} | {r['decision']:.1f} | "
                     f"{r['ratio']:.2f} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.bench_scale",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--image-size", default="320x240", help="the run's image size, WxH")
    p.add_argument("--candidates", type=int, default=300, help="candidates per decision")
    p.add_argument("--sizes", default=",".join(map(str, SIZES)),
                   help="examples per skill, comma-separated")
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args(argv)
    w, h = (int(v) for v in args.image_size.lower().split("x"))
    sizes = tuple(int(s) for s in args.sizes.split(","))
    print(to_markdown(run(sizes, candidates=args.candidates, image_size=(w, h),
                          repeats=args.repeats)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
