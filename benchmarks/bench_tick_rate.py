"""``python -m benchmarks.bench_tick_rate [--against REV] [--tours N]``: does keeping the tick
rate slow the simulator down? Alternates home tours of the hrl_lab rocker in one process with
the runner of git revision REV (default HEAD; before the tick rate existed that is a busy loop)
and the current, paced runner; prints median wall times and the simulated robot time (which must
be identical: the simulator is never slept for)."""
from __future__ import annotations

import argparse
import importlib.util
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["main"]


def _runner_at(rev: str):
    source = subprocess.run(["git", "show", f"{rev}:executive/runner.py"], check=True,
                            capture_output=True, text=True).stdout
    path = Path(tempfile.mkdtemp()) / "runner_then.py"
    path.write_text(source)
    spec = importlib.util.spec_from_file_location("runner_then", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules["runner_then"] = module
    spec.loader.exec_module(module)
    return module.run_tree


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.bench_tick_rate",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--against", default="HEAD", help="git revision of the other runner")
    p.add_argument("--tours", type=int, default=5)
    args = p.parse_args(argv)
    import executive.api as api
    from executive.runner import run_tree as paced
    from executive.settings import Settings
    from executive.wiring import open_session
    then = _runner_at(args.against)

    def unpaced(root, **handles):
        handles.pop("rate", None)
        return then(root, **handles)
    walls: dict[str, list[float]] = {"then": [], "paced": []}
    robot_time: dict[str, float] = {}
    for _ in range(args.tours):
        for name, runner in (("then", unpaced), ("paced", paced)):
            api.run_tree = runner
            with tempfile.TemporaryDirectory() as tmp:
                session = open_session("hrl_lab", Path(tmp) / "s.sqlite", seed=0,
                                       image_size=(320, 240), persist_world=False,
                                       settings=Settings.for_image(320, candidates_practice=300,
                                                                   candidates_runtime=300))
                t0, r0 = time.perf_counter(), session.robot.time()
                api.tour(session, "rocker_switch")
                walls[name].append(time.perf_counter() - t0)
                robot_time[name] = session.robot.time() - r0
                session.close()
    api.run_tree = paced
    for name, label in (("then", f"runner of {args.against}"), ("paced", "paced runner")):
        runs = ", ".join(f"{w:.2f}" for w in walls[name])
        print(f"{label}: median {statistics.median(walls[name]):.2f} s wall ({runs}); "
              f"simulated robot time {robot_time[name]:.3f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
