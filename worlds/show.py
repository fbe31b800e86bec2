"""Show a home: ``python -m worlds.show aware_home [--out DIR]``.

Writes PNGs: the robot's camera view of each device from its parking pose with the lights on
and off (and in each further state its kind names: a drawer open), and a top view of the home
with walls, furniture, devices, parking and practice poses and the pointer hints.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import cv2
import numpy as np

from homeskills.errors import HomeskillsError
from worlds.home import Home

__all__ = ["main", "device_views", "top_view"]


def _run(motion) -> None:
    for _ in motion:
        pass


def _set_all_lights(world, on: bool) -> None:
    """Every device that switches a room's light to its lit (second) or dark (first) state."""
    for name, spec in world.home.devices.items():
        kind = spec.device_kind
        if kind.controls_light:
            world.set_device_state(name, **kind.start_state(first=not on))


def _shots(kind) -> list[tuple[str, bool, dict]]:
    """(label, lights on, the device's state) of each view of a device of ``kind``: lights on and
    off, then each further named state of a kind that does not switch a light itself."""
    first = kind.start_state(first=True)
    shots = [("light_on", True, first), ("light_off", False, first)]
    if not kind.controls_light:
        shots += [(label, True, dict(state)) for label, state in
                  list(kind.states.items())[1:]]
    return shots


def device_views(world, out: Path) -> list[Path]:
    """Camera views of every tour device from its parking pose; returns the files written."""
    written = []
    for stop in world.home.tour:
        spec = world.home.devices[stop.device]
        kind = spec.device_kind
        world.place_robot(stop.parking_pose)
        centre = np.linalg.inv(stop.parking_pose.matrix()) @ np.append(spec.position, 1.0)
        _run(world.robot.look_at(centre[:3]))
        for label, lights, state in _shots(kind):
            _set_all_lights(world, lights)
            if not kind.controls_light:
                world.set_device_state(stop.device, **state)
            frame = world.robot.capture()
            path = out / f"{world.home.name}_{stop.device}_{label}.png"
            cv2.imwrite(str(path), frame.rgb[:, :, ::-1])
            written.append(path)
        world.set_device_state(stop.device, **kind.start_state(first=True))
    return written


def top_view(home: Home, path: Path) -> Path:
    """A labelled plan of the home (matplotlib, no display needed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon, Rectangle

    x0, y0, x1, y1 = home.bounds
    fig, ax = plt.subplots(figsize=(1.6 * (x1 - x0) + 2, 1.6 * (y1 - y0) + 1), dpi=90)
    blocked = np.ma.masked_where(~home.map.blocked, home.map.blocked.astype(float))
    ax.imshow(blocked, origin="lower", extent=(x0, x1, y0, y1), cmap="Greys", alpha=0.18,
              vmin=0, vmax=1.5)
    for room in home.rooms:
        rx0, ry0, rx1, ry1 = room.area
        ax.add_patch(Rectangle((rx0, ry0), rx1 - rx0, ry1 - ry0, fill=False, ls=":", lw=0.8,
                               color="0.5"))
        ax.text(rx0 + 0.1, ry1 - 0.15, room.name, fontsize=9, color="0.35", va="top")
        if room.light:
            ax.plot(*room.light.position[:2], marker="*", ms=12, color="gold", mec="0.4")
    for wall in home.walls:
        ax.add_patch(Polygon(wall.rect().corners(), color="0.25"))
    for item in home.furniture:
        ax.add_patch(Polygon(item.rect().corners(), color=item.color, alpha=0.8, ec="0.3"))
        ax.text(*item.position, item.name, fontsize=6, ha="center", va="center")
    for name, spec in home.devices.items():
        c = spec.device_kind.color
        footprint = spec.footprint()
        if footprint is not None:
            ax.add_patch(Polygon(footprint.corners(), color=c, alpha=0.6, ec="k"))
        ax.plot(*spec.position[:2], "s", color=c, mec="k", ms=7)
        ax.annotate(f"{name}\n({spec.kind})", spec.position[:2] + 0.25 * spec.normal[:2],
                    fontsize=7, ha="center", color=c, weight="bold")
    for k, stop in enumerate(home.tour):
        c = home.devices[stop.device].device_kind.color
        pk = stop.parking_pose
        ax.arrow(pk.x, pk.y, 0.25 * math.cos(pk.theta), 0.25 * math.sin(pk.theta), width=0.03,
                 color=c, length_includes_head=True)
        ax.plot(*stop.hint[:2], "x", color="k", ms=6)
        for pose in stop.practice_poses:
            ax.plot(pose.x, pose.y, "o", color=c, ms=4, alpha=0.8)
            ax.plot([pose.x, pose.x + 0.15 * math.cos(pose.theta)],
                    [pose.y, pose.y + 0.15 * math.sin(pose.theta)], color=c, lw=1)
    sp = home.robot.start_pose
    ax.plot(sp.x, sp.y, "D", color="green", ms=7)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_title(f"{home.name}: walls, furniture, devices (squares), parking poses (arrows), "
                 f"practice poses (dots), hints (x), lights (*), start (diamond)", fontsize=8)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m worlds.show", description=__doc__.split(
        "\n\n")[0])
    parser.add_argument("home", nargs="?", default="aware_home",
                        help="a home name in worlds/homes/ or a path to a home file")
    parser.add_argument("--out", type=Path, default=Path("show"), help="output folder")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--size", default="640x480", help="camera image size WxH")
    args = parser.parse_args(argv)
    try:
        from worlds.home import load_home
        width, height = (int(v) for v in args.size.lower().split("x"))
        home = load_home(args.home)          # before pybullet loads: its banner is no error line
        from worlds.sim import SimWorld
        args.out.mkdir(parents=True, exist_ok=True)
        written = [top_view(home, args.out / f"{home.name}_top.png")]
        with SimWorld(home, seed=args.seed, image_size=(width, height)) as world:
            written += device_views(world, args.out)
    except HomeskillsError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except ValueError as exc:
        print(f"error: --size must be WxH like 640x480 ({exc})", file=sys.stderr)
        return 2
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
