"""The omnidirectional base: the occupancy map, path planning, and the navigation error model.

The base drives a collision-free path through an occupancy grid (A* on the robot-radius-inflated
map) and ends each navigation at the goal plus an error drawn from :class:`NavigationErrorModel`
— a position error along and across the goal heading plus a heading error, calibrated so that a
point 50 cm in front of the robot scatters by ≈ 1.8 cm (forward) and ≈ 2.0 cm (sideways), as
the paper's motion-capture measurements (1.85/1.79 cm and 1.55/2.38 cm). The robot believes it
reached the goal exactly; only the world knows the truth.
"""
from __future__ import annotations

import heapq
import math
from dataclasses import dataclass
from typing import Iterator, Sequence

import numpy as np
from scipy import ndimage

from skills.errors import NavigationError
from skills.robot import Pose2D

__all__ = ["Rect", "OccupancyMap", "NavigationErrorModel", "plan_path", "drive",
           "wrap_angle"]


def wrap_angle(a: float) -> float:
    """An angle in (-π, π]."""
    return math.remainder(a, 2 * math.pi)


@dataclass(frozen=True)
class Rect:
    """An oriented rectangle on the floor: centre, half extents (along its own x, y), yaw."""

    center: tuple[float, float]
    half_extents: tuple[float, float]
    yaw: float = 0.0

    def contains(self, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        dx, dy = xs - self.center[0], ys - self.center[1]
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        return (np.abs(lx) <= self.half_extents[0]) & (np.abs(ly) <= self.half_extents[1])

    def corners(self) -> np.ndarray:
        """(4, 2) corners, counter-clockwise."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        hx, hy = self.half_extents
        local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
        return local @ np.array([[c, s], [-s, c]]) + np.asarray(self.center)


class OccupancyMap:
    """A 2D occupancy grid of the home.

    ``occupied[row, col]`` is True where an obstacle is; ``blocked`` additionally marks cells
    closer than ``robot_radius`` to one (where the base centre may not go). Row = y, col = x.
    """

    def __init__(self, bounds: Sequence[float], occupied: np.ndarray, resolution: float,
                 robot_radius: float):
        self.bounds = tuple(float(b) for b in bounds)
        self.resolution = float(resolution)
        self.robot_radius = float(robot_radius)
        self.occupied = np.asarray(occupied, bool)
        clearance = ndimage.distance_transform_edt(~self.occupied) * self.resolution
        self.blocked = clearance < self.robot_radius + 1e-9
        edge = np.zeros_like(self.blocked)
        edge[0, :] = edge[-1, :] = edge[:, 0] = edge[:, -1] = True
        self.blocked |= edge

    @classmethod
    def from_rects(cls, bounds: Sequence[float], rects: Sequence[Rect], *,
                   resolution: float = 0.05, robot_radius: float = 0.3) -> "OccupancyMap":
        """Rasterise obstacle rectangles into a grid covering ``bounds`` = (x0, y0, x1, y1)."""
        x0, y0, x1, y1 = bounds
        cols = int(math.ceil((x1 - x0) / resolution))
        rows = int(math.ceil((y1 - y0) / resolution))
        xs = x0 + (np.arange(cols) + 0.5) * resolution
        ys = y0 + (np.arange(rows) + 0.5) * resolution
        gx, gy = np.meshgrid(xs, ys)
        occupied = np.zeros((rows, cols), bool)
        for rect in rects:
            occupied |= rect.contains(gx, gy)
        return cls(bounds, occupied, resolution, robot_radius)

    @property
    def shape(self) -> tuple[int, int]:
        return self.occupied.shape

    def cell(self, x: float, y: float) -> tuple[int, int]:
        """(row, col) of a map point (may lie outside the grid)."""
        return (int(math.floor((y - self.bounds[1]) / self.resolution)),
                int(math.floor((x - self.bounds[0]) / self.resolution)))

    def center_of(self, row: int, col: int) -> tuple[float, float]:
        return (self.bounds[0] + (col + 0.5) * self.resolution,
                self.bounds[1] + (row + 0.5) * self.resolution)

    def inside(self, row: int, col: int) -> bool:
        return 0 <= row < self.shape[0] and 0 <= col < self.shape[1]

    def is_free(self, x: float, y: float) -> bool:
        """Whether the base centre may stand at (x, y)."""
        r, c = self.cell(x, y)
        return self.inside(r, c) and not bool(self.blocked[r, c])

    def segment_free(self, a: Sequence[float], b: Sequence[float]) -> bool:
        """Whether the straight segment a → b stays in free space."""
        n = max(2, int(math.dist(a[:2], b[:2]) / (self.resolution / 2)) + 1)
        t = np.linspace(0.0, 1.0, n)
        xs, ys = a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])
        rows = np.floor((ys - self.bounds[1]) / self.resolution).astype(int)
        cols = np.floor((xs - self.bounds[0]) / self.resolution).astype(int)
        inside = (rows >= 0) & (rows < self.shape[0]) & (cols >= 0) & (cols < self.shape[1])
        if not inside.all():
            return False
        return not bool(self.blocked[rows, cols].any())


def plan_path(grid: OccupancyMap, start: Sequence[float], goal: Sequence[float]
              ) -> list[tuple[float, float]]:
    """A collision-free polyline of map points from ``start`` to ``goal`` (A*, 8-connected,
    then shortcut). Raises NavigationError when the goal is blocked or unreachable."""
    sx, sy = float(start[0]), float(start[1])
    gx, gy = float(goal[0]), float(goal[1])
    if not grid.is_free(gx, gy):
        raise NavigationError(f"goal ({gx:.2f}, {gy:.2f}) is inside an obstacle or closer than "
                              f"the robot radius ({grid.robot_radius:g} m) to one")
    if grid.segment_free((sx, sy), (gx, gy)):
        return [(sx, sy), (gx, gy)]
    start_cell, goal_cell = grid.cell(sx, sy), grid.cell(gx, gy)
    if not grid.inside(*start_cell):
        raise NavigationError(f"the robot at ({sx:.2f}, {sy:.2f}) is outside the map")
    lead = []
    if grid.blocked[start_cell]:
        # navigation error can leave the base inside an obstacle's inflated margin: back out
        # to the nearest free cell first (the robot is already there, so the margin is moot)
        escape = _nearest_free(grid, start_cell, max_distance=2 * grid.robot_radius)
        if escape is None:
            raise NavigationError(f"the robot at ({sx:.2f}, {sy:.2f}) is boxed in by obstacles")
        lead, start_cell = [(sx, sy)], escape
    cells = _astar(grid.blocked, start_cell, goal_cell)
    if cells is None:
        raise NavigationError(f"no collision-free path from ({sx:.2f}, {sy:.2f}) to "
                              f"({gx:.2f}, {gy:.2f})")
    first = grid.center_of(*cells[0]) if lead else (sx, sy)
    points = lead + [first] + [grid.center_of(*c) for c in cells[1:-1]] + [(gx, gy)]
    return lead + _shortcut(grid, points[len(lead):])


def _nearest_free(grid: OccupancyMap, cell: tuple[int, int], max_distance: float
                  ) -> tuple[int, int] | None:
    """The free cell nearest ``cell`` within ``max_distance`` metres, or None."""
    free = np.argwhere(~grid.blocked)
    if free.size == 0:
        return None
    d = np.hypot(free[:, 0] - cell[0], free[:, 1] - cell[1]) * grid.resolution
    best = int(np.argmin(d))
    return (int(free[best, 0]), int(free[best, 1])) if d[best] <= max_distance else None


def _astar(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int]
           ) -> list[tuple[int, int]] | None:
    """8-connected A* over a boolean grid (True = blocked) on flat indices of a padded copy;
    the start cell is always allowed (the robot may start in a tight spot)."""
    rows, cols = blocked.shape
    width = cols + 2
    free = np.pad(~blocked, 1, constant_values=False).ravel().tolist()
    s = (start[0] + 1) * width + start[1] + 1
    g = (goal[0] + 1) * width + goal[1] + 1
    free[s] = True
    diag = math.sqrt(2)
    steps = [(-width, 1.0, 0, 0), (width, 1.0, 0, 0), (-1, 1.0, 0, 0), (1, 1.0, 0, 0),
             (-width - 1, diag, -width, -1), (-width + 1, diag, -width, 1),
             (width - 1, diag, width, -1), (width + 1, diag, width, 1)]
    gr, gc = divmod(g, width)

    def h(k: int) -> float:
        r, c = divmod(k, width)
        dr, dc = abs(r - gr), abs(c - gc)
        return (dr + dc) + (diag - 2) * min(dr, dc)

    cost = {s: 0.0}
    came: dict[int, int] = {}
    frontier = [(h(s), s)]
    done = set()
    while frontier:
        _, cur = heapq.heappop(frontier)
        if cur == g:
            break
        if cur in done:
            continue
        done.add(cur)
        base = cost[cur]
        for d, w, a, b in steps:
            nxt = cur + d
            if not free[nxt] or (a and not (free[cur + a] and free[cur + b])):
                continue
            new = base + w
            if new < cost.get(nxt, math.inf):
                cost[nxt] = new
                came[nxt] = cur
                heapq.heappush(frontier, (new + h(nxt), nxt))
    if g not in cost:
        return None
    path = [g]
    while path[-1] != s:
        path.append(came[path[-1]])
    return [(k // width - 1, k % width - 1) for k in reversed(path)]


def _shortcut(grid: OccupancyMap, points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    out = [points[0]]
    i = 0
    while i < len(points) - 1:
        j = len(points) - 1
        while j > i + 1 and not grid.segment_free(points[i], points[j]):
            j -= 1
        out.append(points[j])
        i = j
    return out


@dataclass(frozen=True)
class NavigationErrorModel:
    """Where the base really stops, relative to the goal: Gaussian errors along the goal
    heading (``forward``), across it (``lateral``) and of the heading itself.

    A point at distance d in front of the robot then scatters by ``forward`` along the heading
    and by √(lateral² + (d·σθ)²) across it.
    """

    forward: float = 0.018                    # metres
    lateral: float = 0.010                    # metres
    heading: float = math.radians(2.0)        # radians

    def sample(self, goal: Pose2D, rng: np.random.Generator) -> Pose2D:
        """The true pose the base ends at when it drives to ``goal``."""
        ef, el = rng.normal(0.0, self.forward), rng.normal(0.0, self.lateral)
        eh = rng.normal(0.0, self.heading)
        c, s = math.cos(goal.theta), math.sin(goal.theta)
        return Pose2D(goal.x + c * ef - s * el, goal.y + s * ef + c * el,
                      wrap_angle(goal.theta + eh))

    def point_std(self, distance: float = 0.5) -> tuple[float, float]:
        """Predicted std (forward, sideways) of a point ``distance`` in front of the robot."""
        return self.forward, math.hypot(self.lateral, distance * self.heading)


def drive(start: Pose2D, path: Sequence[tuple[float, float]], end: Pose2D, *, dt: float,
          speed: float = 0.6, turn_rate: float = 1.5) -> Iterator[Pose2D]:
    """Poses of the base, one per control tick of ``dt`` seconds, along ``path`` (whose last
    point is replaced by ``end``'s position), turning from ``start``'s heading to ``end``'s.

    The base is omnidirectional: it translates along the path and turns at the same time; the
    motion takes as long as the slower of the two.
    """
    points = [np.array(p_, float) for p_ in path[:-1]] + [np.array([end.x, end.y])]
    points[0] = np.array([start.x, start.y])
    seg_lengths = [float(np.linalg.norm(b - a)) for a, b in zip(points, points[1:])]
    total = sum(seg_lengths)
    turn = wrap_angle(end.theta - start.theta)
    duration = max(total / speed, abs(turn) / turn_rate, dt)
    ticks = max(1, int(math.ceil(duration / dt)))
    for k in range(1, ticks + 1):
        f = k / ticks
        along = f * total
        pos = points[-1]
        for a, b, length in zip(points, points[1:], seg_lengths):
            if along <= length and length > 0:
                pos = a + (b - a) * (along / length)
                break
            along -= length
        yield Pose2D(float(pos[0]), float(pos[1]), wrap_angle(start.theta + f * turn))
