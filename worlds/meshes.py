"""Textured meshes for TinyRenderer: OBJ boxes with per-face UVs and an MTL texture, cached on disk.

A texture on a primitive pybullet box maps a whole face to one texel, so textured geometry is an
OBJ file with explicit UVs whose faces wind counter-clockwise seen from outside (TinyRenderer
draws clockwise faces black). The OBJ names an MTL material whose ``map_Kd`` is the texture PNG;
pybullet loads it with the mesh, so :func:`textured_box` returns a ready visual shape id.

Files are named by a hash of their content and written atomically, so parallel processes can
share the cache (``$HOMESKILLS_CACHE`` or the user cache directory).
"""
from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path
from typing import Sequence

import cv2
import numpy as np
import pybullet as p

__all__ = ["cache_dir", "write_texture", "box_obj", "textured_box", "static_box"]

# Faces of a unit box: outward normal, then the four corners counter-clockwise seen from outside,
# starting at the corner that gets UV (0, 0) (bottom-left of the image as seen from outside).
_FACES = {
    "+x": ((1, 0, 0), ((1, -1, -1), (1, 1, -1), (1, 1, 1), (1, -1, 1))),
    "-x": ((-1, 0, 0), ((-1, 1, -1), (-1, -1, -1), (-1, -1, 1), (-1, 1, 1))),
    "+y": ((0, 1, 0), ((1, 1, -1), (-1, 1, -1), (-1, 1, 1), (1, 1, 1))),
    "-y": ((0, -1, 0), ((-1, -1, -1), (1, -1, -1), (1, -1, 1), (-1, -1, 1))),
    "+z": ((0, 0, 1), ((-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1))),
    "-z": ((0, 0, -1), ((-1, 1, -1), (1, 1, -1), (1, -1, -1), (-1, -1, -1))),
}


def cache_dir() -> Path:
    """Where meshes and textures are written (created on first use)."""
    root = os.environ.get("HOMESKILLS_CACHE")
    if root:
        path = Path(root) / "meshes"
    else:
        try:
            import platformdirs
            path = Path(platformdirs.user_cache_dir("homeskills")) / "meshes"
        except ImportError:  # pragma: no cover - platformdirs is a dependency
            path = Path(tempfile.gettempdir()) / "homeskills-cache" / "meshes"
    path.mkdir(parents=True, exist_ok=True)
    return path


def _write_atomic(path: Path, data: bytes) -> None:
    if path.exists():
        return
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=path.suffix)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _digest(*parts: bytes) -> str:
    h = hashlib.sha1()
    for part in parts:
        h.update(part)
    return h.hexdigest()[:16]


def write_texture(texture_rgb: np.ndarray, name: str = "tex") -> Path:
    """Write an (H, W, 3) uint8 RGB image as a PNG in the cache and return its path."""
    rgb = np.ascontiguousarray(texture_rgb, dtype=np.uint8)
    if rgb.ndim != 3 or rgb.shape[2] != 3:
        raise ValueError(f"texture must be (H, W, 3) RGB, got shape {rgb.shape}")
    ok, png = cv2.imencode(".png", rgb[:, :, ::-1])  # OpenCV writes BGR
    if not ok:  # pragma: no cover
        raise RuntimeError("could not encode texture")
    data = png.tobytes()
    path = cache_dir() / f"{_safe(name)}-{_digest(data)}.png"
    _write_atomic(path, data)
    return path


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name)[:40] or "mesh"


def box_obj(half_extents: Sequence[float], texture_path: Path | None = None,
            faces: Sequence[str] = tuple(_FACES), name: str = "box") -> Path:
    """Write (or reuse) an OBJ box with full-face UVs on each face and return its path.

    With ``texture_path`` the OBJ gets an MTL material that maps the texture on every face;
    seen from outside, the image's top edge is the face's upper (+z, or +y for ±z faces) edge.
    """
    hx, hy, hz = (float(v) for v in half_extents)
    lines = []
    if texture_path is not None:
        lines += ["mtllib {mtl}", "usemtl surface"]
    uvs = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))
    for uv in uvs:
        lines.append(f"vt {uv[0]:.1f} {uv[1]:.1f}")
    vertex = 0
    for i, key in enumerate(faces):
        normal, corners = _FACES[key]
        lines.append(f"vn {normal[0]} {normal[1]} {normal[2]}")
        for cx, cy, cz in corners:
            lines.append(f"v {cx * hx:.6f} {cy * hy:.6f} {cz * hz:.6f}")
        a, b, c, d = (vertex + k for k in range(1, 5))
        n = i + 1
        lines.append(f"f {a}/1/{n} {b}/2/{n} {c}/3/{n}")
        lines.append(f"f {a}/1/{n} {c}/3/{n} {d}/4/{n}")
        vertex += 4
    body = "\n".join(lines) + "\n"
    tex_name = texture_path.name if texture_path is not None else ""
    stem = f"{_safe(name)}-{_digest(body.encode(), tex_name.encode())}"
    obj_path = cache_dir() / f"{stem}.obj"
    if texture_path is not None:
        mtl_path = cache_dir() / f"{stem}.mtl"
        if Path(texture_path).parent.resolve() != cache_dir().resolve():
            raise ValueError("texture_path must come from write_texture (the mesh cache)")
        _write_atomic(mtl_path, f"newmtl surface\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\n"
                                f"map_Kd {tex_name}\n".encode())
        body = body.replace("{mtl}", mtl_path.name)
    _write_atomic(obj_path, body.encode())
    return obj_path


def textured_box(client: int, half_extents: Sequence[float], texture_rgb: np.ndarray,
                 name: str = "box", faces: Sequence[str] = tuple(_FACES)) -> int:
    """A pybullet visual shape id: a box with ``texture_rgb`` (uint8 RGB) mapped on each face.

    Use it as ``baseVisualShapeIndex`` or a link's visual; pair it with a ``GEOM_BOX`` collision
    shape of the same half extents. Keep the body's rgbaColor white so the texture shows as is.
    """
    tex = write_texture(texture_rgb, name)
    obj = box_obj(half_extents, tex, faces, name)
    shape = p.createVisualShape(p.GEOM_MESH, fileName=str(obj), physicsClientId=client)
    if shape < 0:  # pragma: no cover
        raise RuntimeError(f"pybullet could not load mesh {obj}")
    return shape


def static_box(client: int, half_extents: Sequence[float], texture_rgb: np.ndarray,
               position: Sequence[float], yaw: float = 0.0, *, name: str = "box",
               collide: bool = True) -> int:
    """A fixed textured box body at ``position`` (its centre), rotated ``yaw`` about z."""
    visual = textured_box(client, half_extents, texture_rgb, name)
    collision = -1
    if collide:
        collision = p.createCollisionShape(p.GEOM_BOX, halfExtents=list(map(float, half_extents)),
                                           physicsClientId=client)
    quat = p.getQuaternionFromEuler([0.0, 0.0, float(yaw)])
    return p.createMultiBody(0.0, collision, visual, list(map(float, position)), quat,
                             physicsClientId=client)
