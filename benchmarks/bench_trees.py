"""``python -m benchmarks.bench_trees``: how fast bad tree files are refused, and what watching a
run costs.

1. Wall time of ``python -m executive.run FILE --check`` (a fresh process, imports included) on
   a 5 MB tree file and on a tree nested 3,000 levels deep: each must end in one line.
2. Wall time of the stand-in ``operate`` tree (scripted robot and skills, no simulator) without a
   tracer, with the trace v2 file, and with the trace plus a Rerun recording.
"""
from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _check_seconds(path: Path, repeats: int) -> tuple[float, str]:
    times, line = [], ""
    for _ in range(repeats):
        t = time.perf_counter()
        proc = subprocess.run([sys.executable, "-m", "executive.run", str(path), "--check"],
                              capture_output=True, text=True)
        times.append(time.perf_counter() - t)
        line = proc.stderr.strip()
        assert proc.returncode == 2 and "\n" not in line, proc.stderr[-300:]
    return statistics.median(times), line


def _operate_seconds(folder: Path, mode: str, repeats: int) -> float:
    from executive.context import Context
    from executive.recording import Recorder
    from executive.runner import run_tree
    from executive.subtrees import BuildEnv, operate, tour
    from executive.testing import DEVICE, stand_in_handles
    from executive.tracing import Tracer
    times = []
    for r in range(repeats):
        h = stand_in_handles(folder / f"{mode}{r}.db", seed=r)
        env = BuildEnv(h["home"], h["registry"])
        run_tree(tour(env, DEVICE), context=Context(origin="tour"), **h)
        sinks = [Recorder(folder / f"{mode}{r}.rrd")] if mode == "trace+record" else []
        tracer = None if mode == "none" else Tracer(folder / f"{mode}{r}.jsonl", sinks=sinks)
        t = time.perf_counter()
        run_tree(operate(env, DEVICE, "scripted.on", tries=4, skip_if_done=False),
                 context=Context(), tracer=tracer, **h)
        if tracer is not None:
            tracer.close()
        times.append(time.perf_counter() - t)
        h["store"].close()
    return statistics.median(times)


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        big = folder / "big.yaml"
        big.write_text("tree:\n  verify: {device: a, skill: b, name: '" + "x" * 5_000_000
                       + "'}\n")
        deep = folder / "deep.yaml"
        deep.write_text("tree: " + "{inverter: {child: " * 3000
                        + "{verify: {device: a, skill: b}}" + "}}" * 3000 + "\n")
        print("| measurement | median | note |\n|---|---|---|")
        for name, path in (("5 MB tree file", big), ("3,000-deep tree file", deep)):
            seconds, line = _check_seconds(path, 3)
            print(f"| `run --check` on a {name} | {seconds:.2f} s | {line.split(': ', 1)[-1]} |")
        for mode in ("none", "trace", "trace+record"):
            seconds = _operate_seconds(folder, mode, 3)
            print(f"| stand-in operate tree, tracer: {mode} | {seconds * 1000:.0f} ms | "
                  f"40 candidates, scripted robot |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
