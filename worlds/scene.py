"""The home around the devices: floor, walls, furniture, the devices' fixtures, and the lighting
of each render (daylight that drifts, plus the ceiling lights that are switched on).

Everything here is static geometry with procedural textures; the devices themselves (and their
fixtures, such as a drawer's dresser) are built as their kinds say (:mod:`worlds.kinds`).
"""
from __future__ import annotations

import math
import zlib
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np
import pybullet as p

from worlds import meshes, textures
from worlds.homemodel import Furniture, Home, Wall

__all__ = ["build_scene", "Lighting", "LightingModel", "surface_texture", "surface_box",
           "FloorFrame"]

_PX_PER_M = 160        # texture resolution of walls and furniture
_MAX_PX = 1024


def _rng_for(name: str) -> np.random.Generator:
    """Each surface keeps its look whatever the world seed: seeded by its name."""
    return np.random.default_rng(zlib.crc32(name.encode()))


def _texture_size(width_m: float, height_m: float) -> tuple[int, int]:
    cols = int(np.clip(width_m * _PX_PER_M, 16, _MAX_PX))
    rows = int(np.clip(height_m * _PX_PER_M, 16, _MAX_PX))
    return rows, cols


def surface_texture(surface: str, color: Sequence[float], size: tuple[int, int],
                    name: str) -> np.ndarray:
    """The procedural texture (uint8 RGB) of a furniture surface kind."""
    rng = _rng_for(name)
    if surface == "wood":
        return textures.wood(rng, size, color, rings=max(6.0, size[0] / 24))
    if surface == "fabric":
        return textures.fabric(rng, size, color)
    if surface == "plastic":
        return textures.plastic(rng, size, color)
    if surface == "metal":
        return textures.brushed_metal(rng, size, color)
    if surface == "tiles":
        return textures.tiles(rng, size, color)
    return textures.paint(rng, size, color)


def surface_box(client: int, name: str, centre_map: Sequence[float], half: Sequence[float],
                yaw: float, surface: str, color: Sequence[float]) -> int:
    """A static box with the procedural texture of ``surface``, sized for its largest face."""
    dims = sorted((2 * h for h in half), reverse=True)
    tex = surface_texture(surface, color, _texture_size(dims[0], dims[1]), name)
    return meshes.static_box(client, half, tex, centre_map, yaw, name=name)


class FloorFrame:
    """Positions in a local frame (origin on the floor, x forward, yaw about z) → map."""

    def __init__(self, origin: Sequence[float], yaw: float):
        self.origin = np.array([origin[0], origin[1], origin[2] if len(origin) > 2 else 0.0])
        self.yaw = yaw
        c, s = math.cos(yaw), math.sin(yaw)
        self.R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])

    def at(self, local: Sequence[float]) -> list[float]:
        return (self.R @ np.asarray(local, float) + self.origin).tolist()


def build_scene(client: int, home: Home) -> list[int]:
    """Create the floor, walls, furniture and the devices' fixtures (a drawer's dresser, as its
    kind says); return the body ids."""
    bodies = [_build_floor(client, home)]
    for i, wall in enumerate(home.walls):
        bodies.append(_build_wall(client, wall, f"wall{i}"))
    for item in home.furniture:
        bodies += _build_furniture(client, item)
    for spec in home.devices.values():
        bodies += spec.device_kind.fixtures(client, spec)
    return bodies


def _build_floor(client: int, home: Home) -> int:
    x0, y0, x1, y1 = home.bounds
    w, d = x1 - x0, y1 - y0
    rows, cols = _texture_size(d * 0.8, w * 0.8)
    rng = _rng_for(f"floor-{home.name}")
    color = home.floor.color
    if home.floor.texture == "wood":
        tex = textures.wood(rng, (rows, cols), color, rings=int(d * 30), planks=int(d / 0.18))
    elif home.floor.texture == "tiles":
        tex = textures.tiles(rng, (rows, cols), color, count=int(min(w, d) / 0.4))
    else:
        tex = textures.fabric(rng, (rows, cols), color)
    # The texture's rows run along the floor's y (image top = +y seen from above).
    body = meshes.static_box(client, [w / 2, d / 2, 0.01], tex,
                             [(x0 + x1) / 2, (y0 + y1) / 2, -0.01], 0.0, name="floor")
    p.changeDynamics(body, -1, lateralFriction=0.8, physicsClientId=client)
    return body


def _build_wall(client: int, wall: Wall, name: str) -> int:
    (x0, y0), (x1, y1) = wall.start, wall.end
    length = math.hypot(x1 - x0, y1 - y0) + wall.thickness
    yaw = math.atan2(y1 - y0, x1 - x0)
    tex = textures.paint(_rng_for(name), _texture_size(length, wall.height), wall.color)
    return meshes.static_box(client, [length / 2, wall.thickness / 2, wall.height / 2], tex,
                             [(x0 + x1) / 2, (y0 + y1) / 2, wall.height / 2], yaw, name=name)


def _build_furniture(client: int, item: Furniture) -> list[int]:
    """Furniture in its own frame: x = its depth axis (front at +x), y = width, z up."""
    width, depth, height = item.size
    place = FloorFrame(item.position, item.yaw)
    color, surf, n = item.color, item.surface, item.name
    parts: list[tuple[str, Sequence[float], Sequence[float], str, Sequence[float]]] = []
    darker = tuple(0.7 * c for c in color)
    if item.kind == "table":
        top = 0.03
        parts.append(("top", [0, 0, height - top / 2], [depth / 2, width / 2, top / 2], surf,
                      color))
        for sx in (-1, 1):
            for sy in (-1, 1):
                parts.append((f"leg{sx}{sy}", [sx * (depth / 2 - 0.04), sy * (width / 2 - 0.04),
                                               (height - top) / 2],
                              [0.025, 0.025, (height - top) / 2], surf, darker))
    elif item.kind == "sofa":
        seat = 0.42
        parts += [("seat", [0.05, 0, seat / 2], [depth / 2 - 0.05, width / 2 - 0.12, seat / 2],
                   surf, color),
                  ("back", [-depth / 2 + 0.1, 0, height / 2], [0.1, width / 2, height / 2],
                   surf, darker),
                  ("arm_l", [0, width / 2 - 0.06, 0.3], [depth / 2, 0.06, 0.3], surf, darker),
                  ("arm_r", [0, -width / 2 + 0.06, 0.3], [depth / 2, 0.06, 0.3], surf, darker)]
    elif item.kind == "bed":
        frame = 0.3
        parts += [("frame", [0, 0, frame / 2], [depth / 2, width / 2, frame / 2], "wood",
                   (0.45, 0.32, 0.2)),
                  ("mattress", [0.02, 0, frame + (height - frame) / 2],
                   [depth / 2 - 0.03, width / 2 - 0.03, (height - frame) / 2], surf, color),
                  ("pillow", [-depth / 2 + 0.25, 0, height + 0.05], [0.15, width / 2 - 0.15, 0.05],
                   "fabric", (0.92, 0.92, 0.9)),
                  ("headboard", [-depth / 2 + 0.03, 0, 0.5], [0.03, width / 2, 0.5], "wood",
                   (0.45, 0.32, 0.2))]
    elif item.kind == "shelf":
        side = 0.02
        parts += [("back", [-depth / 2 + 0.01, 0, height / 2], [0.01, width / 2, height / 2],
                   surf, darker),
                  ("side_l", [0, width / 2 - side / 2, height / 2], [depth / 2, side / 2,
                                                                      height / 2], surf, color),
                  ("side_r", [0, -width / 2 + side / 2, height / 2], [depth / 2, side / 2,
                                                                       height / 2], surf, color)]
        levels = max(2, int(height / 0.38))
        rng = _rng_for(n)
        for k in range(levels + 1):
            z = 0.02 + k * (height - 0.04) / levels
            parts.append((f"board{k}", [0, 0, z], [depth / 2, width / 2 - side, 0.012], surf,
                          color))
            if k == levels:
                continue
            y = -width / 2 + side + 0.02
            j = 0
            while True:      # a row of books of random widths and colours
                bw = float(rng.uniform(0.025, 0.06))
                if y + bw > width / 2 - side - 0.02:
                    break
                bh = float(rng.uniform(0.18, 0.3))
                col = tuple(float(c) for c in rng.uniform(0.15, 0.8, 3))
                parts.append((f"book{k}_{j}", [0.0, y + bw / 2, z + 0.012 + bh / 2],
                              [depth / 2 - 0.04, bw / 2 - 0.002, bh / 2], "paint", col))
                y += bw + float(rng.uniform(0.0, 0.02))
                j += 1
    elif item.kind == "counter":
        parts += [("body", [0, 0, (height - 0.04) / 2], [depth / 2 - 0.02, width / 2,
                                                         (height - 0.04) / 2], surf, color),
                  ("top", [0, 0, height - 0.02], [depth / 2, width / 2, 0.02], "tiles",
                   (0.35, 0.33, 0.32))]
    else:  # cabinet, box
        parts.append(("body", [0, 0, height / 2], [depth / 2, width / 2, height / 2], surf,
                      color))
    return [surface_box(client, f"{n}-{part}", place.at(c), half, item.yaw, s, col)
            for part, c, half, s, col in parts]


# --------------------------------------------------------------------------------------------
# Lighting
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Lighting:
    """The TinyRenderer light of one render."""

    direction: tuple[float, float, float]   # towards the light
    color: tuple[float, float, float]
    ambient: float
    diffuse: float
    specular: float = 0.05

    def render_kwargs(self) -> dict:
        return dict(lightDirection=list(self.direction), lightColor=list(self.color),
                    lightAmbientCoeff=self.ambient, lightDiffuseCoeff=self.diffuse,
                    lightSpecularCoeff=self.specular)


class LightingModel:
    """Daylight (slowly drifting in robot time) plus the ceiling lights that are on.

    The daylight's direction and ambient level follow an Ornstein–Uhlenbeck process with time
    constant ``tau`` seconds, so two captures a second apart see nearly the same light while
    captures minutes apart differ by up to the home file's drift. A light that is on adds its
    ambient and diffuse share fully in its own room and ``spill`` of it elsewhere.
    """

    def __init__(self, home: Home, rng: np.random.Generator, *, tau: float = 120.0,
                 spill: float = 0.1):
        self.home, self.rng, self.tau, self.spill = home, rng, tau, spill
        day = home.daylight
        self._tilt = np.zeros(2)        # radians, about two axes
        self._ambient = 0.0
        self._t: float | None = None
        self._base_dir = np.asarray(day.direction, float) / np.linalg.norm(day.direction)

    def _drift(self, t: float) -> None:
        day = self.home.daylight
        dt = 1e9 if self._t is None else max(0.0, t - self._t)
        self._t = t
        keep = math.exp(-dt / self.tau)
        fresh = math.sqrt(max(0.0, 1.0 - keep * keep))
        self._tilt = keep * self._tilt + fresh * self.rng.normal(
            0.0, math.radians(day.drift_degrees), 2)
        self._ambient = keep * self._ambient + fresh * float(self.rng.normal(0.0,
                                                                              day.ambient_drift))

    def daylight_direction(self) -> np.ndarray:
        d = self._base_dir
        a, b = self._tilt
        Rx = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
        Ry = np.array([[math.cos(b), 0, math.sin(b)], [0, 1, 0], [-math.sin(b), 0, math.cos(b)]])
        v = Ry @ Rx @ d
        return v / np.linalg.norm(v)

    def at(self, t: float, camera_xy: Sequence[float], target: Sequence[float],
           lights_on: Mapping[str, bool]) -> Lighting:
        """The light for a render at robot time ``t`` from a camera at ``camera_xy`` looking at
        ``target`` (map), with the given rooms' lights on."""
        self._drift(t)
        day = self.home.daylight
        room = self.home.room_at(*camera_xy[:2])
        ambient = day.ambient + self._ambient
        weighted = self.daylight_direction() * day.diffuse
        color = np.asarray(day.color, float) * (day.diffuse + 1e-6)
        total = day.diffuse + 1e-6
        for r in self.home.rooms:
            if r.light is None or not lights_on.get(r.name, False):
                continue
            share = 1.0 if room is not None and r.name == room.name else self.spill
            ambient += share * r.light.ambient
            to_light = np.asarray(r.light.position, float) - np.asarray(target, float)
            to_light /= max(np.linalg.norm(to_light), 1e-6)
            weighted = weighted + to_light * share * r.light.diffuse
            color = color + np.asarray(r.light.color) * share * r.light.diffuse
            total += share * r.light.diffuse
        diffuse = float(np.linalg.norm(weighted))
        direction = weighted / max(diffuse, 1e-9)
        return Lighting(tuple(float(v) for v in direction),
                        tuple(float(v) for v in color / total),
                        float(max(0.0, ambient)), diffuse)
