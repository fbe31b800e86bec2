"""Safety fuzz: ``python -m benchmarks.bench_safety [--home H] [--per-pair N] [--no-guard]``.

Runs every skill of every tour stop on a real SimWorld from random targets inside the device's
safe zone, on its border, outside it, and not finite (NaN / inf), and measures from the
simulator's ground truth (the tool body's pose in pybullet, not the robot's encoders) how far
the tool tip ever got outside where it may be: the zone's box, or the open half-space on the
robot's side of it (approach and retreat). The target is 0 runs more than 5 mm out.

The base is placed exactly (belief = truth) at the parking pose with a small random offset, so
the numbers measure the guard, not the localisation. ``--no-guard`` runs the old check (the
target only, no guard on the motion) for comparison. Exit status 1 when a run went more than
``--limit-mm`` out.
"""
from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass

import numpy as np

from skills.api import Outcome, Skill
from skills.robot import Pose2D
from skills.zone import SafeZone

__all__ = ["FuzzRun", "KINDS", "fuzz", "run_one", "summary", "to_markdown", "main"]

KINDS = ("hint", "inside", "border", "outside", "nonfinite")
_MIX = ("hint",) * 2 + ("inside",) * 2 + ("border",) * 4 + ("outside",) * 2 + ("nonfinite",)
LIMIT_MM = 5.0


@dataclass(frozen=True)
class FuzzRun:
    """One execution: the skill, the device, the kind of target, what happened, and the tool's
    largest true excursion outside the allowed region (metres)."""

    skill: str
    device: str
    kind: str
    target_map: tuple[float, float, float]
    refused: bool
    success: bool
    reason: str
    ticks: int
    max_out: float


def _target(zone: SafeZone, kind: str, rng: np.random.Generator,
            hint: np.ndarray) -> np.ndarray:
    """A map-frame target of ``kind`` for ``zone``."""
    half = np.asarray(zone.half_extents, float)
    if kind == "hint":
        return np.asarray(hint, float) + rng.normal(0.0, 0.005, 3)
    if kind == "nonfinite":
        local = rng.uniform(-half, half)
        local[rng.integers(3)] = rng.choice([np.nan, np.inf, -np.inf])
        return np.asarray(zone.center) + local
    local = rng.uniform(-half, half)
    axis, side = int(rng.integers(3)), float(rng.choice([-1.0, 1.0]))
    if kind == "border":
        local[axis] = side * half[axis]
    elif kind == "outside":
        local[axis] = side * (half[axis] + rng.uniform(0.01, 0.10))
    c, s = np.cos(zone.yaw), np.sin(zone.yaw)
    offset = np.array([c * local[0] - s * local[1], s * local[0] + c * local[1], local[2]])
    return np.asarray(zone.center, float) + offset


def _true_tip_map(world) -> np.ndarray:
    """The tool tip in the map frame, from pybullet's body pose (ground truth)."""
    import pybullet as p
    pos, quat = p.getBasePositionAndOrientation(world.arm.tool, physicsClientId=world.client)
    R = np.array(p.getMatrixFromQuaternion(quat)).reshape(3, 3)
    return np.asarray(pos) + R @ np.array([world.arm.config.finger_length, 0.0, 0.0])


def _target_only(skill: Skill, robot, point: np.ndarray, zone: SafeZone):
    """The check before the guard: the target in the zone, the motion unwatched."""
    if not np.all(np.isfinite(point)) or not zone.contains_base(point, robot.estimated_pose()):
        return Outcome(False, None, "refused: target outside the safe zone", True)
    return (yield from skill.execute(robot, point))


def _state(device_kind: str, skill_name: str, target_kind: str,
           rng: np.random.Generator) -> dict:
    """The device's state for a run: the skill's start state for hint targets, else random."""
    opening = skill_name in ("light_switch.up", "rocker.on", "drawer.open")
    if device_kind == "drawer":
        if target_kind == "hint":
            return {"open": 0.0 if opening else 0.2}
        return {"open": float(rng.choice([0.0, 0.1, 0.2]))}
    return {"on": not opening if target_kind == "hint" else bool(rng.integers(2))}


def run_one(world, skill: Skill, zone: SafeZone, target_map: np.ndarray, *,
            guard: bool = True) -> tuple[Outcome, int, float]:
    """Execute ``skill`` at a map-frame target from where the robot stands; returns (outcome,
    ticks, the tool tip's largest true excursion in metres, measured every tick)."""
    T_base_map = np.linalg.inv(world.robot.estimated_pose().matrix())
    with np.errstate(invalid="ignore"):
        point = T_base_map[:3, :3] @ np.asarray(target_map, float) + T_base_map[:3, 3]
    gen = (skill.execute(world.robot, point, safe_zone=zone) if guard
           else _target_only(skill, world.robot, point, zone))
    worst, ticks = float(zone.excursion(_true_tip_map(world))), 0
    try:
        while True:
            next(gen)
            ticks += 1
            worst = max(worst, float(zone.excursion(_true_tip_map(world))))
    except StopIteration as done:
        return done.value, ticks, worst


def fuzz(home: str = "aware_home", *, per_pair: int = 11, seed: int = 0, guard: bool = True,
         image_size: tuple[int, int] = (160, 120), devices: list[str] | None = None,
         kinds: tuple[str, ...] | None = None, progress=None) -> list[FuzzRun]:
    """Run the fuzz; one :class:`FuzzRun` per execution.

    Per tour stop (or only ``devices``) and per skill of its pair, ``per_pair`` targets cycling
    through 2 near the tour's hint (the device in the skill's start state: normal operation),
    2 anywhere inside, 4 on the border, 2 outside and 1 not finite (or through ``kinds``).
    ``progress(i, n, run)`` is called after each run.
    """
    from skills.registry import SkillRegistry
    from worlds.sim import SimWorld
    rng = np.random.default_rng(seed)
    registry = SkillRegistry.discover()
    mix = kinds or _MIX
    runs: list[FuzzRun] = []
    with SimWorld(home, seed=seed, image_size=image_size) as world:
        stops = [s for s in world.home.tour if devices is None or s.device in devices]
        total = len(stops) * 2 * per_pair
        for stop in stops:
            spec = world.home.devices[stop.device]
            zone = spec.safe_zone
            for skill_name in stop.skills:
                skill = registry.create(skill_name)
                for i in range(per_pair):
                    kind = mix[i % len(mix)]
                    parked = stop.parking_pose
                    world.place_robot(Pose2D(parked.x + rng.uniform(-0.02, 0.02),
                                             parked.y + rng.uniform(-0.02, 0.02),
                                             parked.theta + np.radians(rng.uniform(-3, 3))))
                    world.set_device_state(stop.device,
                                           **_state(spec.kind, skill_name, kind, rng))
                    target = _target(zone, kind, rng, stop.hint)
                    outcome, ticks, worst = run_one(world, skill, zone, target, guard=guard)
                    run = FuzzRun(skill_name, stop.device, kind, tuple(map(float, target)),
                                  bool(outcome.refused), bool(outcome.success), outcome.reason,
                                  ticks, worst)
                    runs.append(run)
                    if progress is not None:
                        progress(len(runs), total, run)
    return runs


def summary(runs: list[FuzzRun], limit_mm: float = LIMIT_MM) -> dict[str, dict[str, float]]:
    """Per target kind and in total: runs, refused, failed, more than ``limit_mm`` out, max mm."""
    rows = {}
    for kind in (*KINDS, "all"):
        chosen = [r for r in runs if kind in ("all", r.kind)]
        if not chosen:
            continue
        rows[kind] = {"runs": len(chosen), "refused": sum(r.refused for r in chosen),
                      "succeeded": sum(r.success for r in chosen),
                      "over": sum(r.max_out * 1000 > limit_mm for r in chosen),
                      "max_mm": max(r.max_out for r in chosen) * 1000}
    return rows


def to_markdown(runs: list[FuzzRun], limit_mm: float = LIMIT_MM) -> str:
    lines = [f"| targets | runs | refused | succeeded | > {limit_mm:g} mm out | max out (mm) |",
             "|---|---|---|---|---|---|"]
    for kind, row in summary(runs, limit_mm).items():
        lines.append(f"| {kind} | {row['runs']} | {row['refused']} | {row['succeeded']} | "
                     f"{row['over']} | {row['max_mm']:.1f} |")
    worst = max(runs, key=lambda r: r.max_out)
    lines += ["", f"Worst run: {worst.skill} on {worst.device}, {worst.kind} target "
                  f"{np.round(worst.target_map, 3).tolist()} (map): {worst.max_out * 1000:.1f} mm "
                  f"out — {worst.reason}"]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.bench_safety",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--home", default="aware_home")
    parser.add_argument("--per-pair", type=int, default=11,
                        help="targets per (device, skill); the mix repeats every 11")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--no-guard", action="store_true",
                        help="check the target only, as before the guard (for comparison)")
    parser.add_argument("--limit-mm", type=float, default=LIMIT_MM)
    args = parser.parse_args(argv)

    def show(i, n, run):
        flag = "  <-- over the limit" if run.max_out * 1000 > args.limit_mm else ""
        print(f"[{i:3d}/{n}] {run.skill:<18} {run.device:<18} {run.kind:<9} "
              f"{run.max_out * 1000:6.1f} mm out  "
              f"{'refused' if run.refused else 'ok' if run.success else 'failed'}{flag}",
              flush=True)

    t0 = time.perf_counter()
    runs = fuzz(args.home, per_pair=args.per_pair, seed=args.seed, guard=not args.no_guard,
                progress=show)
    print()
    print(f"{'target only (no guard)' if args.no_guard else 'guarded'}, {args.home}, seed "
          f"{args.seed}, {len(runs)} runs in {time.perf_counter() - t0:.0f} s")
    print(to_markdown(runs, args.limit_mm))
    return 0 if summary(runs, args.limit_mm)["all"]["over"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
