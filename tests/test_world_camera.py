"""Head camera: images, intrinsics and depth agree with the scene's known geometry."""
from __future__ import annotations

import numpy as np
import pytest

import worlds
from perception.cloud import RegisteredCloud
from worlds.bench import finish


def _to_base(world, point_map):
    return (np.linalg.inv(world.true_pose().matrix()) @ np.append(point_map, 1.0))[:3]


def _project(frame, point_base):
    cam = np.linalg.inv(frame.T_base_cam) @ np.append(point_base, 1.0)
    uvw = frame.K @ cam[:3]
    return uvw[:2] / uvw[2]


@pytest.fixture(scope="module")
def world():
    w = worlds.SimWorld("aware_home", seed=0, image_size=(160, 120))
    yield w
    w.close()


def _view(world, device, image_size=None):
    stop = world.home.tour_stop(device)
    world.place_robot(stop.parking_pose)
    spec = world.home.devices[device]
    finish(world.robot.look_at(_to_base(world, spec.position)))
    return spec, world.robot.capture()


def test_frame_shape_and_intrinsics(world):
    """Frames have the configured size, a 45–60° horizontal FOV and a head at 1.1–1.3 m."""
    _, frame = _view(world, "orange_switch")
    assert frame.rgb.shape == (120, 160, 3) and frame.depth.shape == (120, 160)
    hfov = np.degrees(2 * np.arctan(80 / frame.K[0, 0]))
    assert 45 <= hfov <= 60
    assert 1.1 <= frame.T_base_cam[2, 3] <= 1.3


def test_projected_plate_matches_the_rendered_plate(world):
    """The orange plate's corners, projected with K and T_base_cam, bound its orange pixels."""
    spec, frame = _view(world, "orange_switch")
    w, h = spec.size
    corners = [spec.T_map_device @ np.array([0.0, sy * w / 2, sz * h / 2, 1.0])
               for sy in (-1, 1) for sz in (-1, 1)]
    uv = np.array([_project(frame, _to_base(world, c[:3])) for c in corners])
    rgb = frame.rgb.astype(int)
    orange = (rgb[..., 0] - rgb[..., 2] > 60) & (rgb[..., 0] > 120)
    rows, cols = np.nonzero(orange)
    assert rows.size > 20
    assert abs(cols.min() - uv[:, 0].min()) <= 1.5 and abs(cols.max() - uv[:, 0].max()) <= 1.5
    assert abs(rows.min() - uv[:, 1].min()) <= 1.5 and abs(rows.max() - uv[:, 1].max()) <= 1.5


def test_wall_cloud_lies_on_the_known_plane(world):
    """The cloud of the living room's west wall lies within 3 mm of the plane x = 0.06."""
    spec, frame = _view(world, "rocker_switch")
    cloud = RegisteredCloud.from_frame(frame)
    T = world.true_pose().matrix()
    pts = cloud.points @ T[:3, :3].T + T[:3, 3]
    off_plate = (np.abs(pts[:, 1] - spec.position[1]) > 0.08) | \
                (np.abs(pts[:, 2] - spec.position[2]) > 0.1)
    wall = pts[off_plate & (pts[:, 0] < 0.2)]
    assert len(wall) > 0.8 * off_plate.sum()
    dist = np.abs(wall[:, 0] - 0.06)
    assert np.quantile(dist, 0.99) < 0.003
    import open3d as o3d
    o3d.utility.random.seed(0)          # RANSAC: the same draws every run
    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(wall))
    (a, b, c, d), inliers = pcd.segment_plane(0.003, 3, 200)
    normal = np.array([a, b, c]) / np.linalg.norm([a, b, c])
    assert abs(abs(normal[0]) - 1.0) < 1e-3
    assert abs(-d / a - 0.06) < 0.003
    assert len(inliers) > 0.95 * len(wall)


def test_metal_handle_returns_no_depth(world):
    """Depth is NaN on a drawer's metal handle and valid on the front around it."""
    spec, frame = _view(world, "white_ikea_drawer")
    standoff = spec.mechanics.handle_standoff
    handle = (spec.T_map_device @ np.array([standoff, 0.0, 0.0, 1.0]))[:3]
    u, v = np.rint(_project(frame, _to_base(world, handle))).astype(int)
    assert np.isnan(frame.depth[v, u])
    below = (spec.T_map_device @ np.array([0.0, 0.0, -0.05, 1.0]))[:3]
    u, v = np.rint(_project(frame, _to_base(world, below))).astype(int)
    assert np.isfinite(frame.depth[v, u])


def test_room_light_changes_image_brightness(world):
    """Toggling a switch's room light changes the image brightness by well over 0.03."""
    means = {}
    for on in (True, False):
        world.set_device_state("ornate_switch", on=on)
        assert world.ground_truth("ornate_switch")["light_on"] is on
        _, frame = _view(world, "ornate_switch")
        means[on] = frame.rgb.mean() / 255.0
    print(f"\nbrightness on {means[True]:.3f} off {means[False]:.3f}")
    assert means[True] - means[False] > 0.08


def test_daylight_drifts_slowly_and_less_than_a_room_light(world):
    """Daylight changes little within a second, more over minutes, always less than a lamp."""
    from worlds.scene import LightingModel
    model = LightingModel(world.home, np.random.default_rng(1))
    args = ((5.2, 0.7), (5.2, 0.07, 1.1), {})
    t0 = model.at(0.0, *args)
    t1 = model.at(1.0, *args)
    steps = [model.at(60.0 * k, *args) for k in range(2, 12)]
    lamp = world.home.rooms[0].light.ambient
    assert abs(t1.ambient - t0.ambient) < 0.004
    changes = [abs(s.ambient - t0.ambient) for s in steps]
    assert max(changes) > 0.002
    assert max(changes) < lamp / 2
    dirs = [np.degrees(np.arccos(np.clip(np.dot(s.direction, t0.direction), -1, 1)))
            for s in steps]
    assert 0.2 < max(dirs) < 20


def test_parked_tool_is_out_of_the_view_of_every_device(world):
    """After driving (tool parked), the tool is nowhere in the camera view of any device."""
    import pybullet as p
    for stop in world.home.tour:
        spec, frame = _view(world, stop.device)
        tool = world.arm.tool
        pos, quat = p.getBasePositionAndOrientation(tool, physicsClientId=world.client)
        p.resetBasePositionAndOrientation(tool, [0, 0, -5], quat, physicsClientId=world.client)
        without = world.robot.capture()
        p.resetBasePositionAndOrientation(tool, pos, quat, physicsClientId=world.client)
        assert np.array_equal(frame.rgb, without.rgb), stop.device
