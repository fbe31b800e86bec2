"""Tests of perception.landmark: finding the tour's view of a device again after the base moved."""
from __future__ import annotations

import numpy as np
import pytest

from executive.looking import map_to_base

import worlds
from learning import DeviceStore
from perception.errors import PerceptionError
from perception.landmark import MIN_SCORE, Landmark, locate
from skills.robot import Pose2D
from worlds.bench import finish

# (sideways metres, rotation radians) the base really moved while its belief did not
MOVES = [(0.03, 0.0), (-0.04, np.radians(1.5)), (0.0, np.radians(-2.0)), (0.02, np.radians(1.0))]


@pytest.fixture(scope="module")
def world():
    w = worlds.SimWorld("aware_home", seed=0, image_size=(160, 120))
    yield w
    w.close()


def _in_base(pose: Pose2D, point_map) -> np.ndarray:
    return map_to_base(point_map, pose)


def _moved(pose: Pose2D, sideways: float, turn: float) -> Pose2D:
    c, s = np.cos(pose.theta), np.sin(pose.theta)
    return Pose2D(pose.x - s * sideways, pose.y + c * sideways, pose.theta + turn)


def _tour_view(world, device):
    """From the device's parking pose: the capture, the device's reference (base frame), the
    pose."""
    pose = world.home.tour_stop(device).parking_pose
    world.place_robot(pose)
    reference = _in_base(pose, world.home.devices[device].position)
    finish(world.robot.look_at(reference))
    return world.robot.capture(), reference, pose


def _view_after_move(world, device, pose, believed, sideways, turn):
    """The robot really stands moved from ``pose`` but looks where it believes the device is;
    the capture and the true reference in the new base frame."""
    moved = _moved(pose, sideways, turn)
    world.place_robot(moved)
    finish(world.robot.look_at(believed))
    return world.robot.capture(), _in_base(moved, world.home.devices[device].position)


@pytest.mark.parametrize("device", ["orange_switch", "rocker_switch", "white_ikea_drawer"])
def test_locate_finds_the_device_after_the_base_moved(world, device):
    """After the base moved a few cm or turned a degree or two, locate with the stale
    prediction puts the reference within 1 cm of the truth, far closer than the prediction."""
    frame, believed, pose = _tour_view(world, device)
    landmark = Landmark.from_frame(frame, believed)
    for sideways, turn in MOVES:
        after, truth = _view_after_move(world, device, pose, believed, sideways, turn)
        located = locate(after, landmark, believed)
        error = np.linalg.norm(located.point - truth)
        stale = np.linalg.norm(believed - truth)
        assert located.found and located.score >= MIN_SCORE, (sideways, turn)
        assert error < 0.01 and error < stale / 3, (sideways, turn, error, stale)
        assert np.allclose(located.shift, located.point - believed)


def test_the_landmark_survives_the_room_light_going_off(world):
    """Cut with the room light on, the landmark is found to within 1 cm with the light off."""
    device = "orange_switch"
    world.set_device_state(device, on=True)
    try:
        frame, believed, pose = _tour_view(world, device)
        landmark = Landmark.from_frame(frame, believed)
        world.set_device_state(device, on=False)
        after, truth = _view_after_move(world, device, pose, believed, 0.03, 0.02)
        assert after.rgb.mean() < frame.rgb.mean() - 20            # really darker
        located = locate(after, landmark, believed)
        assert located.found and np.linalg.norm(located.point - truth) < 0.01
        refined = locate(after, landmark, believed, refine_m=0.06)
        assert refined.found and np.linalg.norm(refined.point - truth) < 0.01
        assert np.allclose(refined.shift, refined.point - believed)
    finally:
        world.set_device_state(device, on=True)


def test_the_landmark_is_cut_around_the_reference(world):
    """Template: an odd square of grey and no-depth levels with the reference at its centre;
    points: the 3D points around the reference, in the capture's base frame."""
    frame, believed, _ = _tour_view(world, "rocker_switch")
    landmark = Landmark.from_frame(frame, believed, half_m=0.12, inner_m=0.04)
    size = landmark.template.shape[0]
    assert landmark.template.shape == (size, size, 2) and size % 2 == 1
    assert landmark.template.dtype == np.uint8
    assert set(np.unique(landmark.template[..., 1]).tolist()) <= {0, 128}
    assert np.all(np.abs(landmark.pixel - size // 2) <= 0.5)
    r = landmark.points.shape[0]
    assert landmark.points.shape == (r, r, 3) and r < size
    # the template spans ±12 cm and the inner points ±4 cm at the device's depth
    assert abs(size * landmark.depth / landmark.focal - 0.24) < 0.03
    assert abs(r * landmark.depth / landmark.focal - 0.08) < 0.02
    points = landmark.points.reshape(-1, 3)
    points = points[np.all(np.isfinite(points), axis=1)]
    assert len(points) > 0.8 * r * r
    assert np.linalg.norm(np.median(points, axis=0) - believed) < 0.02
    assert np.array_equal(landmark.reference, believed) and landmark.reference is not believed


def test_round_trip_through_arrays_and_the_store_locates_the_same(world, tmp_path):
    """to_arrays gives plain numeric arrays; from_arrays (also via the store) locates exactly
    where the original landmark does."""
    device = "orange_switch"
    frame, believed, pose = _tour_view(world, device)
    landmark = Landmark.from_frame(frame, believed)
    arrays = landmark.to_arrays()
    assert all(isinstance(a, np.ndarray) and a.dtype != object for a in arrays.values())
    with DeviceStore.open(tmp_path / "s.db") as store:
        store.set_skill_arrays(device, "light_switch.up", "landmark", arrays)
        stored = store.skill_arrays(device, "light_switch.up", "landmark")
    after, truth = _view_after_move(world, device, pose, believed, -0.03, np.radians(1.0))
    original = locate(after, landmark, believed)
    for copy in (Landmark.from_arrays(arrays), Landmark.from_arrays(stored)):
        again = locate(after, copy, believed)
        assert again.found == original.found is True
        assert np.array_equal(again.point, original.point) and again.score == original.score
    assert np.linalg.norm(original.point - truth) < 0.01


def test_no_trustworthy_match_returns_the_prediction(world):
    """A prediction far from the device, a score threshold no match reaches, or a prediction
    behind the camera: found is False and the point is the prediction itself."""
    device = "rocker_switch"
    frame, believed, pose = _tour_view(world, device)
    landmark = Landmark.from_frame(frame, believed)
    after, _ = _view_after_move(world, device, pose, believed, 0.03, 0.0)
    far = believed + np.array([0.0, 0.4, 0.0])                 # 40 cm along the wall
    for prediction, kwargs in ((far, {}), (believed, {"min_score": 1.01})):
        located = locate(after, landmark, prediction, **kwargs)
        assert not located.found
        assert np.array_equal(located.point, prediction) and not np.any(located.shift)
    camera = after.T_base_cam[:3, 3]
    behind = camera - 0.5 * after.T_base_cam[:3, 2]
    missed = locate(after, landmark, behind)
    assert not missed.found and missed.score == -1.0 and np.array_equal(missed.point, behind)


def _pixel_point(frame, u, v, z=None):
    """The base-frame point seen at pixel (u, v), at depth z (default: the measured depth)."""
    if z is None:
        z = float(frame.depth[v, u]) if np.isfinite(frame.depth[v, u]) else 1.0
    K = frame.K
    cam = np.array([(u - K[0, 2]) * z / K[0, 0], (v - K[1, 2]) * z / K[1, 1], z])
    return frame.T_base_cam[:3, :3] @ cam + frame.T_base_cam[:3, 3]


def test_a_reference_at_the_frame_edge_or_behind_the_camera_is_refused(world):
    """Cutting a landmark at the image border, or behind the camera, raises a PerceptionError
    that says so."""
    frame, _, _ = _tour_view(world, "orange_switch")
    for u, v in ((1, frame.height // 2), (frame.width - 2, 10), (frame.width // 2, 0)):
        with pytest.raises(PerceptionError, match=r"the reference is at the edge of frame .*: "
                                                  r"no landmark can be cut there"):
            Landmark.from_frame(frame, _pixel_point(frame, u, v))
    behind = frame.T_base_cam[:3, 3] - 0.5 * frame.T_base_cam[:3, 2]
    with pytest.raises(PerceptionError, match="is behind the camera of frame"):
        Landmark.from_frame(frame, behind)
    # a few pixels further in, a (small) landmark can be cut
    inside = Landmark.from_frame(frame, _pixel_point(frame, 4, frame.height // 2))
    assert inside.template.shape[0] == 9
