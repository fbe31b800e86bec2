"""Tests of perception.device_region: which points of a capture belong to the device."""
from __future__ import annotations

import numpy as np
import pytest

from executive.looking import map_to_base

import worlds
from perception.cloud import RegisteredCloud
from perception.device_region import find_device
from perception.frame import Frame
from skills.robot import Pose2D
from worlds.bench import finish

# --- a synthetic wall: camera at 1.2 m looking along the base's x axis, wall at x = 0.8 --------

W, H, F = 320, 240, 300.0
WALL_X = 0.8
R_BASE_CAM = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


def _synthetic(plate=None, hole=None, noise=0.0, seed=0):
    """A frame of a flat wall; ``plate`` = (y, z, width, height, standoff) stands off it,
    ``hole`` = (y, z, width, height) has no depth (a metal handle)."""
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R_BASE_CAM, [0.0, 0.0, 1.2]
    K = np.array([[F, 0.0, W / 2], [0.0, F, H / 2], [0.0, 0.0, 1.0]])
    vv, uu = np.mgrid[0:H, 0:W].astype(float)
    depth = np.full((H, W), WALL_X)
    y, z = -(uu - W / 2) * WALL_X / F, 1.2 - (vv - H / 2) * WALL_X / F   # the wall point seen
    if plate is not None:
        py, pz, pw, ph, standoff = plate
        on = (np.abs(y - py) <= pw / 2) & (np.abs(z - pz) <= ph / 2)
        depth[on] = WALL_X - standoff
    if noise:
        depth = depth + np.random.default_rng(seed).normal(0.0, noise, depth.shape)
    if hole is not None:
        hy, hz, hw, hh = hole
        depth[(np.abs(y - hy) <= hw / 2) & (np.abs(z - hz) <= hh / 2)] = np.nan
    rgb = np.full((H, W, 3), 128, np.uint8)
    frame = Frame(rgb, depth.astype(np.float32), K, T, frame_id="synthetic")
    return frame, RegisteredCloud.from_frame(frame)


def test_a_flat_wall_has_no_device():
    """On a wall with nothing standing off it, nothing is found: the centre is the hint and
    `near` covers every point within radius."""
    frame, cloud = _synthetic(noise=0.0005, seed=1)
    hint = np.array([WALL_X, 0.02, 1.18])
    region = find_device(frame, cloud, hint, radius=0.15, seed=0)
    assert not region.found
    assert np.array_equal(region.centre, hint) and len(region.points) == 0
    within = np.linalg.norm(cloud.points - hint, axis=1) < 0.15
    assert np.array_equal(region.near, within) and within.sum() > 1000
    assert abs(abs(region.normal[0]) - 1.0) < 1e-3


def test_a_hint_without_enough_points_finds_nothing():
    """A hint far from every point of the cloud gives found False and an empty `near`."""
    frame, cloud = _synthetic(plate=(0.0, 1.2, 0.07, 0.11, 0.01))
    region = find_device(frame, cloud, np.array([3.0, 2.0, 0.0]), seed=0)
    assert not region.found and not region.near.any()


def test_a_plate_standing_off_the_wall_is_found_wherever_the_hint_points():
    """A switch plate 1 cm off the wall is found for hints up to 3 cm off it; its centre is the
    plate's centre, the plane is the wall with its normal towards the camera."""
    plate_y, plate_z = 0.03, 1.17
    frame, cloud = _synthetic(plate=(plate_y, plate_z, 0.07, 0.11, 0.01), noise=0.0003)
    truth = np.array([WALL_X - 0.01, plate_y, plate_z])
    centres = []
    for dy, dz in ((0.0, 0.0), (0.03, 0.0), (-0.02, 0.02), (0.0, -0.03)):
        region = find_device(frame, cloud, truth + [0.0, dy, dz], seed=5)
        assert region.found
        assert np.linalg.norm(region.centre - truth) < 0.005
        assert region.normal @ np.array([-1.0, 0.0, 0.0]) > 0.999      # towards the camera
        assert abs(region.normal @ truth + region.offset - 0.01) < 0.002
        centres.append(region.centre)
    assert np.ptp(np.array(centres), axis=0).max() < 0.001
    # `near`: the plate and a margin around it, not the wall farther away
    near = cloud.points[region.near]
    assert np.all(np.abs(near[:, 1] - plate_y) <= 0.035 + 0.015 + 0.003)
    assert np.all(np.abs(near[:, 2] - plate_z) <= 0.055 + 0.015 + 0.003)
    on_plate = (np.abs(cloud.points[:, 1] - plate_y) < 0.03) & \
        (np.abs(cloud.points[:, 2] - plate_z) < 0.05)
    assert region.near[on_plate].all()


def test_a_handle_without_depth_is_found_on_the_surface():
    """A metal handle the sensor does not see (no depth) is the device: its pixels, projected
    onto the wall, give the region and its centre."""
    handle_y, handle_z = -0.02, 1.15
    frame, cloud = _synthetic(hole=(handle_y, handle_z, 0.12, 0.02), noise=0.0003)
    region = find_device(frame, cloud, np.array([WALL_X, 0.0, 1.17]), seed=2)
    assert region.found
    assert np.linalg.norm(region.centre - [WALL_X, handle_y, handle_z]) < 0.005
    assert np.all(np.abs(region.points[:, 0] - WALL_X) < 0.003)
    extent = np.ptp(region.points, axis=0)
    assert abs(extent[1] - 0.12) < 0.01 and abs(extent[2] - 0.02) < 0.01


# --- simulated captures ------------------------------------------------------------------


@pytest.fixture(scope="module")
def world():
    w = worlds.SimWorld("aware_home", seed=0, image_size=(320, 240))
    yield w
    w.close()


def _in_base(pose: Pose2D, point_map) -> np.ndarray:
    return map_to_base(point_map, pose)


def _capture(world, device):
    stop = world.home.tour_stop(device)
    world.place_robot(stop.parking_pose)
    spec = world.home.devices[device]
    finish(world.robot.look_at(_in_base(stop.parking_pose, spec.position)))
    frame = world.robot.capture()
    return frame, RegisteredCloud.from_frame(frame), stop, spec


def _device_centre(frame, stop, spec):
    """Where the device's region should be centred (base frame): a switch's plate centre; for a
    drawer its handle (which gives no depth) as the camera sees it on the drawer's front."""
    centre = _in_base(stop.parking_pose, spec.position)
    standoff = getattr(spec.mechanics, "handle_standoff", None)
    if standoff is None:
        return centre
    handle = _in_base(stop.parking_pose,
                      (spec.T_map_device @ np.array([standoff, 0.0, spec.mechanics.handle_height,
                                                        1.0]))[:3])
    normal = (np.linalg.inv(stop.parking_pose.matrix()) @ spec.T_map_device)[:3, 0]
    camera = frame.T_base_cam[:3, 3]
    ray = handle - camera
    return camera + ray * ((centre - camera) @ normal) / (ray @ normal)


@pytest.mark.parametrize("device", ["orange_switch", "rocker_switch", "white_ikea_drawer"])
def test_the_device_is_found_near_its_true_centre_from_a_rough_hint(world, device):
    """From the tour's hint (a few cm off) and hints 2–3 cm further off, the region is found
    and its centre lies within 2 cm of the device (a drawer: of its handle as seen on the front),
    the same for every hint."""
    frame, cloud, stop, spec = _capture(world, device)
    truth = _device_centre(frame, stop, spec)
    hint = _in_base(stop.parking_pose, stop.hint)
    centres = []
    for offset in ((0.0, 0.0, 0.0), (0.0, 0.02, -0.01), (0.0, -0.03, 0.02)):
        region = find_device(frame, cloud, hint + offset, seed=4)
        assert region.found, offset
        centres.append(region.centre)
        assert region.near.sum() >= len(region.points) * 0.5
    centres = np.array(centres)
    assert np.linalg.norm(centres - truth, axis=1).max() < 0.02
    assert np.ptp(centres, axis=0).max() < 0.002
    # the device's own points lie on or next to the device
    assert np.linalg.norm(region.points - truth, axis=1).max() < 0.1


def test_the_same_seed_gives_the_same_region_up_to_a_tenth_of_a_millimetre(world):
    """Repeated calls with one seed agree on found, the centre (< 0.1 mm) and `near`."""
    frame, cloud, stop, _ = _capture(world, "orange_switch")
    hint = _in_base(stop.parking_pose, stop.hint)
    first = find_device(frame, cloud, hint, seed=9)
    for _ in range(5):
        again = find_device(frame, cloud, hint, seed=9)
        assert again.found == first.found is True
        assert np.linalg.norm(again.centre - first.centre) < 1e-4
        assert (again.near != first.near).sum() <= 0.01 * first.near.sum()


def test_the_same_seed_gives_exactly_the_same_region():
    """find_device with the same frame, hint and seed returns bit-identical regions."""
    with worlds.SimWorld("aware_home", seed=0, image_size=(160, 120)) as small:
        frame, cloud, stop, _ = _capture(small, "rocker_switch")
    hint = _in_base(stop.parking_pose, stop.hint)
    first = find_device(frame, cloud, hint, seed=3)
    for _ in range(40):
        again = find_device(frame, cloud, hint, seed=3)
        assert again.offset == first.offset
        assert np.array_equal(again.centre, first.centre)
        assert np.array_equal(again.near, first.near)
