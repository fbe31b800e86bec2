"""Which points of a capture belong to the device: what stands off its wall, or is unseen.

A light switch's plate stands a few millimetres off the wall, a rocker's paddle and bezel more, a
drawer's metal handle gives no depth at all. :func:`find_device` fits the dominant surface
around the user's hint (a seeded RANSAC plane), keeps the points that stand off it towards the
camera (clustered with open3d's DBSCAN, the cluster nearest the hint) and the pixels the sensor
missed there (projected onto the surface), and returns that region: its centre is a reference
that does not depend on where the user pointed, and its points are where a skill can act.
"""
from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from perception.cloud import RegisteredCloud, project_points
from perception.frame import Frame

__all__ = ["DeviceRegion", "find_device"]


@dataclass(frozen=True, eq=False)
class DeviceRegion:
    """The device in one capture: ``centre`` (3,) base frame, the surface plane it sits on
    (``normal`` towards the camera, ``offset``: normal·x + offset = 0), the device's own 3D
    points (``points``: standing off the surface or unseen and projected onto it) and which of
    the cloud's points lie on or next to the device (``near``, within ``margin``)."""

    centre: np.ndarray
    normal: np.ndarray
    offset: float
    points: np.ndarray
    near: np.ndarray
    found: bool


def find_device(frame: Frame, cloud: RegisteredCloud, hint: np.ndarray, *,
                radius: float = 0.15, tolerance: float = 0.004, margin: float = 0.015,
                seed: int = 0) -> DeviceRegion:
    """The device around ``hint`` (base frame) in ``frame``/``cloud``; ``found`` is False (and
    ``near`` covers every point within ``radius``) when nothing stands out of the surface.
    The same inputs and seed give the same region."""
    hint = np.asarray(hint, float).reshape(3)
    close = np.flatnonzero(np.linalg.norm(cloud.points - hint, axis=1) < radius)
    everything = np.zeros(len(cloud), bool)
    everything[close] = True
    if close.size < 50:
        return DeviceRegion(hint.copy(), np.array([-1.0, 0, 0]), 0.0, np.zeros((0, 3)),
                            everything, False)
    normal, offset = _dominant_plane(cloud.points[close], tolerance,
                                     np.random.default_rng(int(seed)))
    camera = np.asarray(frame.T_base_cam, float)[:3, 3]
    if normal @ camera + offset < 0:            # make the normal face the camera
        normal, offset = -normal, -offset
    height = cloud.points[close] @ normal + offset
    standing = close[height > tolerance]
    parts = [p for p in (_nearest_cluster(cloud.points[standing], hint),
                         _unseen_on_surface(frame, hint, radius, normal, offset)) if len(p)]
    # the one part nearest the hint: a switch's plate, a drawer's unseen handle
    points = min(parts, key=lambda p: float(np.min(np.linalg.norm(p - hint, axis=1))),
                 default=np.zeros((0, 3)))
    if len(points) < 10:
        return DeviceRegion(hint.copy(), normal, offset, points, everything, False)
    from scipy.spatial import cKDTree
    gap = cKDTree(points).query(cloud.points[close], k=1)[0]
    near = np.zeros(len(cloud), bool)
    near[close[gap <= margin]] = True
    centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
    return DeviceRegion(centre, normal, offset, points, near, True)


def _dominant_plane(points: np.ndarray, tolerance: float, rng: np.random.Generator,
                    iterations: int = 200) -> tuple[np.ndarray, float]:
    """RANSAC: the plane (unit normal, offset) with the most points within ``tolerance``,
    refitted to its inliers by least squares. (open3d's ``segment_plane`` is not repeatable
    from call to call even with its seed set, and the region must be.)"""
    triples = points[rng.integers(len(points), size=(iterations, 3))]
    normals = np.cross(triples[:, 1] - triples[:, 0], triples[:, 2] - triples[:, 0])
    length = np.linalg.norm(normals, axis=1)
    ok = length > 1e-9
    if not ok.any():
        return np.array([-1.0, 0.0, 0.0]), float(points[:, 0].mean())
    normals = normals[ok] / length[ok, None]
    offsets = -np.einsum("ij,ij->i", normals, triples[ok, 0])
    inliers = np.abs(points @ normals.T + offsets) <= tolerance         # (n, planes)
    best = int(np.argmax(inliers.sum(axis=0)))
    fit = points[inliers[:, best]]
    centre = fit.mean(axis=0)
    normal = np.linalg.svd(fit - centre, full_matrices=False)[2][-1]
    return normal, float(-normal @ centre)


def _nearest_cluster(points: np.ndarray, hint: np.ndarray) -> np.ndarray:
    """The DBSCAN cluster (open3d) of ``points`` nearest ``hint``; isolated noise is dropped."""
    if len(points) < 10:
        return np.zeros((0, 3))
    import open3d as o3d
    pc = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    labels = np.asarray(pc.cluster_dbscan(eps=0.006, min_points=8))
    best, best_distance = None, np.inf
    for label in set(labels.tolist()) - {-1}:
        members = points[labels == label]
        if len(members) < 20:
            continue
        distance = float(np.min(np.linalg.norm(members - hint, axis=1)))
        if distance < best_distance:
            best, best_distance = members, distance
    return best if best is not None else np.zeros((0, 3))


def _unseen_on_surface(frame: Frame, hint: np.ndarray, radius: float, normal: np.ndarray,
                       offset: float) -> np.ndarray:
    """The pixels without depth near the hint (a metal handle), as points on the surface:
    the connected blob of them nearest the hint's pixel, each ray cut with the plane."""
    depth = np.asarray(frame.depth)
    missing = ~(np.isfinite(depth) & (depth > 0))
    if not missing.any():
        return np.zeros((0, 3))
    (uv,), ok = project_points(frame, hint[None])
    if not ok[0]:
        return np.zeros((0, 3))
    count, labels = cv2.connectedComponents(missing.astype(np.uint8), connectivity=8)
    rows, cols = np.nonzero(labels > 0)
    if not len(rows):
        return np.zeros((0, 3))
    nearest = np.argmin((cols - uv[0]) ** 2 + (rows - uv[1]) ** 2)
    blob = labels == labels[rows[nearest], cols[nearest]]
    rows, cols = np.nonzero(blob)
    K, T = np.asarray(frame.K, float), np.asarray(frame.T_base_cam, float)
    rays = np.stack([(cols - K[0, 2]) / K[0, 0], (rows - K[1, 2]) / K[1, 1],
                     np.ones(len(rows))], axis=1) @ T[:3, :3].T
    origin = T[:3, 3]
    denominator = rays @ normal
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -(origin @ normal + offset) / denominator
    points = origin + rays * t[:, None]
    keep = np.isfinite(t) & (t > 0) & (np.linalg.norm(points - hint, axis=1) < radius)
    return points[keep]
