"""Tests of the registered point cloud built from an RGB-D frame."""
import numpy as np
import pytest

from perception.errors import PerceptionError
from perception import Frame, RegisteredCloud, project_points


def _frame(depth, T=None):
    H, W = depth.shape
    K = np.array([[100.0, 0, W / 2], [0, 100.0, H / 2], [0, 0, 1]])
    if T is None:
        # camera looking along base +x: camera z -> base x, camera x -> base -y, camera y -> base -z
        T = np.eye(4)
        T[:3, :3] = np.array([[0, 0, 1], [-1, 0, 0], [0, -1, 0]], dtype=float)
        T[:3, 3] = [0.1, 0.2, 1.0]
    return Frame(rgb=np.zeros((H, W, 3), np.uint8), depth=depth.astype(np.float32), K=K,
                 T_base_cam=T, frame_id="f1")


def test_back_projection_lands_in_base_frame():
    """A wall 2 m in front of the camera comes back as the plane x = 2.1 in the base frame."""
    depth = np.full((40, 60), 2.0)
    cloud = RegisteredCloud.from_frame(_frame(depth))
    assert len(cloud) == 40 * 60
    assert np.allclose(cloud.points[:, 0], 2.1)
    # the principal-point pixel maps to the camera position shifted along the optical axis
    i = np.flatnonzero((cloud.pixels[:, 0] == 30) & (cloud.pixels[:, 1] == 20))[0]
    assert np.allclose(cloud.points[i], [2.1, 0.2, 1.0])
    # pixel right of centre -> base -y; pixel below centre -> base -z
    j = np.flatnonzero((cloud.pixels[:, 0] == 40) & (cloud.pixels[:, 1] == 30))[0]
    assert np.allclose(cloud.points[j], [2.1, 0.2 - 0.2, 1.0 - 0.2])


def test_invalid_depth_is_dropped_and_pixels_kept():
    """NaN, zero and infinite depths are dropped; each kept point keeps its own pixel."""
    depth = np.full((10, 12), 1.5)
    depth[2, 3] = np.nan
    depth[4, 5] = 0.0
    depth[6, 7] = np.inf
    cloud = RegisteredCloud.from_frame(_frame(depth))
    assert len(cloud) == 120 - 3
    kept = {tuple(p) for p in cloud.pixels.tolist()}
    assert (3, 2) not in kept and (5, 4) not in kept and (7, 6) not in kept
    uv, in_front = project_points(_frame(depth), cloud.points)
    assert in_front.all()
    assert np.allclose(uv, cloud.pixels, atol=1e-6)


def test_empty_cloud_raises_perception_error():
    """A frame without any valid depth raises PerceptionError naming the problem."""
    with pytest.raises(PerceptionError, match="empty point cloud"):
        RegisteredCloud.from_frame(_frame(np.full((5, 5), np.nan)))


def test_nearest_finds_the_closest_point():
    """nearest() returns the index of the cloud point closest to the query."""
    depth = np.random.default_rng(0).uniform(1.0, 2.0, (30, 30))
    cloud = RegisteredCloud.from_frame(_frame(depth))
    q = cloud.points[123] + np.array([0.0005, 0.0, 0.0])
    assert cloud.nearest(q) == int(np.argmin(np.linalg.norm(cloud.points - q, axis=1)))
    assert len(cloud.o3d.points) == len(cloud)
