"""Benchmark the simulated world: ``python -m benchmarks.bench_world [--home H] [--repeats N]``.

Prints the median wall-clock milliseconds of one head-camera render (640×480 by default) and of
one skill execution (the tour's first skill at its hint, physics only — the images a skill takes
for its verification are part of it). The functions are importable for other benchmarks.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np

from worlds.bench import finish

__all__ = ["render_ms", "skill_ms", "main"]


def _hint_in_base(world, stop) -> np.ndarray:
    return (np.linalg.inv(world.robot.estimated_pose().matrix()) @ np.append(stop.hint, 1.0))[:3]


def render_ms(home: str = "aware_home", *, device: str | None = None, repeats: int = 10,
              image_size: tuple[int, int] = (640, 480), seed: int = 0) -> list[float]:
    """Milliseconds of each of ``repeats`` captures of a device from its parking pose."""
    from worlds.sim import SimWorld
    with SimWorld(home, seed=seed, image_size=image_size) as world:
        stop = world.home.tour_stop(device) if device else world.home.tour[0]
        world.place_robot(stop.parking_pose)
        finish(world.robot.look_at(_hint_in_base(world, stop)))
        world.robot.capture()                           # warm-up: textures, meshes
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            world.robot.capture()
            times.append((time.perf_counter() - t0) * 1000.0)
        return times


def skill_ms(home: str = "aware_home", *, device: str | None = None, repeats: int = 5,
             image_size: tuple[int, int] = (160, 120), seed: int = 0) -> list[tuple[float, bool]]:
    """(milliseconds, success) of each of ``repeats`` executions of the tour stop's first
    skill at the hint, the world reset to the skill's start state between runs."""
    from skills.registry import SkillRegistry
    from worlds.sim import SimWorld
    registry = SkillRegistry.discover()
    with SimWorld(home, seed=seed, image_size=image_size) as world:
        stop = world.home.tour_stop(device) if device else world.home.tour[0]
        kind = world.home.devices[stop.device].kind
        skill = registry.create(stop.skills[0])
        results = []
        for _ in range(repeats):
            world.place_robot(stop.parking_pose)
            world.set_device_state(stop.device, **({"open": 0.0} if kind == "drawer"
                                                   else {"on": False}))
            point = _hint_in_base(world, stop)
            t0 = time.perf_counter()
            outcome = finish(skill.execute(world.robot, point,
                                           safe_zone=world.home.devices[stop.device].safe_zone))
            results.append(((time.perf_counter() - t0) * 1000.0, bool(outcome.success)))
        return results


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.bench_world",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--home", default="aware_home")
    parser.add_argument("--repeats", type=int, default=10)
    args = parser.parse_args(argv)
    renders = render_ms(args.home, repeats=args.repeats)
    print(f"render 640x480 ({args.home}): median {statistics.median(renders):.1f} ms "
          f"over {len(renders)} captures")
    try:
        from worlds.home import load_home
        for stop in load_home(args.home).tour:
            runs = skill_ms(args.home, device=stop.device, repeats=max(1, args.repeats // 2))
            ms = statistics.median(t for t, _ in runs)
            ok = sum(s for _, s in runs)
            print(f"skill {stop.skills[0]} on {stop.device}: median {ms:.1f} ms "
                  f"({ok}/{len(runs)} succeeded at the hint)")
    except ImportError as exc:  # the skills are written by others; report, do not fail
        print(f"skill benchmark skipped: {exc}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
