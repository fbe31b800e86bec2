"""Benchmark of the learning hot path against one simulator render (not a test).

Run ``python -m benchmarks.bench_learning``. Prints a markdown table of median milliseconds for:
patch features of 1,000 candidates at 640×480, their PCA projection, an SVM fit on 150 examples,
one active-learning pick over 1,000 candidates, the KDE point choice — their sum, and the ratio of
that sum to one 640×480 pybullet TinyRenderer RGB+depth render of a few boxes (target ≤ 0.75).
"""
from __future__ import annotations

import os
import time

import cv2
import numpy as np

from learning import BalancedSVM, PCABasis, choose_point, select
from perception import PatchFeatures

WIDTH, HEIGHT = 640, 480


def _scene_image(rng: np.random.Generator) -> np.ndarray:
    img = rng.integers(0, 256, (HEIGHT // 8, WIDTH // 8, 3), dtype=np.uint8)
    return cv2.resize(img, (WIDTH, HEIGHT), interpolation=cv2.INTER_CUBIC)


class _BoxScene:
    """A pybullet DIRECT client with a floor and five coloured boxes, rendered by TinyRenderer."""

    def __init__(self):
        import pybullet as p                               # only the benchmark touches pybullet

        self._p = p
        self.client = p.connect(p.DIRECT)
        plane = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=self.client)
        p.createMultiBody(0, plane, physicsClientId=self.client)
        rng = np.random.default_rng(0)
        for i in range(5):
            half = rng.uniform(0.1, 0.4, 3)
            shape = p.createVisualShape(p.GEOM_BOX, halfExtents=half.tolist(),
                                        rgbaColor=[*rng.uniform(0.2, 1.0, 3), 1],
                                        physicsClientId=self.client)
            p.createMultiBody(0, -1, shape, basePosition=[1.5 + 0.5 * i, i - 2.0, half[2]],
                              physicsClientId=self.client)
        self.view = p.computeViewMatrix([0, 0, 1.2], [2, 0, 0.8], [0, 0, 1])
        self.projection = p.computeProjectionMatrixFOV(45, WIDTH / HEIGHT, 0.05, 10.0)

    def render(self) -> None:
        self._p.getCameraImage(WIDTH, HEIGHT, self.view, self.projection,
                               renderer=self._p.ER_TINY_RENDERER, physicsClientId=self.client)

    def close(self) -> None:
        self._p.disconnect(self.client)


def _timed_ms(fn) -> float:
    t = time.perf_counter()
    fn()
    return (time.perf_counter() - t) * 1000.0


def run(repeats: int = 15, seed: int = 0) -> dict:
    """Measure every step; returns median milliseconds per step, their sum and the ratio.

    The steps and the render are timed in interleaved rounds, so that a machine shared with
    other work slows both alike; the first round is a warm-up and not counted.
    """
    rng = np.random.default_rng(seed)
    rgb = _scene_image(rng)
    pixels = np.c_[rng.integers(0, WIDTH, 1000), rng.integers(0, HEIGHT, 1000)]
    features = PatchFeatures()
    X = features.compute(rgb, pixels)
    basis = PCABasis(50).fit(X)
    Z = basis.transform(X)
    points = rng.normal(0, 0.04, (1000, 3))
    labelled = rng.choice(1000, 150, replace=False)
    y = (np.linalg.norm(points[labelled, :2] - [0.02, 0.0], axis=1) < 0.03).astype(int)
    y[:2] = (0, 1)
    svm = BalancedSVM(C=1.0, gamma="scale").fit(Z[labelled], y)
    decision = svm.decision_function(Z)
    if (decision > 0).sum() < 10:                    # make sure the KDE branch is measured
        decision = 0.05 - np.linalg.norm(points[:, :2], axis=1)

    steps = {
        "features (1,000 candidates, 640×480)": lambda: features.compute(rgb, pixels),
        "PCA projection (1,000 × 11,532 → 50)": lambda: basis.transform(X),
        "SVM fit (150 examples)": lambda: BalancedSVM(C=1.0, gamma="scale").fit(Z[labelled], y),
        "active-learning pick (1,000 candidates)":
            lambda: select("active", svm, Z, np.random.default_rng(0)),
        "KDE point choice": lambda: choose_point(points, decision),
    }
    scene = _BoxScene()
    try:
        times: dict[str, list[float]] = {name: [] for name in steps}
        renders, sums = [], []
        for round_ in range(repeats + 1):
            render = _timed_ms(scene.render)
            step_times = {name: _timed_ms(fn) for name, fn in steps.items()}
            if round_ == 0:
                continue
            renders.append(render)
            sums.append(sum(step_times.values()))
            for name, ms in step_times.items():
                times[name].append(ms)
    finally:
        scene.close()
    medians = {name: float(np.median(ts)) for name, ts in times.items()}
    total, render = sum(medians.values()), float(np.median(renders))
    return {"steps_ms": medians, "sum_ms": total, "render_ms": render, "ratio": total / render,
            "ratio_per_round_median": float(np.median(np.array(sums) / np.array(renders))),
            "target_ratio": 0.75, "positives_for_kde": int((decision > 0).sum()),
            "load_average_1min": os.getloadavg()[0], "cpus": os.cpu_count()}


def to_markdown(result: dict) -> str:
    lines = ["| step | median ms |", "|---|---|"]
    lines += [f"| {name} | {ms:.2f} |" for name, ms in result["steps_ms"].items()]
    lines += [f"| **sum** | **{result['sum_ms']:.2f}** |",
              f"| one 640×480 TinyRenderer render (RGB+depth) | {result['render_ms']:.2f} |",
              f"| **ratio sum / render** (target ≤ {result['target_ratio']}) | "
              f"**{result['ratio']:.3f}** |",
              f"| ratio per round, median | {result['ratio_per_round_median']:.3f} |",
              f"| (load average {result['load_average_1min']:.2f} on {result['cpus']} CPUs) | |"]
    return "\n".join(lines)


def main() -> None:
    print(to_markdown(run()))


if __name__ == "__main__":
    main()
