"""Where the robot's own tool is in a capture (perception.toolsight): synthetic captures of a
wall, with the tool drawn where it really is, and the boxes where the arm says it is."""
from __future__ import annotations

import numpy as np
import pytest

from perception.frame import Frame
from perception.toolsight import distance_to_tool, draw_tool, locate_tool

W, H = 160, 120
K = np.array([[140.0, 0, (W - 1) / 2], [0, 140.0, (H - 1) / 2], [0, 0, 1]])
# the camera at the origin of the base frame, looking along base +x (optical z), y down = −z
T_BASE_CAM = np.array([[0, 0, 1, 0], [-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, 0, 1]], float)


def _box(centre, half=(0.02, 0.015, 0.03)):
    T = np.eye(4)
    T[:3, 3] = centre
    return T, np.asarray(half, float)


def _frames(boxes_true):
    wall = np.full((H, W), 0.9, np.float32)
    rgb = np.zeros((H, W, 3), np.uint8)
    before = Frame(rgb, wall, K, T_BASE_CAM, frame_id="before")
    depth = wall.copy()
    flat, points = draw_tool(boxes_true, before)
    cam = (points - T_BASE_CAM[:3, 3]) @ T_BASE_CAM[:3, :3]
    depth.ravel()[flat] = np.minimum(depth.ravel()[flat], cam[:, 2])
    return before, Frame(rgb, depth, K, T_BASE_CAM, frame_id="after")


def test_draw_tool_sees_a_box_where_it_is():
    """A 4 cm deep box 0.5 m ahead covers the pixels around the image centre; the points drawn
    lie on its face towards the camera."""
    boxes = [_box([0.5, 0.0, 0.0])]
    before, _ = _frames(boxes)
    flat, points = draw_tool(boxes, before)
    rows, cols = np.divmod(flat, W)
    assert abs(cols.mean() - (W - 1) / 2) < 1 and abs(rows.mean() - (H - 1) / 2) < 1
    assert np.allclose(points[:, 0], 0.48, atol=1e-6)
    assert np.all(distance_to_tool(points, boxes) < 1e-6)


@pytest.mark.parametrize("drift", [[0.0, 0.0, -0.02], [0.01, 0.015, 0.0], [0.0, 0.0, 0.0]])
def test_the_offset_found_is_where_the_tool_is_minus_where_the_arm_says(drift):
    """Palm and two fingers drawn ``drift`` from where the arm says they are: the offset found
    is the drift to within 2 mm."""
    said = [_box([0.45, 0.0, 0.0]), _box([0.5, 0.0, 0.02], (0.03, 0.01, 0.004)),
            _box([0.5, 0.0, -0.02], (0.03, 0.01, 0.004))]
    true = [(T.copy(), h) for T, h in said]
    for T, _ in true:
        T[:3, 3] += drift
    before, after = _frames(true)
    sighting = locate_tool(before, after, said)
    assert sighting.found, sighting.reason
    assert np.linalg.norm(sighting.offset - drift) < 0.002, sighting.offset
    assert sighting.overlap > 0.8


def test_a_tool_the_camera_did_not_see_gives_no_offset_and_says_why():
    """Nothing changed between the captures: no offset, and the reason counts the pixels."""
    boxes = [_box([0.5, 0.0, 0.0])]
    before, _ = _frames(boxes)
    sighting = locate_tool(before, before, boxes)
    assert not sighting.found and sighting.offset is None
    assert "pixel" in sighting.reason


def test_a_tool_behind_the_camera_is_not_drawn():
    boxes = [_box([-0.5, 0.0, 0.0])]
    before, _ = _frames([_box([0.5, 0.0, 0.0])])
    assert len(draw_tool(boxes, before)[0]) == 0
    assert not locate_tool(before, before, boxes).found
