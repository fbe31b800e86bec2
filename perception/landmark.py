"""Where the device really is in this capture: find the tour's view of it again.

The base's pose belief is off by a few centimetres and degrees after every drive (about 3 cm at
the device with the simulated base, and real bases are worse), while a toggle lever's success
band is 2 cm tall. A :class:`Landmark` remembers what the device looked like around its
reference point in one capture (the home tour's): a grey-level template and the 3D points behind
it. :func:`locate` finds that template again in a new capture (normalised cross-correlation,
which ignores the room light being on or off) and measures the 3D displacement between the two
clouds around the match, so the reference comes back where it really is in the new base frame —
to about 2 mm, instead of the 3 cm the pose belief gives.
"""
from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from perception.errors import PerceptionError
from perception.frame import Frame

__all__ = ["Landmark", "Located", "locate", "frame_points"]

MIN_SCORE = 0.5                 # below this correlation the match is not trusted
MISSING_WEIGHT = 128            # grey level of a pixel without depth in the second channel


@dataclass(frozen=True, eq=False)
class Landmark:
    """A device's appearance around its reference point, from one capture.

    ``template`` is the grey image and the no-depth mask (uint8, two channels) of a square of
    ``2·half_m`` metres around the reference, ``points`` the base-frame 3D points of its inner square (``inner`` pixels either
    side of the reference pixel, NaN where the sensor saw nothing), ``reference`` the point in
    that capture's base frame, ``pixel`` the reference's sub-pixel position in the template.
    """

    template: np.ndarray         # (2h+1, 2h+1, 2) uint8: grey, no depth
    points: np.ndarray           # (2r+1, 2r+1, 3) float32, base frame of the capture
    reference: np.ndarray        # (3,) base frame of the capture
    pixel: np.ndarray            # (2,) (u, v) of the reference in the template
    focal: float                 # focal length (px) of the capture, to rescale other cameras
    depth: float                 # median depth (m) of the inner square, to rescale other views

    @classmethod
    def from_frame(cls, frame: Frame, reference: np.ndarray, *, half_m: float = 0.12,
                   inner_m: float = 0.04) -> "Landmark":
        """Cut the landmark around ``reference`` (base frame) out of ``frame``."""
        reference = np.asarray(reference, np.float64).reshape(3)
        (u, v), z = _project(frame, reference)
        if not np.isfinite(z) or z <= 0:
            raise PerceptionError(f"the reference {np.round(reference, 3).tolist()} is behind "
                                  f"the camera of frame {frame.frame_id or '?'}")
        f = float(frame.K[0, 0])
        ui, vi = int(round(u)), int(round(v))
        h = min(int(round(half_m * f / z)), ui, vi, frame.width - 1 - ui, frame.height - 1 - vi)
        r = min(int(round(inner_m * f / z)), h)
        if r < 2:
            raise PerceptionError(f"the reference is at the edge of frame {frame.frame_id or '?'}"
                                  f" ({u:.0f}, {v:.0f}): no landmark can be cut there")
        image = _appearance(frame)
        template = image[vi - h:vi + h + 1, ui - h:ui + h + 1].copy()
        points = frame_points(frame, (ui - r, vi - r, 2 * r + 1, 2 * r + 1)).astype(np.float32)
        depth = _median_depth(frame, u, v, r)
        return cls(template, points, reference.copy(), np.array([u - ui + h, v - vi + h]), f,
                   depth if np.isfinite(depth) else float(z))

    def central(self, half_m: float) -> "Landmark":
        """The same landmark with its template cut down to ±``half_m`` around the reference."""
        h = self.template.shape[0] // 2
        k = min(h, max(self.points.shape[0] // 2, int(round(half_m * self.focal / self.depth))))
        return Landmark(self.template[h - k:h + k + 1, h - k:h + k + 1], self.points,
                        self.reference, self.pixel - (h - k), self.focal, self.depth)

    def to_arrays(self) -> dict[str, np.ndarray]:
        """Plain arrays for the store (no pickle)."""
        return {"template": self.template, "points": self.points, "reference": self.reference,
                "pixel": self.pixel, "focal": np.array([self.focal]),
                "depth": np.array([self.depth])}

    @classmethod
    def from_arrays(cls, d: dict[str, np.ndarray]) -> "Landmark":
        return cls(np.asarray(d["template"], np.uint8), np.asarray(d["points"], np.float32),
                   np.asarray(d["reference"], np.float64), np.asarray(d["pixel"], np.float64),
                   float(np.asarray(d["focal"]).reshape(-1)[0]),
                   float(np.asarray(d["depth"]).reshape(-1)[0]))


@dataclass(frozen=True)
class Located:
    """Where the landmark's reference is in a new capture (base frame), and how sure."""

    point: np.ndarray            # (3,) base frame of the new capture
    score: float                 # normalised correlation of the match, in [-1, 1]
    shift: np.ndarray            # (3,) point − predicted reference (how wrong the belief was)
    found: bool                  # False: no trustworthy match; point is the prediction


def frame_points(frame: Frame, box: tuple[int, int, int, int]) -> np.ndarray:
    """Base-frame 3D points (h, w, 3) of the pixels in ``box`` = (u0, v0, w, h); NaN where
    the depth is missing or the box leaves the image."""
    u0, v0, w, h = box
    out = np.full((h, w, 3), np.nan)
    U0, V0 = max(u0, 0), max(v0, 0)
    U1, V1 = min(u0 + w, frame.width), min(v0 + h, frame.height)
    if U1 <= U0 or V1 <= V0:
        return out
    vv, uu = np.mgrid[V0:V1, U0:U1]
    z = np.asarray(frame.depth, np.float64)[V0:V1, U0:U1]
    z = np.where(np.isfinite(z) & (z > 0), z, np.nan)
    K, T = np.asarray(frame.K, float), np.asarray(frame.T_base_cam, float)
    cam = np.stack([(uu - K[0, 2]) * z / K[0, 0], (vv - K[1, 2]) * z / K[1, 1], z], axis=-1)
    out[V0 - v0:V1 - v0, U0 - u0:U1 - u0] = cam @ T[:3, :3].T + T[:3, 3]
    return out


def locate(frame: Frame, landmark: Landmark, predicted: np.ndarray, *,
           search_m: float = 0.12, min_score: float = MIN_SCORE,
           scales: tuple[float, ...] = (0.95, 1.0, 1.05), refine_m: float = 0.0) -> Located:
    """Coarse to fine: :func:`locate_once` with the whole template, then (``refine_m`` > 0)
    again with its central ±``refine_m`` part, searched only a few centimetres around the
    first answer, which is less disturbed by the perspective of a very different view."""
    coarse = locate_once(frame, landmark, predicted, search_m=search_m, min_score=min_score,
                         scales=scales)
    if not coarse.found or refine_m <= 0:
        return coarse
    fine = locate_once(frame, landmark.central(refine_m), coarse.point, search_m=0.03,
                       min_score=min_score, scales=scales)
    if not fine.found:
        return coarse
    return Located(fine.point, fine.score, fine.point - predicted, True)


def locate_once(frame: Frame, landmark: Landmark, predicted: np.ndarray, *,
                search_m: float = 0.12, min_score: float = MIN_SCORE,
                scales: tuple[float, ...] = (0.95, 1.0, 1.05)) -> Located:
    """Find ``landmark`` in ``frame`` near ``predicted`` (its reference where the pose belief
    puts it, base frame); ``search_m`` is how far off the belief may be.

    The template is scaled to the new view (focal lengths, and the measured depth around the
    prediction against the landmark's), tried at ``scales`` around that, and matched over the
    search window (``cv2.TM_CCOEFF_NORMED`` on grey levels and the no-depth mask); the reference
    then moves by the median 3D displacement between the landmark's points and the new
    capture's points at the matched pixels. With no trustworthy match (correlation below
    ``min_score``, too few points seen in both) the prediction is returned with ``found`` False.
    """
    predicted = np.asarray(predicted, np.float64).reshape(3)
    (u, v), z = _project(frame, predicted)
    miss = Located(predicted.copy(), -1.0, np.zeros(3), False)
    if not np.isfinite(z) or z <= 0:
        return miss
    focal = float(frame.K[0, 0])
    near = _median_depth(frame, u, v, max(2, landmark.points.shape[0] // 2))
    base = focal / landmark.focal * (landmark.depth / near if np.isfinite(near) else 1.0)
    image = _appearance(frame)
    m = int(round(search_m * focal / z))
    best = None
    for factor in scales:
        scale = base * factor
        template = _scaled(landmark.template, scale)
        h = template.shape[0] // 2
        # where the template's corner would be if the belief were right
        x0 = int(round(u - landmark.pixel[0] * scale)) - m
        y0 = int(round(v - landmark.pixel[1] * scale)) - m
        window = _crop(image, x0, y0, 2 * (h + m) + 1)
        if window is None:
            continue
        result = cv2.matchTemplate(window, template, cv2.TM_CCOEFF_NORMED)
        _, score, _, (bx, by) = cv2.minMaxLoc(result)
        if best is None or score > best[0]:
            best = (score, result, bx, by, x0, y0, scale)
    if best is None:
        return miss
    score, result, bx, by, x0, y0, scale = best
    if not score >= min_score:
        return Located(predicted.copy(), float(score), np.zeros(3), False)
    sx, sy = _subpixel(result, bx, by)
    # the landmark's inner points, and the new capture's points at the matched pixels
    r = landmark.points.shape[0] // 2
    centre = landmark.template.shape[0] // 2 * scale      # the inner grid's centre, template px
    here = _points_at(frame, x0 + sx + centre, y0 + sy + centre, r, scale)
    delta = (here - landmark.points).reshape(-1, 3)
    delta = delta[np.all(np.isfinite(delta), axis=1)]
    if len(delta) < 10:
        return Located(predicted.copy(), float(score), np.zeros(3), False)
    point = landmark.reference + np.median(delta, axis=0)
    if np.linalg.norm(point - predicted) > max(search_m, 0.05) * 1.5:
        # a match this far from the belief is another part of the scene, not the device
        return Located(predicted.copy(), float(score), np.zeros(3), False)
    return Located(point, float(score), point - predicted, True)


def _scaled(template: np.ndarray, scale: float) -> np.ndarray:
    if abs(scale - 1.0) <= 1e-3:
        return template
    size = max(3, int(round(template.shape[0] * scale)) | 1)
    out = cv2.resize(template, (size, size), interpolation=cv2.INTER_AREA)
    return out if out.ndim == 3 else out[:, :, None]


def _median_depth(frame: Frame, u: float, v: float, r: int) -> float:
    ui, vi = int(round(u)), int(round(v))
    depth = np.asarray(frame.depth, np.float64)[max(vi - r, 0):vi + r + 1,
                                                max(ui - r, 0):ui + r + 1]
    depth = depth[np.isfinite(depth) & (depth > 0)]
    return float(np.median(depth)) if depth.size else float("nan")


def _points_at(frame: Frame, u: float, v: float, r: int, scale: float) -> np.ndarray:
    """The new capture's 3D points on the landmark's inner grid, centred at (u, v)."""
    if abs(scale - 1.0) <= 1e-6:
        ui, vi = int(round(u)), int(round(v))
        return frame_points(frame, (ui - r, vi - r, 2 * r + 1, 2 * r + 1))
    # another image size: sample the nearest pixel of each scaled grid cell
    offsets = np.arange(-r, r + 1) * scale
    full = frame_points(frame, (0, 0, frame.width, frame.height))
    cols = np.clip(np.rint(u + offsets).astype(int), -1, frame.width)
    rows = np.clip(np.rint(v + offsets).astype(int), -1, frame.height)
    out = np.full((len(rows), len(cols), 3), np.nan)
    ok_r, ok_c = (rows >= 0) & (rows < frame.height), (cols >= 0) & (cols < frame.width)
    out[np.ix_(ok_r, ok_c)] = full[np.ix_(rows[ok_r], cols[ok_c])]
    return out


def _project(frame: Frame, point: np.ndarray) -> tuple[np.ndarray, float]:
    T = np.asarray(frame.T_base_cam, float)
    cam = (point - T[:3, 3]) @ T[:3, :3]
    if cam[2] <= 0:
        return np.array([np.nan, np.nan]), float(cam[2])
    K = np.asarray(frame.K, float)
    return np.array([K[0, 0] * cam[0] / cam[2] + K[0, 2], K[1, 1] * cam[1] / cam[2] + K[1, 2]]), \
        float(cam[2])


def _appearance(frame: Frame) -> np.ndarray:
    """What is matched: grey levels, and where the depth sensor saw nothing (a metal handle on
    a white front is invisible in grey but a clear hole in depth), as two uint8 channels."""
    grey = cv2.cvtColor(np.asarray(frame.rgb, np.uint8), cv2.COLOR_RGB2GRAY)
    depth = np.asarray(frame.depth)
    missing = (~(np.isfinite(depth) & (depth > 0))).astype(np.uint8) * MISSING_WEIGHT
    return np.dstack([grey, missing])


def _crop(image: np.ndarray, x0: int, y0: int, size: int) -> np.ndarray | None:
    """A ``size``² crop starting at (x0, y0); parts outside the image repeat its border.
    None when the crop does not overlap the image at all."""
    H, W = image.shape[:2]
    if x0 >= W or y0 >= H or x0 + size <= 0 or y0 + size <= 0:
        return None
    pad = max(0, -x0, -y0, x0 + size - W, y0 + size - H)
    if pad:
        image = cv2.copyMakeBorder(image, pad, pad, pad, pad, cv2.BORDER_REPLICATE)
        x0, y0 = x0 + pad, y0 + pad
    return image[y0:y0 + size, x0:x0 + size]


def _subpixel(result: np.ndarray, x: int, y: int) -> tuple[float, float]:
    """The correlation peak refined by a parabola through its neighbours."""
    def offset(a: float, b: float, c: float) -> float:
        d = a - 2 * b + c
        return 0.0 if abs(d) < 1e-12 else float(np.clip(0.5 * (a - c) / d, -0.5, 0.5))
    dx = offset(result[y, x - 1], result[y, x], result[y, x + 1]) \
        if 0 < x < result.shape[1] - 1 else 0.0
    dy = offset(result[y - 1, x], result[y, x], result[y + 1, x]) \
        if 0 < y < result.shape[0] - 1 else 0.0
    return x + dx, y + dy
