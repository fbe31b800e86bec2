"""The ``push_button`` device kind: what a home file may say about a push button, and how
homeskills builds and judges one.

This module imports no simulator: reading a home file only needs the declarations. The body
(:mod:`homeskills_pushbutton.body`) is imported when a simulated world is built.
"""
from __future__ import annotations

from homeskills.schema import Field, Schema, Vector
from worlds.kinds import DeviceKind

__all__ = ["PushButton"]


def _rgb(name: str, default: tuple[float, float, float], what: str) -> Field:
    return Field(name, Vector(3), default, f"{what} colour, RGB in [0, 1]", low=0.0, high=1.0)


def _mm(name: str, default: float, what: str, low: float = 0.0005, high: float = 0.1) -> Field:
    return Field(name, float, default, f"{what} (m)", low=low, high=high)


class PushButton(DeviceKind):
    """A two-button push-button light switch: press ON (above) or OFF (below); a button latches
    only when the fingertip presses it inside its bezel, near its centre."""

    name = "push_button"
    summary = "an ON and an OFF push button in raised bezels; switches its room's light"
    default_skills = ("push_button.on", "push_button.off")
    body = "homeskills_pushbutton.body:PushButtonBody"
    controls_light = True
    color = "tab:red"
    typical_size = (0.08, 0.12)
    state = Schema([Field("on", bool, False, "the ON button is latched in (and the light on)")])
    states = {"off": {"on": False}, "on": {"on": True}}
    mechanics = Schema([
        _mm("cap_width", 0.034, "side of each square cap"),
        _mm("cap_thickness", 0.006, "thickness of a cap"),
        _mm("cap_proud", 0.002, "how far a button that is out stands in front of its bezel",
            low=0.0),
        Field("cap_mass", float, 0.01, "mass of a cap (kg)", low=0.001, high=0.5),
        _mm("bezel_opening", 0.038, "side of the square opening a cap moves in"),
        _mm("bezel_border", 0.006, "width of a bezel's frame"),
        _mm("bezel_depth", 0.006, "how far the bezels stand off the plate"),
        _mm("spacing", 0.056, "centre to centre of the ON (upper) and OFF (lower) buttons",
            low=0.01, high=0.3),
        _mm("travel", 0.0055, "how far a cap can be pressed in"),
        _mm("latch_depth", 0.004, "pressed this deep, a button latches in"),
        _mm("latched_depth", 0.003, "how deep a latched button rests"),
        Field("spring_rate", float, 250.0, "spring stiffness (N/m)", low=1.0, high=5000.0),
        Field("spring_preload", float, 0.3, "spring force at rest (N)", low=0.0, high=10.0),
        Field("damping", float, 1.0, "damping of the cap's slide (N·s/m)", low=0.0, high=100.0),
        _mm("plate_thickness", 0.006, "how far the plate stands off the wall"),
        Field("initially_on", bool, False, "start switched on"),
    ])
    appearance = Schema([
        _rgb("plate_rgb", (0.92, 0.92, 0.90), "plate"),
        Field("plate_texture", str, "plastic", "procedural texture of the plate",
              choices=("none", "plastic", "paint", "brushed_metal", "brass")),
        _rgb("bezel_rgb", (0.55, 0.56, 0.60), "bezel"),
        _rgb("on_rgb", (0.92, 0.90, 0.84), "ON button"),
        _rgb("off_rgb", (0.12, 0.12, 0.13), "OFF button"),
    ])

    def check(self, device) -> None:
        m, (w, h) = device.mechanics, device.size
        if m.cap_width >= m.bezel_opening:
            raise device.error("mechanics", "'cap_width' must be smaller than 'bezel_opening'")
        if not m.cap_proud < m.latched_depth < m.latch_depth < m.travel:
            raise device.error("mechanics", "need cap_proud < latched_depth < latch_depth < "
                                            "travel (a press on the bezel must not latch)")
        if m.travel > m.bezel_depth + m.cap_proud - m.cap_thickness + m.plate_thickness:
            raise device.error("mechanics", "'travel' would push the cap into the wall")
        outer = m.bezel_opening + 2 * m.bezel_border
        if m.spacing < outer:
            raise device.error("mechanics", f"'spacing' must leave the two bezels apart "
                                            f"(at least {outer:g} m)")
        if outer > w or m.spacing + outer > h:
            raise device.error("size", f"the plate ({w:g} x {h:g} m) must hold both bezels "
                                       f"({outer:g} x {m.spacing + outer:g} m)")
