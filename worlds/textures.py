"""Procedural textures made in code: wood grain, paint, brushed metal, brass, ornate plates, ...

Every function returns an ``(rows, cols, 3)`` uint8 **RGB** image and takes an explicit
``numpy.random.Generator``, so the same seed gives the same pixels. Colours are RGB triples in
[0, 1]. ``size`` is an int (square) or ``(rows, cols)``. Write them to disk with
:func:`worlds.meshes.write_texture`, which converts to OpenCV's BGR order.
"""
from __future__ import annotations

from typing import Sequence

import cv2
import numpy as np

__all__ = ["smooth_noise", "paint", "plastic", "wood", "brushed_metal", "brass", "ornate_plate",
           "tiles", "fabric", "to_uint8"]


def _shape(size) -> tuple[int, int]:
    if isinstance(size, (int, np.integer)):
        return int(size), int(size)
    rows, cols = size
    return int(rows), int(cols)


def to_uint8(rgb_float: np.ndarray) -> np.ndarray:
    """Clip a float RGB image in [0, 1] and convert it to uint8."""
    return np.clip(np.rint(rgb_float * 255.0), 0, 255).astype(np.uint8)


def smooth_noise(rng: np.random.Generator, size, cells: float) -> np.ndarray:
    """Value noise in [-1, 1] with about ``cells`` blobs across the longer side."""
    rows, cols = _shape(size)
    longer = max(rows, cols)
    gr = max(2, int(np.ceil(cells * rows / longer)) + 1)
    gc = max(2, int(np.ceil(cells * cols / longer)) + 1)
    grid = rng.uniform(-1.0, 1.0, (gr, gc)).astype(np.float32)
    return cv2.resize(grid, (cols, rows), interpolation=cv2.INTER_CUBIC).clip(-1.0, 1.0)


def _tint(base_rgb: Sequence[float], shade: np.ndarray) -> np.ndarray:
    """Multiply a base colour by a per-pixel shade factor (rows, cols) → float RGB."""
    return shade[..., None] * np.asarray(base_rgb, np.float32)[None, None, :]


def paint(rng: np.random.Generator, size, base_rgb: Sequence[float], *,
          roughness: float = 0.03) -> np.ndarray:
    """A painted wall: the base colour with faint blotches and a fine roller speckle."""
    rows, cols = _shape(size)
    shade = 1.0 + roughness * (0.8 * smooth_noise(rng, size, 6) + 0.12 * rng.normal(0, 1, (rows, cols)))
    return to_uint8(_tint(base_rgb, shade))


def plastic(rng: np.random.Generator, size, base_rgb: Sequence[float]) -> np.ndarray:
    """Moulded plastic: nearly uniform, a very faint texture."""
    return paint(rng, size, base_rgb, roughness=0.012)


def wood(rng: np.random.Generator, size, base_rgb: Sequence[float], *, rings: float = 18.0,
         along_cols: bool = True, planks: int = 0) -> np.ndarray:
    """Wood grain: wavy growth rings running along the columns (or rows), optional plank seams."""
    rows, cols = _shape(size)
    across = np.linspace(0.0, 1.0, rows if along_cols else cols, dtype=np.float32)
    if along_cols:
        u = np.repeat(across[:, None], cols, axis=1)
    else:
        u = np.repeat(across[None, :], rows, axis=0)
    warp = 0.06 * smooth_noise(rng, size, 3) + 0.015 * smooth_noise(rng, size, 12)
    phase = (u + warp) * rings * 2 * np.pi
    grain = 0.5 + 0.5 * np.sin(phase + 1.5 * np.sin(phase * 0.37))
    streaks = smooth_noise(rng, (rows, max(cols // 16, 2)) if along_cols else
                           (max(rows // 16, 2), cols), 40)
    streaks = cv2.resize(streaks, (cols, rows), interpolation=cv2.INTER_LINEAR)
    shade = 0.82 + 0.2 * grain ** 3 + 0.06 * streaks
    if planks > 0:
        idx = (u * planks) % 1.0
        seam = (idx < 0.012) | (idx > 0.988)
        shade = np.where(seam, shade * 0.55, shade)
        plank_id = np.floor(u * planks).astype(int)
        plank_shade = rng.uniform(0.9, 1.08, planks + 1).astype(np.float32)
        shade = shade * plank_shade[np.clip(plank_id, 0, planks)]
    return to_uint8(_tint(base_rgb, shade))


def brushed_metal(rng: np.random.Generator, size,
                  base_rgb: Sequence[float] = (0.78, 0.79, 0.81)) -> np.ndarray:
    """Brushed metal: fine streaks along the columns and a soft sheen."""
    rows, cols = _shape(size)
    streaks = rng.normal(0.0, 1.0, (rows, cols)).astype(np.float32)
    streaks = cv2.blur(streaks, (max(cols // 6, 3), 1))
    streaks /= max(float(streaks.std()), 1e-6)
    sheen = np.linspace(-1.0, 1.0, rows, dtype=np.float32)[:, None]
    shade = 1.0 + 0.05 * streaks + 0.08 * np.cos(sheen * 2.2)
    return to_uint8(_tint(base_rgb, shade))


def brass(rng: np.random.Generator, size) -> np.ndarray:
    """Polished brass with a few darker tarnish spots."""
    img = brushed_metal(rng, size, (0.80, 0.62, 0.25)).astype(np.float32) / 255.0
    tarnish = np.clip(smooth_noise(rng, size, 5) - 0.55, 0, None)[..., None] * 0.6
    return to_uint8(img * (1.0 - tarnish))


def ornate_plate(rng: np.random.Generator, size, base_rgb: Sequence[float] = (0.86, 0.80, 0.62),
                 accent_rgb: Sequence[float] = (0.55, 0.42, 0.18)) -> np.ndarray:
    """A decorative switch plate: double border, corner rosettes and scrollwork in the field."""
    rows, cols = _shape(size)
    y, x = np.mgrid[0:rows, 0:cols].astype(np.float32)
    u, v = x / cols, y / rows
    edge = np.minimum(np.minimum(u, 1 - u) * cols, np.minimum(v, 1 - v) * rows) / min(rows, cols)
    mask = ((edge > 0.035) & (edge < 0.06)) | ((edge > 0.10) & (edge < 0.115))
    scroll = np.sin(u * 6 * np.pi + 2.0 * np.sin(v * 4 * np.pi)) * np.cos(v * 9 * np.pi)
    mask |= (edge > 0.14) & (np.abs(scroll) < 0.12)
    for cu, cv in ((0.16, 0.12), (0.84, 0.12), (0.16, 0.88), (0.84, 0.88)):
        r = np.hypot((u - cu) * cols, (v - cv) * rows) / min(rows, cols)
        mask |= (r > 0.035) & (r < 0.06)
        mask |= r < 0.018
    base = _tint(base_rgb, 1.0 + 0.03 * smooth_noise(rng, size, 8))
    accent = np.asarray(accent_rgb, np.float32)
    img = np.where(mask[..., None], accent[None, None, :], base)
    return to_uint8(img)


def tiles(rng: np.random.Generator, size, base_rgb: Sequence[float],
          grout_rgb: Sequence[float] = (0.55, 0.55, 0.52), count: int = 8) -> np.ndarray:
    """Square floor tiles, each a slightly different shade, with grout lines."""
    rows, cols = _shape(size)
    y, x = np.mgrid[0:rows, 0:cols]
    tile = min(rows, cols) / count
    ty, tx = (y // tile).astype(int), (x // tile).astype(int)
    shades = rng.uniform(0.93, 1.05, (ty.max() + 1, tx.max() + 1)).astype(np.float32)
    shade = shades[ty, tx] * (1.0 + 0.02 * smooth_noise(rng, size, 20))
    img = _tint(base_rgb, shade)
    grout = ((y % tile) < 2) | ((x % tile) < 2)
    img[grout] = np.asarray(grout_rgb, np.float32)
    return to_uint8(img)


def fabric(rng: np.random.Generator, size, base_rgb: Sequence[float]) -> np.ndarray:
    """Woven upholstery: a fine cross-hatch weave with soft wear."""
    rows, cols = _shape(size)
    y, x = np.mgrid[0:rows, 0:cols].astype(np.float32)
    weave = 0.5 + 0.25 * (np.sin(x * 1.3) + np.sin(y * 1.3))
    shade = 0.88 + 0.12 * weave + 0.05 * smooth_noise(rng, size, 5)
    return to_uint8(_tint(base_rgb, shade))
