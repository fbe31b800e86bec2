"""One registered RGB-D capture."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Frame"]


@dataclass(frozen=True, eq=False)
class Frame:
    """One registered capture, expressed in the robot base frame.

    ``depth`` is metric depth along the camera's optical axis (z in the camera frame), NaN where
    the sensor saw nothing. The camera frame follows the usual optical convention: x right,
    y down, z forward. ``T_base_cam`` maps camera-frame points into the base frame.
    """

    rgb: np.ndarray          # (H, W, 3) uint8
    depth: np.ndarray        # (H, W) float32 metres, NaN where no return
    K: np.ndarray            # (3, 3) pinhole intrinsics
    T_base_cam: np.ndarray   # (4, 4) camera pose in the base frame
    stamp: float = 0.0       # seconds of robot time
    frame_id: str = ""       # unique id of this capture (stored with every example)

    @property
    def height(self) -> int:
        return int(self.rgb.shape[0])

    @property
    def width(self) -> int:
        return int(self.rgb.shape[1])
