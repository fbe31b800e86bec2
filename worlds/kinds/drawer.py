"""The built-in ``drawer``: a drawer in a dresser, opened by pulling its handle, closed by pushing.

A drawer entry in a home file also gives its ``housing`` — the (width, height, depth) of the
dresser it sits in, standing on the floor with its front flush with the drawer front — and may
shift the dresser sideways (``housing_offset``). The dresser blocks the floor for navigation.
Its body is :mod:`worlds.devices.drawer`, the dresser :mod:`worlds.devices.dresser`.
"""
from __future__ import annotations

from typing import Any

from homeskills.schema import Field, Schema, Values, Vector
from worlds.kinds.base import DeviceKind
from worlds.kinds.switches import TEXTURES
from worlds.navigation import Rect

__all__ = ["Drawer", "DRAWER_OPENED"]

DRAWER_OPENED = 0.20
"""Metres: where the complement (close) starts — about the reach of a successful pull."""


def _rgb(name: str, default: tuple[float, float, float], what: str) -> Field:
    return Field(name, Vector(3), default, f"{what} colour, RGB in [0, 1]", low=0.0, high=1.0)


class Drawer(DeviceKind):
    """A drawer: pull the handle to open it, push the front to close it."""

    name = "drawer"
    summary = "a drawer in a dresser with a metal bar handle the depth sensor cannot see"
    default_skills = ("drawer.open", "drawer.close")
    body = "worlds.devices.drawer:Drawer"
    color = "tab:brown"
    typical_size = (0.46, 0.20)
    float_tolerance = 0.03
    state = Schema([Field("open", float, 0.0, "how far the drawer is pulled out (m)", low=0.0,
                          high=1.5)])
    states = {"closed": {"open": 0.0}, "open": {"open": DRAWER_OPENED}}
    placement = Schema([
        Field("housing", Vector(3), description="the dresser around the drawer: [width, height, "
              "depth] (m); it stands on the floor, its front flush with the drawer's",
              low=0.05, high=3.0),
        Field("housing_offset", float, 0.0, "sideways shift of the dresser's centre along the "
              "drawer front (m)", low=-1.5, high=1.5),
    ])
    mechanics = Schema([
        Field("travel", float, 0.30, "how far the drawer can be pulled out (m)", low=0.05,
              high=1.0),
        Field("mass", float, 2.0, "drawer mass (kg)", low=0.1, high=50.0),
        Field("friction", float, 5.0, "force the slides resist with (N)", low=0.0, high=200.0),
        Field("front_thickness", float, 0.02, "thickness of the front (m)", low=0.005, high=0.1),
        Field("handle_length", float, 0.12, "length of the handle bar (m)", low=0.03, high=0.6),
        Field("handle_radius", float, 0.006, "radius of the handle bar (m)", low=0.002,
              high=0.03),
        Field("handle_standoff", float, 0.035, "front face to the bar's centre (m)", low=0.01,
              high=0.1),
        Field("handle_height", float, 0.0, "bar centre above the front's centre (m)", low=-0.5,
              high=0.5),
        Field("cabinet_depth", float, 0.45, "depth of the drawer's own carcass (m)", low=0.1,
              high=1.5),
        Field("cabinet_margin", float, 0.04, "frame around the front (m)", low=0.005, high=0.2),
        Field("gap", float, 0.003, "gap between front and frame (m)", low=0.0, high=0.02),
        Field("initially_open", float, 0.0, "opening at the start (m)", low=0.0, high=1.0),
    ])
    appearance = Schema([
        _rgb("front_rgb", (0.95, 0.95, 0.94), "front"),
        Field("front_texture", str, "paint", "procedural texture of the front", choices=TEXTURES),
        _rgb("cabinet_rgb", (0.92, 0.92, 0.90), "carcass and dresser"),
        Field("cabinet_texture", str, "paint", "procedural texture of carcass and dresser",
              choices=TEXTURES),
        _rgb("handle_rgb", (0.78, 0.79, 0.81), "handle"),
        Field("handle_metal", str, "brushed_metal", "the handle's metal (the depth sensor "
              "misses both)", choices=("brushed_metal", "brass")),
    ])

    def check(self, device: Values) -> None:
        w, h, _ = device.housing
        if w < device.size[0] or h < device.size[1]:
            raise device.error("housing", "'housing' must be at least as wide and tall as the "
                                          "drawer front ('size')")
        z = device.position[2]
        if z - device.size[1] / 2 < 0.02 or z + device.size[1] / 2 > h - 0.02:
            raise device.error("position", f"the drawer front (height {z:g} m) must lie inside "
                                           f"its housing, 0 to {h:g} m high")

    def fixtures(self, client: int, spec: Any) -> list[int]:
        from worlds.devices.dresser import build_dresser
        return build_dresser(client, spec)

    def footprint(self, spec: Any) -> Rect:
        w, _, d = spec.placement["housing"]
        centre = spec.to_map([-d / 2, spec.placement["housing_offset"], 0.0])
        return Rect((float(centre[0]), float(centre[1])), (d / 2, w / 2), spec.yaw)

    def goal_reached(self, first: bool, truth: dict) -> bool:
        """Open: pulled out more than 8 cm; close: pushed in to less than 3 cm."""
        opened = float(truth.get("open", 0.0))
        return opened > 0.08 if first else opened < 0.03
