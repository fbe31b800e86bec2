"""Where the robot's own tool is in a capture: :func:`locate_tool`.

An arm whose calibration drifted puts its tool somewhere else than its encoders say; the head
camera still sees where the tool really is. Two captures from the same head pose — one with the
tool stowed, one with it held in free space in front of the device — differ where the tool is:
those pixels came nearer. The tool's parts, as the encoders place them (boxes), are drawn into
the same camera (a ray through every pixel), so that exactly the surfaces the camera would see
are compared; the drawn tool is moved until the centroid of its visible surface matches the
centroid of what the camera saw. The move is the arm's error, in the base frame.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from perception.cloud import back_project
from perception.frame import Frame

__all__ = ["ToolSighting", "locate_tool", "draw_tool", "distance_to_tool", "moved_boxes",
           "changed_pixels", "MIN_CHANGE"]

MIN_CHANGE = 0.01
"""Metres a pixel's depth must come nearer between the captures to count as the tool."""


@dataclass(frozen=True)
class ToolSighting:
    """The tool as a capture saw it. ``offset`` (base frame, m): where it is seen minus where
    the arm says it is (None when it was not seen well enough, ``reason`` says why); ``seen``
    and ``expected``: pixels of the tool found and drawn; ``overlap``: intersection over union
    of the two at the offset found."""

    offset: np.ndarray | None
    seen: int
    expected: int
    overlap: float
    reason: str

    @property
    def found(self) -> bool:
        return self.offset is not None


def moved_boxes(boxes, offset) -> list[tuple[np.ndarray, np.ndarray]]:
    """``boxes`` (``(T_base_box, half_extents)`` pairs) translated by ``offset`` (base frame)."""
    out = []
    for T, half in boxes:
        T = np.array(T, float)
        T[:3, 3] += np.asarray(offset, float)
        out.append((T, np.asarray(half, float)))
    return out


def draw_tool(boxes, frame: Frame, offset=(0.0, 0.0, 0.0)) -> tuple[np.ndarray, np.ndarray]:
    """The tool as ``frame``'s camera would see it: ``boxes`` (``(T_base_box, half_extents)``
    pairs, base frame) moved by ``offset``, ray-cast through every pixel near them. Returns the
    flat indices of the pixels that see the tool and the base-frame points they see."""
    K = np.asarray(frame.K, float)
    T_base_cam = np.asarray(frame.T_base_cam, float)
    T_cam_base = np.linalg.inv(T_base_cam)
    moved = moved_boxes(boxes, offset)
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    cam = np.concatenate([(corners * h) @ T[:3, :3].T + T[:3, 3] for T, h in moved])
    cam = cam @ T_cam_base[:3, :3].T + T_cam_base[:3, 3]
    if np.any(cam[:, 2] <= 1e-3):
        return np.zeros(0, int), np.zeros((0, 3))
    u = K[0, 0] * cam[:, 0] / cam[:, 2] + K[0, 2]
    v = K[1, 1] * cam[:, 1] / cam[:, 2] + K[1, 2]
    c0, c1 = max(0, int(np.floor(u.min()))), min(frame.width - 1, int(np.ceil(u.max())))
    r0, r1 = max(0, int(np.floor(v.min()))), min(frame.height - 1, int(np.ceil(v.max())))
    if c0 > c1 or r0 > r1:
        return np.zeros(0, int), np.zeros((0, 3))
    rows, cols = np.mgrid[r0:r1 + 1, c0:c1 + 1]
    rays = np.stack([(cols.ravel() - K[0, 2]) / K[0, 0], (rows.ravel() - K[1, 2]) / K[1, 1],
                     np.ones(rows.size)], 1)                  # camera frame, z = 1
    depth = np.full(len(rays), np.inf)
    for T, half in moved:
        T_box_cam = np.linalg.inv(T) @ T_base_cam
        origin = T_box_cam[:3, 3]
        direction = rays @ T_box_cam[:3, :3].T
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (-half - origin) / direction
            t2 = (half - origin) / direction
        t1 = np.where(direction == 0, np.where(np.abs(origin) <= half, -np.inf, np.inf), t1)
        t2 = np.where(direction == 0, np.where(np.abs(origin) <= half, np.inf, -np.inf), t2)
        near = np.minimum(t1, t2).max(1)
        far = np.maximum(t1, t2).min(1)
        hit = (far >= near) & (near > 0)
        depth = np.where(hit & (near < depth), near, depth)
    seen = np.isfinite(depth)
    points = (rays[seen] * depth[seen, None]) @ T_base_cam[:3, :3].T + T_base_cam[:3, 3]
    return rows.ravel()[seen] * frame.width + cols.ravel()[seen], points


def distance_to_tool(points: np.ndarray, boxes) -> np.ndarray:
    """Each base-frame point's distance (m) to the nearest of ``boxes`` (0 inside one)."""
    points = np.asarray(points, float).reshape(-1, 3)
    best = np.full(len(points), np.inf)
    for T, half in boxes:
        T = np.asarray(T, float)
        local = (points - T[:3, 3]) @ T[:3, :3]
        outside = np.maximum(np.abs(local) - np.asarray(half, float), 0.0)
        best = np.minimum(best, np.linalg.norm(outside, axis=1))
    return best


def changed_pixels(before: Frame, after: Frame, min_change: float = MIN_CHANGE) -> np.ndarray:
    """Flat indices of the pixels that came at least ``min_change`` nearer (or appeared)."""
    a = np.asarray(after.depth, float)
    b = np.asarray(before.depth, float)
    valid = np.isfinite(a) & (a > 0)
    nearer = valid & (~np.isfinite(b) | (b - a >= min_change))
    return np.flatnonzero(nearer.ravel())


def locate_tool(before: Frame, after: Frame, boxes, *, min_change: float = MIN_CHANGE,
                search: float = 0.06, iterations: int = 10, min_pixels: int = 15,
                min_overlap: float = 0.5) -> ToolSighting:
    """Where the tool that ``after`` shows (and ``before``, from the same head pose, does not)
    lies relative to ``boxes``, the tool's parts where the arm says they are (base frame).

    Only changed pixels whose points lie within ``search`` (m) of the drawn tool count. The
    offset is refined ``iterations`` times; it is returned only when the camera saw at least
    ``min_pixels`` of the tool and the drawn and the seen tool overlap by ``min_overlap``
    (intersection over union) at the offset found.
    """
    if np.shape(before.depth) != np.shape(after.depth):
        raise ValueError(f"captures of different sizes: {np.shape(before.depth)} and "
                         f"{np.shape(after.depth)}")
    changed = changed_pixels(before, after, min_change)
    seen_points = back_project(after, *np.divmod(changed, after.width))
    drawn, _ = draw_tool(boxes, after)
    if len(drawn) < min_pixels:
        return ToolSighting(None, 0, len(drawn), 0.0, f"the tool would cover only {len(drawn)} "
                            f"pixel(s) of the capture")
    near = distance_to_tool(seen_points, boxes) <= search
    seen, seen_points = changed[near], seen_points[near]
    if len(seen) < min_pixels:
        return ToolSighting(None, len(seen), len(drawn), 0.0,
                            f"only {len(seen)} pixel(s) near the tool changed between the "
                            f"captures (the drawn tool covers {len(drawn)})")
    offset = np.zeros(3)
    for _ in range(iterations):
        drawn, drawn_points = draw_tool(boxes, after, offset)
        if len(drawn) < min_pixels:
            break
        step = seen_points.mean(0) - drawn_points.mean(0)
        offset = offset + step
        if np.linalg.norm(step) < 1e-4:
            break
    drawn, _ = draw_tool(boxes, after, offset)
    overlap = len(np.intersect1d(drawn, seen)) / max(1, len(np.union1d(drawn, seen)))
    if overlap < min_overlap:
        return ToolSighting(None, len(seen), len(drawn), overlap,
                            f"the seen and the drawn tool overlap by {overlap:.2f} only")
    return ToolSighting(offset, len(seen), len(drawn), overlap,
                        f"seen {np.linalg.norm(offset) * 100:.1f} cm from where the arm "
                        f"says it is ({len(seen)} pixels, overlap {overlap:.2f})")
