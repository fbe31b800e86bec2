"""The built-in light switches: ``toggle`` (a bistable lever) and ``rocker`` (a tilting paddle).

Both control their room's ceiling light (``light: ROOM`` in the home file), rest on or off, and
start the pair's first skill (up / on) from off. Their bodies are in
:mod:`worlds.devices.toggle` and :mod:`worlds.devices.rocker`.
"""
from __future__ import annotations

from homeskills.schema import Field, Schema, Vector
from worlds.kinds.base import DeviceKind

__all__ = ["Toggle", "Rocker", "SWITCH_STATE", "TEXTURES"]

TEXTURES = ("none", "plastic", "paint", "wood", "ornate", "brushed_metal", "brass")

SWITCH_STATE = Schema([Field("on", bool, False, "the switch is on (and its room light)")])


def _rgb(name: str, default: tuple[float, float, float], what: str) -> Field:
    return Field(name, Vector(3), default, f"{what} colour, RGB in [0, 1]", low=0.0, high=1.0)


def _length(name: str, default: float, what: str, low: float = 0.0005,
            high: float = 0.2) -> Field:
    return Field(name, float, default, f"{what} (m)", low=low, high=high)


class _Switch(DeviceKind):
    controls_light = True
    state = SWITCH_STATE
    states = {"off": {"on": False}, "on": {"on": True}}


class Toggle(_Switch):
    """A toggle light switch: slide the small lever up (on) or down (off)."""

    name = "toggle"
    summary = "a bistable toggle lever on a wall plate; switches its room's light"
    default_skills = ("light_switch.up", "light_switch.down")
    body = "worlds.devices.toggle:ToggleSwitch"
    color = "tab:orange"
    mechanics = Schema([
        _length("lever_length", 0.018, "how far the lever sticks out of the plate"),
        _length("pivot_depth", 0.004, "how far behind the plate's face the lever pivots",
                low=0.0),
        _length("lever_width", 0.008, "lever width"),
        _length("lever_thickness", 0.005, "lever thickness"),
        Field("lever_mass", float, 0.01, "lever mass (kg)", low=0.001, high=1.0),
        Field("lever_inertia", float, 1e-4, "lever inertia, inflated so the solver converges "
              "under contact (kg·m²)", low=1e-7, high=1.0),
        Field("throw", float, 0.45, "end stops at ±throw (rad)", low=0.05, high=1.2),
        Field("detent_torque", float, 0.015, "peak of the bistable torque (N·m)", low=0.0,
              high=1.0),
        Field("detent_width", float, 0.045, "tanh width of the detent around the middle (rad)",
              low=0.001, high=1.0),
        Field("damping", float, 0.002, "joint damping (N·m·s/rad)", low=0.0, high=1.0),
        Field("max_velocity", float, 5.0, "joint speed limit (rad/s)", low=0.1, high=100.0),
        _length("plate_thickness", 0.006, "how far the plate stands off the wall"),
        Field("initially_on", bool, False, "start switched on"),
    ])
    appearance = Schema([
        _rgb("plate_rgb", (0.93, 0.45, 0.12), "plate"),
        Field("plate_texture", str, "plastic", "procedural texture of the plate",
              choices=TEXTURES),
        _rgb("lever_rgb", (0.96, 0.95, 0.92), "lever"),
    ])


class Rocker(_Switch):
    """A rocker light switch: press the top (on) or the bottom (off) of the paddle."""

    name = "rocker"
    summary = "a rocker paddle in a bezel on a wall plate; switches its room's light"
    default_skills = ("rocker.on", "rocker.off")
    body = "worlds.devices.rocker:RockerSwitch"
    color = "tab:blue"
    mechanics = Schema([
        _length("paddle_width", 0.033, "paddle width"),
        _length("paddle_height", 0.066, "paddle height"),
        _length("paddle_thickness", 0.010, "paddle thickness"),
        Field("paddle_mass", float, 0.02, "paddle mass (kg)", low=0.001, high=1.0),
        Field("paddle_inertia", float, 1e-4, "paddle inertia (kg·m²)", low=1e-7, high=1.0),
        Field("throw", float, 0.08, "end stops at ±throw (rad)", low=0.01, high=0.5),
        Field("detent_torque", float, 0.1, "peak of the bistable torque (N·m)", low=0.0,
              high=2.0),
        Field("detent_width", float, 0.01, "tanh width of the detent (rad)", low=0.001,
              high=0.5),
        Field("damping", float, 0.002, "joint damping (N·m·s/rad)", low=0.0, high=1.0),
        Field("max_velocity", float, 2.0, "joint speed limit (rad/s)", low=0.1, high=100.0),
        _length("bezel_depth", 0.007, "how far the bezel stands off the plate"),
        _length("bezel_border", 0.006, "width of the bezel's frame"),
        _length("bezel_gap", 0.001, "gap between paddle and bezel", low=0.0),
        _length("plate_thickness", 0.006, "how far the plate stands off the wall"),
        Field("initially_on", bool, False, "start switched on"),
    ])
    appearance = Schema([
        _rgb("plate_rgb", (0.95, 0.95, 0.93), "plate"),
        Field("plate_texture", str, "plastic", "procedural texture of the plate",
              choices=TEXTURES),
        _rgb("bezel_rgb", (0.90, 0.90, 0.88), "bezel"),
        _rgb("paddle_rgb", (0.98, 0.98, 0.97), "paddle"),
    ])
