"""``python -m executive.propose DEVICE``: a tour stop for a device, proposed from the home's map.

A parking pose 0.62 m in front of the device's face, facing it (where the shipped homes park),
moved along and across the face until the base fits; and practice poses spread over the free
space the robot can reach from there, each at least ``--min-distance`` from the device
(farthest-point sampling from a seeded start), each with a seeded random heading. Prints a
``tour:`` entry to paste into the home file; the home loader then checks it like any other.
"""
from __future__ import annotations

import math
import sys

import numpy as np

from executive.cli import guard, parser

__all__ = ["main", "parking_pose", "practice_poses", "tour_entry"]

PARK_DISTANCE = 0.62


def _reachable(grid, start_xy) -> np.ndarray:
    """Cells the base can reach from ``start_xy`` (the free space connected to it)."""
    from scipy import ndimage
    labels, _ = ndimage.label(~grid.blocked)
    r, c = grid.cell(*start_xy)
    if not grid.inside(r, c) or labels[r, c] == 0:
        return np.zeros_like(grid.blocked)
    return labels == labels[r, c]


def parking_pose(home, device: str) -> tuple[float, float, float]:
    """(x, y, heading rad) in front of the device, facing it; ValueError when none fits."""
    spec = home.devices[device]
    normal = np.array([math.cos(spec.yaw), math.sin(spec.yaw)])
    across = np.array([-normal[1], normal[0]])
    for distance in (PARK_DISTANCE, 0.58, 0.66, 0.70, 0.75, 0.80):
        for offset in (0.0, 0.05, -0.05, 0.10, -0.10, 0.15, -0.15):
            x, y = spec.position[:2] + distance * normal + offset * across
            if home.map.is_free(x, y):
                heading = math.atan2(spec.position[1] - y, spec.position[0] - x)
                return float(x), float(y), heading
    raise ValueError(f"no free parking pose within 0.58–0.80 m in front of '{device}'")


def practice_poses(home, device: str, count: int = 8, *, min_distance: float = 0.5,
                   seed: int = 0) -> list[tuple[float, float, float]]:
    """``count`` poses spread over the reachable free space, ≥ ``min_distance`` from the
    device (farthest-point sampling); the same seed gives the same poses."""
    rng = np.random.default_rng(seed)
    spec, grid = home.devices[device], home.map
    park = parking_pose(home, device)
    rows, cols = np.nonzero(_reachable(grid, park[:2]))
    xy = np.array([grid.center_of(r, c) for r, c in zip(rows, cols)], float).reshape(-1, 2)
    far = np.hypot(*(xy - spec.position[:2]).T) >= min_distance
    xy = xy[far]
    if len(xy) < count:
        raise ValueError(f"only {len(xy)} free cells reachable from the parking pose are "
                         f">= {min_distance} m from '{device}'; {count} practice poses needed")
    chosen = [int(rng.integers(len(xy)))]
    nearest = np.hypot(*(xy - xy[chosen[0]]).T)
    while len(chosen) < count:
        nxt = int(np.argmax(nearest))
        chosen.append(nxt)
        nearest = np.minimum(nearest, np.hypot(*(xy - xy[nxt]).T))
    headings = rng.uniform(-math.pi, math.pi, count)
    return [(float(xy[i, 0]), float(xy[i, 1]), float(h)) for i, h in zip(chosen, headings)]


def tour_entry(home, device: str, count: int = 8, *, min_distance: float = 0.5,
               seed: int = 0) -> str:
    """The proposed ``tour:`` entry as YAML (angles in degrees, as home files write them)."""
    spec = home.devices[device]
    stop = next((s for s in home.tour if s.device == device), None)
    skills = stop.skills if stop is not None else _default_pair(home, device)
    x, y, h = parking_pose(home, device)
    poses = practice_poses(home, device, count, min_distance=min_distance, seed=seed)
    hint = ", ".join(f"{v:.3f}" for v in spec.position)
    lines = [f"  - device: {device}",
             f"    skills: [{', '.join(skills)}]",
             f"    parking_pose: [{x:.3f}, {y:.3f}, {math.degrees(h):.0f}]",
             f"    hint: [{hint}]   # the face centre: on the tour, point at the part to "
             f"operate",
             "    practice_poses:"]
    lines += [f"      - [{px:.2f}, {py:.2f}, {math.degrees(ph):.0f}]" for px, py, ph in poses]
    return "\n".join(lines)


def _default_pair(home, device: str) -> tuple[str, str]:
    kind = home.devices[device].kind
    pairs = {"toggle": ("light_switch.up", "light_switch.down"), "rocker": ("rocker.on",
             "rocker.off"), "drawer": ("drawer.open", "drawer.close")}
    return pairs.get(kind, ("SKILL", "COMPLEMENT"))


@guard
def main(argv: list[str] | None = None) -> int:
    p = parser("propose", "Propose a parking pose and practice poses for a device of a home, "
                          "from its occupancy map: prints a 'tour:' entry to paste into the "
                          "home file.", world=False)
    p.add_argument("device", help="the device, as named in the home file")
    p.add_argument("--world", default="aware_home", help="home name or file (aware_home)")
    p.add_argument("--count", type=int, default=8, help="practice poses (8, as the paper)")
    p.add_argument("--min-distance", type=float, default=0.5,
                   help="metres from the device at least (0.5, as the paper)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random choices")
    args = p.parse_args(argv)
    from executive.wiring import load_home
    from homeskills.errors import ConfigError
    from skills.params import did_you_mean
    home = load_home(args.world)
    if args.device not in home.devices:
        raise ConfigError(f"home '{home.name}' has no device '{args.device}'"
                          f"{did_you_mean(args.device, home.devices)} (devices: "
                          f"{', '.join(home.devices)})")
    if args.count < 1:
        raise ConfigError(f"--count must be at least 1, got {args.count}")
    try:
        print(tour_entry(home, args.device, args.count, min_distance=args.min_distance,
                         seed=args.seed))
    except ValueError as exc:
        raise ConfigError(str(exc)) from None
    return 0


if __name__ == "__main__":
    sys.exit(main())
