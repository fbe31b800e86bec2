"""Message conversions and the TF buffer, without a network."""
import base64

import numpy as np
import pytest

from homeskills_rosbridge.messages import (MessageError, camera_matrix, image_to_depth,
                                           image_to_rgb, quaternion_from_yaw,
                                           quaternion_matrix, stamp, stamp_seconds, yaw_of)
from homeskills_rosbridge.tf import TFBuffer, TFLookupError


def _image(array: np.ndarray, encoding: str, pad: int = 0) -> dict:
    h, w = array.shape[:2]
    rows = array.reshape(h, -1).view(np.uint8)
    padded = np.concatenate([rows, np.zeros((h, pad), np.uint8)], axis=1)
    return {"height": h, "width": w, "encoding": encoding, "is_bigendian": 0,
            "step": padded.shape[1], "data": base64.b64encode(padded.tobytes()).decode()}


def test_bgr_rows_with_padding_decode_to_rgb():
    """A bgr8 image whose rows carry padding bytes comes back as the same RGB pixels."""
    rgb = np.random.default_rng(0).integers(0, 256, (5, 7, 3), dtype=np.uint8)
    out = image_to_rgb(_image(np.ascontiguousarray(rgb[:, :, ::-1]), "bgr8", pad=3))
    assert out.shape == (5, 7, 3) and np.array_equal(out, rgb)


def test_depth_in_millimetres_becomes_metres_with_nan_holes():
    """16UC1 millimetres → float metres; a 0 reading (no return) becomes NaN."""
    mm = np.array([[1000, 0], [2500, 65535]], dtype="<u2")
    depth = image_to_depth(_image(mm, "16UC1"))
    assert depth.dtype == np.float32 and np.isnan(depth[0, 1])
    assert depth[0, 0] == pytest.approx(1.0) and depth[1, 0] == pytest.approx(2.5)


def test_unsupported_encodings_and_short_data_are_named():
    """An encoding the adapter cannot read, or too few bytes, raise a MessageError that says so."""
    with pytest.raises(MessageError, match="'yuv422' is not supported"):
        image_to_rgb({"height": 1, "width": 1, "encoding": "yuv422", "data": ""})
    short = _image(np.zeros((2, 2, 3), np.uint8), "rgb8")
    short["height"] = 3
    with pytest.raises(MessageError, match="needs 18 bytes"):
        image_to_rgb(short)
    with pytest.raises(MessageError, match="not calibrated"):
        camera_matrix({"k": [0.0] * 9})


def test_stamps_and_yaw_round_trip():
    """Stamps keep nanoseconds; a yaw quaternion gives the yaw back."""
    assert stamp_seconds({"stamp": stamp(12.25)}) == pytest.approx(12.25)
    assert stamp_seconds({"stamp": {"secs": 3, "nsecs": 500000000}}) == pytest.approx(3.5)
    assert yaw_of(quaternion_matrix(quaternion_from_yaw(2.0))) == pytest.approx(2.0)


def _tf(parent, child, xyz, yaw=0.0):
    return {"header": {"frame_id": parent, "stamp": stamp(0.0)}, "child_frame_id": child,
            "transform": {"translation": dict(zip("xyz", xyz)),
                          "rotation": quaternion_from_yaw(yaw)}}


def test_tf_chains_transforms_and_reports_age():
    """map→base→tool composes; a static edge never ages; disconnected frames are an error."""
    now = [100.0]
    tf = TFBuffer(clock=lambda: now[0])
    tf.on_message({"transforms": [_tf("map", "base_link", (1.0, 2.0, 0.0), np.pi / 2)]})
    tf.on_message({"transforms": [_tf("base_link", "tool_link", (0.5, 0.0, 1.0))]}, static=True)
    now[0] = 100.3
    T, age = tf.lookup("map", "tool_link")
    assert np.allclose(T[:3, 3], [1.0, 2.5, 1.0]) and age == pytest.approx(0.3)
    T_inv, _ = tf.lookup("tool_link", "map")
    assert np.allclose(T_inv @ T, np.eye(4))
    assert tf.lookup("base_link", "tool_link")[1] == 0.0
    with pytest.raises(TFLookupError, match="no TF path"):
        tf.lookup("camera", "map")
