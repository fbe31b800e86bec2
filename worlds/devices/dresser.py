"""The dresser a drawer sits in: static blocks around the drawer's own cabinet frame, a top, and
dummy drawer fronts below — built with the scene, as the ``drawer`` kind's fixtures."""
from __future__ import annotations

from typing import Any

from worlds.scene import FloorFrame, surface_box

__all__ = ["build_dresser"]


def build_dresser(client: int, spec: Any) -> list[int]:
    """The dresser a drawer sits in: four blocks around the device's own cabinet frame, a top
    that overhangs a little, and dummy drawer fronts below (no handles)."""
    W, H, D = spec.placement["housing"]
    m, a = spec.mechanics, spec.appearance
    margin, gap = float(m.cabinet_margin), float(m.gap)
    ow = spec.size[0] / 2 + gap + margin            # half width of the opening
    oh = spec.size[1] / 2 + gap + margin
    zc = float(spec.position[2])
    off = spec.placement["housing_offset"]
    color = tuple(a.cabinet_rgb)
    surf = a.cabinet_texture if a.cabinet_texture in ("wood", "paint", "plastic") else "paint"
    # Device frame on the floor: origin under the face centre, x out of the face.
    place = FloorFrame([spec.position[0], spec.position[1], 0.0], spec.yaw)
    left, right = off + W / 2, off - W / 2
    parts = []
    if zc - oh > 0.01:
        parts.append(("below", [-D / 2, off, (zc - oh) / 2], [D / 2, W / 2, (zc - oh) / 2]))
    if H - (zc + oh) > 0.01:
        parts.append(("above", [-D / 2, off, (H + zc + oh) / 2], [D / 2, W / 2,
                                                                  (H - zc - oh) / 2]))
    if left - ow > 0.01:
        parts.append(("left", [-D / 2, (left + ow) / 2, zc], [D / 2, (left - ow) / 2, oh]))
    if -ow - right > 0.01:
        parts.append(("right", [-D / 2, (right - ow) / 2, zc], [D / 2, (-ow - right) / 2, oh]))
    parts.append(("top", [-D / 2 + 0.01, off, H + 0.015], [D / 2 + 0.02, W / 2 + 0.02, 0.015]))
    name = f"{spec.name}-dresser"
    bodies = [surface_box(client, f"{name}-{part}", place.at(c), half, spec.yaw, surf, color)
              for part, c, half in parts]
    # Dummy fronts on the lower block, the same size as the real drawer, slightly proud.
    front = tuple(a.front_rgb)
    front_surf = a.front_texture if a.front_texture in ("wood", "paint", "plastic") else "paint"
    h = spec.size[1] + 2 * gap
    z = zc - oh - margin - h / 2
    k = 0
    while z - h / 2 > 0.08:
        bodies.append(surface_box(client, f"{name}-dummy{k}", place.at([0.006, 0.0, z]),
                                  [0.006, spec.size[0] / 2, spec.size[1] / 2], spec.yaw,
                                  front_surf, front))
        z -= h + 2 * margin
        k += 1
    return bodies
