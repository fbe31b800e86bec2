"""Where the tool may be while a skill acts on a device: :class:`SafeZone`.

A safe zone is a box around the device (from the home file). With an ``outward`` direction —
the device face's normal, pointing into the room towards the robot — the box has an *open
side*: the half-space beyond the box's face in that direction is free for approaching and
retreating, so the arm can come in from its stowed pose and leave again. Everything nearer the
device than that face must stay inside the box.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from skills.robot import Pose2D

__all__ = ["SafeZone"]


@dataclass(frozen=True)
class SafeZone:
    """A box, rotated by ``yaw`` about z, where the robot may act on a device.

    ``center`` and ``half_extents`` are in metres, in the frame the zone is expressed in (the
    map frame for a home's zones; :meth:`in_base` re-expresses it in a robot's base frame).
    ``outward`` (a direction in the same frame, normalised here) opens the side of the box it
    points to: every point beyond the box's extreme in that direction is allowed too. ``None``
    means no side is open: the tool may only move inside the box, or towards it from outside.
    """

    center: tuple[float, float, float]
    half_extents: tuple[float, float, float]
    yaw: float = 0.0
    outward: tuple[float, float, float] | None = None

    def __post_init__(self) -> None:
        if self.outward is not None:
            n = np.asarray(self.outward, float).reshape(3)
            norm = float(np.linalg.norm(n))
            if not np.isfinite(norm) or norm < 1e-9:
                raise ValueError(f"SafeZone.outward must be a non-zero finite direction, got "
                                 f"{self.outward!r}")
            object.__setattr__(self, "outward", tuple(float(v) for v in n / norm))

    # --- membership ---------------------------------------------------------------------------
    def _local(self, points: np.ndarray) -> np.ndarray:
        """Points (..., 3) in the box's own axes, relative to its centre."""
        d = np.asarray(points, float)[..., :3] - np.asarray(self.center, float)
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1],
                         d[..., 2]], axis=-1)

    def contains_map(self, point_map: np.ndarray) -> bool:
        """Whether a point (in the zone's frame, the map for a home's zones) lies in the box."""
        return bool(self.inside(np.asarray(point_map, float)[:3]))

    def inside(self, points: np.ndarray) -> np.ndarray:
        """For each point (..., 3), in the zone's own frame, whether it lies in the box."""
        local = self._local(points)
        return np.all(np.abs(local) <= np.asarray(self.half_extents, float) + 1e-9, axis=-1)

    def contains_base(self, point_base: np.ndarray, robot_pose: Pose2D) -> bool:
        """Whether a base-frame point lies in the box, for a robot believed at ``robot_pose``."""
        p = robot_pose.matrix() @ np.append(np.asarray(point_base, float)[:3], 1.0)
        return self.contains_map(p[:3])

    # --- how far outside ----------------------------------------------------------------------
    def excursion(self, points: np.ndarray) -> np.ndarray | float:
        """Distance (m) from each point (..., 3) to where the tool may be: 0 inside the box or
        in the open half-space, else the distance to the nearer of the two."""
        local = self._local(points)
        half = np.asarray(self.half_extents, float)
        to_box = np.linalg.norm(np.maximum(np.abs(local) - half, 0.0), axis=-1)
        to_open = self.short_of_open_side(points)
        result = to_box if to_open is None else np.minimum(to_box, to_open)
        return float(result) if np.ndim(result) == 0 else result

    def short_of_open_side(self, points: np.ndarray) -> np.ndarray | float | None:
        """How far (m) each point lies short of the open half-space along ``outward`` (0 when
        it is in it); None for a zone with no open side."""
        if self.outward is None:
            return None
        n = np.asarray(self.outward, float)
        n_local = self._local(np.asarray(self.center, float) + n)
        reach = float(np.abs(n_local) @ np.asarray(self.half_extents, float))
        along = (np.asarray(points, float)[..., :3] - np.asarray(self.center, float)) @ n
        short = np.maximum(reach - along, 0.0)
        return float(short) if np.ndim(short) == 0 else short

    def moved(self, offset: np.ndarray) -> "SafeZone":
        """The same box translated by ``offset`` (metres, in the zone's frame)."""
        center = np.asarray(self.center, float) + np.asarray(offset, float).reshape(3)
        return SafeZone(tuple(float(v) for v in center), tuple(self.half_extents), self.yaw,
                        self.outward)

    def in_base(self, robot_pose: Pose2D) -> "SafeZone":
        """The same zone expressed in the base frame of a robot (believed) at ``robot_pose``."""
        T = np.linalg.inv(robot_pose.matrix())
        center = T[:3, :3] @ np.asarray(self.center, float) + T[:3, 3]
        outward = None if self.outward is None else T[:3, :3] @ np.asarray(self.outward, float)
        return SafeZone(tuple(float(v) for v in center), tuple(self.half_extents),
                        float(self.yaw - robot_pose.theta),
                        None if outward is None else tuple(float(v) for v in outward))
