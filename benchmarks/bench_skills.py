"""Probe maps of the built-in skills in a simulated home (a benchmark, not a test).

``python -m benchmarks.bench_skills [--home aware_home] [--grid 15] [--size 160 120]``

From each tour stop's parking pose, runs the stop's first skill (and, for drawers, the push as
well) at every point of a grid on the device face, each from the skill's start state, and prints
the map ('#' success, '.' failure, '!' verification disagreed with the ground truth), the
agreement and the median milliseconds per execution.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np

from skills.builtin.drawer import DrawerClose, DrawerOpen
from skills.builtin.light_switch import LightSwitchDown, LightSwitchUp
from skills.builtin.rocker import RockerOff, RockerOn
from worlds.bench import really_changed, run_to_end

SKILLS = {s.name: s for s in (LightSwitchUp(), LightSwitchDown(), RockerOn(), RockerOff(),
                              DrawerOpen(), DrawerClose())}
START = {"light_switch.up": {"on": False}, "light_switch.down": {"on": True},
         "rocker.on": {"on": False}, "rocker.off": {"on": True},
         "drawer.open": {"open": 0.0}, "drawer.close": {"open": 0.22}}
EXTENT = {"toggle": (0.04, 0.05), "rocker": (0.04, 0.05), "drawer": (0.30, 0.15)}  # ± y, z


def probe(world, stop, name: str, grid: int):
    """(map lines, agreement, ms per execution) of one skill over a grid on the device face."""
    spec = world.home.devices[stop.device]
    ey, ez = EXTENT[spec.kind]
    ys, zs = np.linspace(-ey, ey, grid), np.linspace(-ez, ez, grid)
    world.place_robot(stop.parking_pose)
    T_base_map = np.linalg.inv(world.true_pose().matrix())
    rows, agree, times = [], 0, []
    for z in zs[::-1]:
        cells = []
        for y in ys:
            world.place_robot(stop.parking_pose)   # stow the tool before the drawer jumps
            world.set_device_state(stop.device, **START[name])
            before = world.ground_truth(stop.device)
            x = before.get("open", 0.0) if abs(y) <= spec.size[0] / 2 and \
                abs(z) <= spec.size[1] / 2 else 0.0
            point = (T_base_map @ spec.T_map_device @ np.array([x, y, z, 1.0]))[:3]
            t0 = time.perf_counter()
            outcome, _ = run_to_end(SKILLS[name].execute(world.robot, point))
            times.append((time.perf_counter() - t0) * 1000)
            truth = really_changed(name, before, world.ground_truth(stop.device))
            agree += truth == outcome.success
            cells.append("#" if truth and outcome.success else
                         "." if not truth and not outcome.success else "!")
        rows.append(f"{z * 100:+6.1f} " + " ".join(cells))
    header = "z\\y cm " + f"{ys[0] * 100:+.1f} … {ys[-1] * 100:+.1f}"
    return [header, *rows], agree / grid ** 2, statistics.median(times)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--home", default="aware_home")
    parser.add_argument("--grid", type=int, default=15)
    parser.add_argument("--size", type=int, nargs=2, default=(160, 120), metavar=("W", "H"))
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    from worlds.sim import SimWorld
    with SimWorld(args.home, seed=args.seed, image_size=tuple(args.size)) as world:
        for stop in world.home.tour:
            names = list(stop.skills) if world.home.devices[stop.device].kind == "drawer" \
                else [stop.skills[0]]
            for name in names:
                lines, agreement, ms = probe(world, stop, name, args.grid)
                print(f"\n{stop.device}: {name}  agreement {agreement:.1%}  "
                      f"median {ms:.0f} ms per execution ({args.size[0]}×{args.size[1]})")
                print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
