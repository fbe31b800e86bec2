"""ROS messages as rosbridge sends them (JSON dicts) ⇄ numpy: images, intrinsics, transforms.

rosbridge encodes ``uint8[]`` fields (image data) as base64 strings. Both ROS 2 field names
(``k``, ``sec``/``nanosec``) and ROS 1 ones (``K``, ``secs``/``nsecs``) are read.
"""
from __future__ import annotations

import base64
import math

import numpy as np

__all__ = ["image_to_rgb", "image_to_depth", "camera_matrix", "stamp_seconds", "stamp",
           "quaternion_matrix", "transform_matrix", "yaw_of", "quaternion_from_yaw",
           "pose_stamped", "twist_stamped", "MessageError"]


class MessageError(ValueError):
    """A message could not be read as what it should be (the reason names the field)."""


def _data_bytes(msg: dict) -> bytes:
    data = msg.get("data")
    if isinstance(data, str):
        return base64.b64decode(data)
    if isinstance(data, (list, bytes, bytearray)):
        return bytes(data)
    raise MessageError(f"image 'data' must be base64 text or a list of bytes, got "
                       f"{type(data).__name__}")


def _rows(msg: dict, channels: int, itemsize: int) -> np.ndarray:
    """The image's bytes as (height, width * channels * itemsize), row padding removed."""
    h, w = int(msg["height"]), int(msg["width"])
    step = int(msg.get("step") or w * channels * itemsize)
    raw = np.frombuffer(_data_bytes(msg), dtype=np.uint8)
    if raw.size < h * step:
        raise MessageError(f"image {w}x{h} needs {h * step} bytes of data, got {raw.size}")
    return raw[:h * step].reshape(h, step)[:, :w * channels * itemsize]


_COLOUR = {"rgb8": (3, (0, 1, 2)), "bgr8": (3, (2, 1, 0)), "rgba8": (4, (0, 1, 2)),
           "bgra8": (4, (2, 1, 0)), "mono8": (1, (0, 0, 0))}


def image_to_rgb(msg: dict) -> np.ndarray:
    """A ``sensor_msgs/Image`` in rgb8, bgr8, rgba8, bgra8 or mono8 as (H, W, 3) uint8 RGB."""
    encoding = str(msg.get("encoding", "")).lower()
    if encoding not in _COLOUR:
        raise MessageError(f"colour image encoding '{encoding}' is not supported "
                           f"(use one of {', '.join(_COLOUR)})")
    channels, order = _COLOUR[encoding]
    h, w = int(msg["height"]), int(msg["width"])
    pixels = _rows(msg, channels, 1).reshape(h, w, channels)
    return np.ascontiguousarray(pixels[:, :, list(order)])


def image_to_depth(msg: dict) -> np.ndarray:
    """A depth ``sensor_msgs/Image`` (32FC1 metres or 16UC1 millimetres) as (H, W) float32
    metres, NaN where the sensor saw nothing (0, NaN or inf)."""
    encoding = str(msg.get("encoding", "")).upper()
    h, w = int(msg["height"]), int(msg["width"])
    big = bool(msg.get("is_bigendian", 0))
    if encoding == "32FC1":
        depth = _rows(msg, 1, 4).copy().view(">f4" if big else "<f4").reshape(h, w)
        depth = depth.astype(np.float32)
    elif encoding in ("16UC1", "MONO16"):
        mm = _rows(msg, 1, 2).copy().view(">u2" if big else "<u2").reshape(h, w)
        depth = mm.astype(np.float32) / 1000.0
    else:
        raise MessageError(f"depth image encoding '{encoding}' is not supported "
                           f"(use 32FC1 in metres or 16UC1 in millimetres)")
    depth[~np.isfinite(depth) | (depth <= 0)] = np.nan
    return depth


def camera_matrix(info: dict) -> np.ndarray:
    """The 3×3 intrinsics of a ``sensor_msgs/CameraInfo``."""
    k = info.get("k", info.get("K"))
    if k is None or len(k) != 9:
        raise MessageError("CameraInfo has no 9-value 'k' (intrinsics)")
    K = np.asarray(k, dtype=float).reshape(3, 3)
    if K[0, 0] <= 0 or K[1, 1] <= 0:
        raise MessageError("CameraInfo intrinsics are zero: the camera is not calibrated")
    return K


def stamp_seconds(header: dict) -> float:
    """A header's stamp in seconds (ROS 2 ``sec``/``nanosec`` or ROS 1 ``secs``/``nsecs``)."""
    s = header.get("stamp") or {}
    return float(s.get("sec", s.get("secs", 0))) + 1e-9 * float(s.get("nanosec",
                                                                       s.get("nsecs", 0)))


def stamp(seconds: float) -> dict:
    """A ROS 2 ``builtin_interfaces/Time``."""
    sec = int(math.floor(seconds))
    return {"sec": sec, "nanosec": int(round((seconds - sec) * 1e9)) % 1_000_000_000}


def quaternion_matrix(q: dict) -> np.ndarray:
    """3×3 rotation of a ``geometry_msgs/Quaternion`` (x, y, z, w; normalised here)."""
    x, y, z, w = (float(q[k]) for k in ("x", "y", "z", "w"))
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if n == 0:
        raise MessageError("quaternion of zero length")
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def transform_matrix(transform: dict) -> np.ndarray:
    """4×4 matrix of a ``geometry_msgs/Transform`` (translation + rotation)."""
    T = np.eye(4)
    T[:3, :3] = quaternion_matrix(transform["rotation"])
    t = transform["translation"]
    T[:3, 3] = [float(t["x"]), float(t["y"]), float(t["z"])]
    return T


def yaw_of(R: np.ndarray) -> float:
    """Heading (rotation about z) of a rotation matrix."""
    return math.atan2(R[1, 0], R[0, 0])


def quaternion_from_yaw(theta: float) -> dict:
    return {"x": 0.0, "y": 0.0, "z": math.sin(theta / 2), "w": math.cos(theta / 2)}


def pose_stamped(x: float, y: float, theta: float, frame: str, seconds: float) -> dict:
    """A ``geometry_msgs/PoseStamped`` of a planar pose."""
    return {"header": {"frame_id": frame, "stamp": stamp(seconds)},
            "pose": {"position": {"x": float(x), "y": float(y), "z": 0.0},
                     "orientation": quaternion_from_yaw(float(theta))}}


def twist_stamped(linear, frame: str, seconds: float) -> dict:
    """A ``geometry_msgs/TwistStamped`` with a linear velocity and no rotation."""
    vx, vy, vz = (float(v) for v in linear)
    return {"header": {"frame_id": frame, "stamp": stamp(seconds)},
            "twist": {"linear": {"x": vx, "y": vy, "z": vz},
                      "angular": {"x": 0.0, "y": 0.0, "z": 0.0}}}
