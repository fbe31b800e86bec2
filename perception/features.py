"""Multi-scale image-patch features of candidate pixels (the paper's 11,532-value vectors)."""
from __future__ import annotations

from typing import Sequence

import cv2
import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

__all__ = ["PatchFeatures", "PADDING_MODES"]

PADDING_MODES = ("replicate", "constant")


class PatchFeatures:
    """Square patches of several sizes around each pixel, each scaled to ``out``×``out``.

    For every size ``s`` the whole image is resized once by ``out / s`` (``cv2.INTER_AREA``) and
    an ``out``×``out`` window is cropped around each scaled pixel. That equals resizing the
    ``s``×``s`` patch itself, except that the window position is rounded to the scaled pixel grid
    (at most half a scaled pixel, 0.5·s/out source pixels, off). Values are RGB in [0, 1] as
    float32; the vector is, per size in order, the patch in channel-major order (RGB channel, row,
    column); :meth:`patches` undoes the layout. Window parts outside the image are padded:
    ``"replicate"`` (default) repeats the scaled image's border pixels, ``"constant"`` fills with
    ``pad_value`` (0.5, mid grey).
    """

    def __init__(self, sizes: Sequence[int] = (41, 81, 161, 321), out: int = 31,
                 padding: str = "replicate", pad_value: float = 0.5):
        sizes = tuple(int(s) for s in sizes)
        if not sizes or any(s < 1 for s in sizes):
            raise ValueError(f"The 'sizes' parameter of PatchFeatures must be positive; got "
                             f"{sizes} instead.")
        if int(out) < 1 or int(out) % 2 == 0:
            raise ValueError(f"The 'out' parameter of PatchFeatures must be an odd positive "
                             f"integer; got {out} instead.")
        if padding not in PADDING_MODES:
            raise ValueError(f"The 'padding' parameter of PatchFeatures must be one of "
                             f"{PADDING_MODES}; got {padding!r} instead.")
        self.sizes = sizes
        self.out = int(out)
        self.padding = padding
        self.pad_value = float(pad_value)

    @property
    def dim(self) -> int:
        """Length of one feature vector: len(sizes) · out² · 3."""
        return len(self.sizes) * self.out * self.out * 3

    def to_dict(self) -> dict:
        """JSON-ready settings; :meth:`from_dict` rebuilds an equal extractor."""
        return {"sizes": list(self.sizes), "out": self.out, "padding": self.padding,
                "pad_value": self.pad_value}

    @classmethod
    def from_dict(cls, d: dict) -> "PatchFeatures":
        return cls(sizes=tuple(d["sizes"]), out=d["out"], padding=d.get("padding", "replicate"),
                   pad_value=d.get("pad_value", 0.5))

    def __eq__(self, other) -> bool:
        return isinstance(other, PatchFeatures) and self.to_dict() == other.to_dict()

    def __repr__(self) -> str:
        return (f"PatchFeatures(sizes={self.sizes}, out={self.out}, padding={self.padding!r}, "
                f"pad_value={self.pad_value})")

    def compute(self, rgb: np.ndarray, pixels: np.ndarray, out: np.ndarray | None = None
                ) -> np.ndarray:
        """Feature vectors (M, dim) float32 for ``pixels`` (M, 2) given as (u = column, v = row).

        ``out``, a C-contiguous (M, dim) float32 array, receives the result when given (saves
        allocating ~46 MB per 1,000 candidates when called repeatedly).
        """
        rgb = np.asarray(rgb)
        if rgb.ndim != 3 or rgb.shape[2] != 3:
            raise ValueError(f"rgb must be an (H, W, 3) image; got shape {rgb.shape}")
        if rgb.dtype != np.uint8:
            rgb = np.clip(rgb, 0, 255).astype(np.uint8)
        pixels = np.asarray(pixels, dtype=np.float64).reshape(-1, 2)
        H, W = rgb.shape[:2]
        half = self.out // 2
        if out is None:
            out = np.empty((len(pixels), self.dim), dtype=np.float32)
        elif out.shape != (len(pixels), self.dim) or out.dtype != np.float32 \
                or not out.flags.c_contiguous:
            raise ValueError(f"out must be a C-contiguous float32 array of shape "
                             f"{(len(pixels), self.dim)}; got {out.dtype} {out.shape}")
        per_size = out.reshape(len(pixels), len(self.sizes), 3, self.out, self.out)
        to_unit = np.float32(1.0 / 255.0)
        for k, size in enumerate(self.sizes):
            scale = self.out / size
            w, h = max(1, round(W * scale)), max(1, round(H * scale))
            small = cv2.resize(rgb, (w, h), interpolation=cv2.INTER_AREA) if (w, h) != (W, H) \
                else rgb
            padded = self._pad(small)
            # centre of source pixel u maps to (u + 0.5) * w / W - 0.5 in the scaled image
            cu = np.rint((pixels[:, 0] + 0.5) * (w / W) - 0.5).astype(np.int64)
            cv = np.rint((pixels[:, 1] + 0.5) * (h / H) - 0.5).astype(np.int64)
            # a window centred further out than this is pure padding either way
            left = np.clip(cu, -half - 1, w + half) - half + self.out
            top = np.clip(cv, -half - 1, h + half) - half + self.out
            windows = sliding_window_view(padded, (self.out, self.out), axis=(0, 1))
            np.multiply(windows[top, left], to_unit, out=per_size[:, k],  # (M, 3, out, out)
                        casting="unsafe")
        return out

    def patches(self, features: np.ndarray) -> np.ndarray:
        """View feature vectors (M, dim) as images (M, len(sizes), out, out, 3) (display, tests)."""
        f = np.asarray(features).reshape(-1, len(self.sizes), 3, self.out, self.out)
        return np.moveaxis(f, 2, -1)

    def _pad(self, img: np.ndarray) -> np.ndarray:
        pad = self.out       # enough for any window whose centre is clamped as in compute()
        if self.padding == "replicate":
            return cv2.copyMakeBorder(img, pad, pad, pad, pad, cv2.BORDER_REPLICATE)
        grey = int(round(self.pad_value * 255))
        return cv2.copyMakeBorder(img, pad, pad, pad, pad, cv2.BORDER_CONSTANT,
                                  value=(grey, grey, grey))
