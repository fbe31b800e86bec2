"""Helpers for tests and benchmarks that drive the simulated world tick by tick.

Motions and skill runs are generators that yield once per control tick: :func:`run_to_end` runs
one to its end. :func:`really_changed` is the ground truth of a built-in skill's success, read
from the device's simulated state before and after (for tests and evaluation only; skills decide
from their sensors).
"""
from __future__ import annotations

from typing import Any, Generator, Mapping

__all__ = ["run_to_end", "finish", "really_changed"]


def run_to_end(motion: Generator[Any, Any, Any]) -> tuple[Any, int]:
    """Advance ``motion`` (a motion or a skill run) until it returns: (its value, ticks yielded)."""
    ticks = 0
    try:
        while True:
            next(motion)
            ticks += 1
    except StopIteration as done:
        return done.value, ticks


def finish(motion: Generator[Any, Any, Any]) -> Any:
    """Advance ``motion`` until it returns; its value."""
    return run_to_end(motion)[0]


def really_changed(skill_name: str, before: Mapping[str, Any], after: Mapping[str, Any]) -> bool:
    """Ground truth of a built-in skill's success: the device went the skill's way (a switch to
    the skill's state, a drawer by 10 cm or more)."""
    if "on" in before:
        wanted = skill_name in ("light_switch.up", "rocker.on")
        return before["on"] != wanted and after["on"] == wanted
    moved = after["open"] - before["open"]
    return moved >= 0.10 if skill_name == "drawer.open" else -moved >= 0.10
