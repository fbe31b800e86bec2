"""A point cloud registered to the RGB image it came from, in the robot base frame."""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from perception.errors import PerceptionError
from perception.frame import Frame

if TYPE_CHECKING:
    import open3d as o3d

__all__ = ["RegisteredCloud", "project_points", "back_project"]


def back_project(frame: Frame, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """The base-frame points (N, 3) that pixels (``rows``, ``cols``) of ``frame`` see at their
    depth (pixel centres at integers)."""
    z = np.asarray(frame.depth)[rows, cols].astype(np.float64)
    K = np.asarray(frame.K, dtype=np.float64)
    x = (cols - K[0, 2]) * z / K[0, 0]
    y = (rows - K[1, 2]) * z / K[1, 1]
    T = np.asarray(frame.T_base_cam, dtype=np.float64)
    return np.stack([x, y, z], axis=1) @ T[:3, :3].T + T[:3, 3]


class RegisteredCloud:
    """3D points in the base frame, each with the image pixel it was measured at.

    Build one with :meth:`from_frame`. ``points`` is (N, 3) float64 metres in the base frame,
    ``pixels`` is (N, 2) int with columns (u = column, v = row), so ``frame.rgb[v, u]`` is the
    colour of ``points[i]``. ``o3d`` is the same cloud as an ``open3d.geometry.PointCloud``.
    """

    def __init__(self, points: np.ndarray, pixels: np.ndarray, frame_id: str = ""):
        points = np.ascontiguousarray(points, dtype=np.float64)
        pixels = np.ascontiguousarray(pixels, dtype=np.int64)
        if points.ndim != 2 or points.shape[1] != 3 or pixels.shape != (len(points), 2):
            raise ValueError(f"points must be (N, 3) and pixels (N, 2); got {points.shape} "
                             f"and {pixels.shape}")
        self.points = points
        self.pixels = pixels
        self.frame_id = frame_id
        self._o3d: o3d.geometry.PointCloud | None = None
        self._tree: o3d.geometry.KDTreeFlann | None = None

    @classmethod
    def from_frame(cls, frame: Frame) -> "RegisteredCloud":
        """Back-project every valid depth pixel of ``frame`` into the base frame.

        Pixels whose depth is NaN, infinite or not positive are dropped. Raises
        :class:`PerceptionError` when no pixel has a valid depth.
        """
        depth = np.asarray(frame.depth, dtype=np.float64)
        if depth.ndim != 2 or np.shape(frame.rgb)[:2] != depth.shape:
            raise PerceptionError(f"frame {frame.frame_id or '(no id)'}: depth {depth.shape} is "
                                  f"not registered to rgb {np.shape(frame.rgb)}")
        rows, cols = np.nonzero(np.isfinite(depth) & (depth > 0))
        if rows.size == 0:
            raise PerceptionError(f"empty point cloud: frame {frame.frame_id or '(no id)'} has no "
                                  f"valid depth in its {depth.shape[1]}x{depth.shape[0]} image")
        return cls(back_project(frame, rows, cols), np.stack([cols, rows], axis=1),
                   frame_id=frame.frame_id)

    def __len__(self) -> int:
        return len(self.points)

    @property
    def o3d(self) -> o3d.geometry.PointCloud:
        """The cloud as an open3d PointCloud (built on first use)."""
        if self._o3d is None:
            import open3d as o3d                # imported on first use: it takes ~1 s to load
            self._o3d = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(self.points))
        return self._o3d

    def nearest(self, query: np.ndarray) -> int:
        """Index of the cloud point nearest to the 3D ``query`` (base frame)."""
        if self._tree is None:
            import open3d as o3d
            self._tree = o3d.geometry.KDTreeFlann(self.o3d)
        q = np.asarray(query, dtype=np.float64).reshape(3)
        found, idx, _ = self._tree.search_knn_vector_3d(q, 1)
        if found < 1:
            raise PerceptionError(f"no cloud point near {q.tolist()}")
        return int(idx[0])


def project_points(frame: Frame, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Project base-frame ``points`` (N, 3) into ``frame``'s image.

    Returns ``(pixels, in_front)``: (N, 2) float pixel coordinates (u, v) and a bool mask of the
    points with positive depth. Pixels may lie outside the image.
    """
    T = np.asarray(frame.T_base_cam, dtype=np.float64)
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    cam = (p - T[:3, 3]) @ T[:3, :3]
    z = cam[:, 2]
    in_front = z > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        uv = (cam[:, :2] / z[:, None]) @ np.diag([frame.K[0, 0], frame.K[1, 1]]) \
            + np.array([frame.K[0, 2], frame.K[1, 2]])
    return uv, in_front
