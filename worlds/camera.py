"""The robot's head camera: a pan/tilt RGB-D sensor rendered with TinyRenderer.

The pan axis stands at ``pivot`` in the base frame; the optical centre sits ``lens_offset`` in
front of the tilt axis, so the optical axis always passes through the pivot's look direction and
``look_at`` aims it exactly. Images come back as a :class:`perception.Frame` in the base frame:
``K`` and ``T_base_cam`` (optical convention: x right, y down, z forward) are the ones the image
was rendered with, depth is metric z with a little Gaussian noise, and NaN where the sensor gets
no return (background, and the links listed as ``no_depth`` — polished metal handles).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable

import numpy as np
import pybullet as p

from perception.frame import Frame
from worlds.scene import Lighting

__all__ = ["CameraSpec", "HeadCamera", "intrinsics", "pan_tilt_towards"]


@dataclass(frozen=True)
class CameraSpec:
    """Mounting, optics and noise of the head camera (metres, degrees)."""

    pivot: tuple[float, float, float] = (-0.05, 0.0, 1.18)   # pan/tilt axes, base frame
    lens_offset: float = 0.06            # optical centre in front of the tilt axis
    hfov_degrees: float = 50.0           # horizontal field of view
    near: float = 0.1
    far: float = 8.0
    depth_noise: float = 0.001           # σ of the depth noise, metres
    pan_limit: float = math.radians(170)
    tilt_limits: tuple[float, float] = (math.radians(-40), math.radians(75))  # + looks down
    slew_rate: float = math.radians(120)  # rad/s of each axis


def intrinsics(width: int, height: int, hfov_degrees: float) -> np.ndarray:
    """Pinhole K for square pixels; pixel (u, v) = (column, row) indices, centres at integers."""
    fx = (width / 2.0) / math.tan(math.radians(hfov_degrees) / 2.0)
    return np.array([[fx, 0.0, (width - 1) / 2.0], [0.0, fx, (height - 1) / 2.0],
                     [0.0, 0.0, 1.0]])


def pan_tilt_towards(spec: CameraSpec, point_base: np.ndarray) -> tuple[float, float]:
    """Pan and tilt (radians; tilt > 0 looks down) that aim the optical axis at a point."""
    d = np.asarray(point_base, float) - np.asarray(spec.pivot)
    pan = math.atan2(d[1], d[0])
    tilt = math.atan2(-d[2], math.hypot(d[0], d[1]))
    return pan, tilt


class HeadCamera:
    """Renders the head camera's view for a given base pose and head angles."""

    def __init__(self, client: int, spec: CameraSpec, image_size: tuple[int, int],
                 rng: np.random.Generator, no_depth: Iterable[tuple[int, int]] = ()):
        width, height = (int(v) for v in image_size)
        if width < 16 or height < 16:
            raise ValueError(f"image_size must be at least 16×16 pixels, got {image_size}")
        self.client, self.spec, self.rng = client, spec, rng
        self.width, self.height = width, height
        self.K = intrinsics(width, height, spec.hfov_degrees)
        self.vfov_degrees = math.degrees(2 * math.atan((height / 2) / self.K[0, 0]))
        self.projection = p.computeProjectionMatrixFOV(self.vfov_degrees, width / height,
                                                       spec.near, spec.far)
        self._no_depth_ids = np.array(sorted({body + ((link + 1) << 24)
                                              for body, link in no_depth}), dtype=np.int64)
        self.pan, self.tilt = 0.0, math.radians(20)

    # --- geometry ---------------------------------------------------------------------------
    def clamp(self, pan: float, tilt: float) -> tuple[float, float]:
        s = self.spec
        return (float(np.clip(pan, -s.pan_limit, s.pan_limit)),
                float(np.clip(tilt, *s.tilt_limits)))

    def T_base_cam(self, pan: float | None = None, tilt: float | None = None) -> np.ndarray:
        """4×4 base ← optical camera frame for the given (default: current) head angles."""
        pan = self.pan if pan is None else pan
        tilt = self.tilt if tilt is None else tilt
        cp, sp, ct, st = math.cos(pan), math.sin(pan), math.cos(tilt), math.sin(tilt)
        z = np.array([ct * cp, ct * sp, -st])       # optical axis
        x = np.array([sp, -cp, 0.0])                # image right
        y = np.cross(z, x)                          # image down
        T = np.eye(4)
        T[:3, 0], T[:3, 1], T[:3, 2] = x, y, z
        T[:3, 3] = np.asarray(self.spec.pivot) + self.spec.lens_offset * z
        return T

    # --- rendering --------------------------------------------------------------------------
    def render(self, T_map_base: np.ndarray, lighting: Lighting, stamp: float,
               frame_id: str = "") -> Frame:
        """One capture from a base at true pose ``T_map_base`` with the current head angles."""
        T_base_cam = self.T_base_cam()
        T_map_cam = T_map_base @ T_base_cam
        eye = T_map_cam[:3, 3]
        view = p.computeViewMatrix(eye.tolist(), (eye + T_map_cam[:3, 2]).tolist(),
                                   (-T_map_cam[:3, 1]).tolist())
        _, _, rgba, zbuf, seg = p.getCameraImage(
            self.width, self.height, view, self.projection, renderer=p.ER_TINY_RENDERER,
            shadow=0, flags=p.ER_SEGMENTATION_MASK_OBJECT_AND_LINKINDEX,
            physicsClientId=self.client, **lighting.render_kwargs())
        rgb = np.asarray(rgba, np.uint8).reshape(self.height, self.width, 4)[:, :, :3].copy()
        depth = self._metric_depth(np.asarray(zbuf, np.float64).reshape(self.height,
                                                                           self.width))
        seg = np.asarray(seg, np.int64).reshape(self.height, self.width)
        missing = (seg < 0) | ~np.isfinite(depth) | (depth >= self.spec.far * 0.999)
        if self._no_depth_ids.size:
            missing |= np.isin(seg, self._no_depth_ids)
        noisy = depth + self.rng.normal(0.0, self.spec.depth_noise, depth.shape)
        noisy[missing] = np.nan
        return Frame(rgb=rgb, depth=noisy.astype(np.float32), K=self.K.copy(), T_base_cam=T_base_cam,
                     stamp=float(stamp), frame_id=frame_id)

    def _metric_depth(self, zbuf: np.ndarray) -> np.ndarray:
        n, f = self.spec.near, self.spec.far
        return f * n / (f - (f - n) * zbuf)
