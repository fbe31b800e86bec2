"""Keep a skill's arm motions inside the device's safe zone: :class:`ZoneGuard`.

``Skill.execute`` hands the skill this view of the robot instead of the robot itself when the
caller gives a safe zone. Everything passes through unchanged except the arm's motions:

- ``move_tool`` checks the straight segment from the tool to the target first. A segment that
  stays in the zone (or in its open side, the robot's side of the device face) runs as asked. A
  segment that would leave the zone on the device's side is cut where it would leave: the tool
  stops at the edge (``reached=False``, the reason says so); one that would leave at once is
  refused without a tick.
- every arm motion (``move_tool``, ``move_tool_home``, ``set_gripper``) is watched tick by tick:
  when a push or a slide is carrying the tool out, so that one more tick like the last would
  put it more than ``WATCH_MARGIN`` further outside than it started, the motion is closed there
  (the arm holds).
- ``move_tool_home`` first backs the tool straight out through the open side, then stows it.

A motion that starts outside the zone may go anywhere that brings it no further out, so the
tool can always come back. Each cut, refusal or stop is a *violation*; ``execute`` turns a run
with one into a failed Outcome that gives the first violation as its reason.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from skills.robot import Motion, MotionResult, Robot
from skills.zone import SafeZone

__all__ = ["ZoneGuard", "WATCH_MARGIN", "PLAN_TOLERANCE"]

WATCH_MARGIN = 0.002
"""Metres a motion may carry the tool beyond where it may be before the guard stops it."""

PLAN_TOLERANCE = 0.0005
"""Metres of numerical slack when checking a planned segment (sampled every millimetre)."""

_SAMPLE_SPACING = 0.001     # metres between the checked points of a planned segment
_RETREAT_CLEARANCE = 0.02   # move_tool_home backs out this far beyond the zone's open face
_RETREAT_SPEED = 0.2


def _fmt(point: np.ndarray) -> str:
    return str(np.round(np.asarray(point, float), 3).tolist())


class ZoneGuard:
    """A view of ``robot`` whose arm motions stay inside ``zone`` (a map-frame SafeZone).

    ``violations`` lists, in order, every motion the guard cut, refused or stopped.
    """

    def __init__(self, robot: Robot, zone: SafeZone):
        self._robot = robot
        self._zone = zone
        self.violations: list[str] = []

    def __getattr__(self, name: str) -> Any:
        return getattr(self._robot, name)

    def _zone_base(self) -> SafeZone:
        return self._zone.in_base(self._robot.estimated_pose())

    def _violation(self, reason: str) -> str:
        self.violations.append(reason)
        return reason

    # --- the guarded motions ------------------------------------------------------------------
    def move_tool(self, target: np.ndarray, *, speed: float = 0.1,
                  stop_on_contact: bool = False) -> Motion:
        target = np.asarray(target, float).reshape(3)
        if not np.all(np.isfinite(target)):      # the robot refuses it, without a tick
            return (yield from self._robot.move_tool(target, speed=speed,
                                                     stop_on_contact=stop_on_contact))
        zone = self._zone_base()
        here = np.asarray(self._robot.tool_position(), float)
        allowed = float(zone.excursion(here))
        end, out_by = _last_allowed_point(zone, here, target, allowed)
        if end is None:
            return MotionResult(False, reason=self._violation(
                f"refused: the move to {_fmt(target)} (base) would leave the device's safe zone "
                f"by {out_by * 100:.1f} cm at once"))
        result = yield from self._watched(
            self._robot.move_tool(end, speed=speed, stop_on_contact=stop_on_contact), allowed)
        if out_by > 0.0 and result.reached:
            return MotionResult(False, result.contact, result.travelled, self._violation(
                f"stopped at the safe zone's edge: the move to {_fmt(target)} (base) would "
                f"have left it by {out_by * 100:.1f} cm"))
        return result

    def move_tool_home(self) -> Motion:
        zone = self._zone_base()
        here = np.asarray(self._robot.tool_position(), float)
        short = zone.short_of_open_side(here)
        if short is not None and short > 0.0 and zone.excursion(here) <= WATCH_MARGIN:
            # the full clearance may lie beyond the arm's reach (a zone reaching close to the
            # base): then back out as far beyond the open face as the arm can
            for clearance in (_RETREAT_CLEARANCE, _RETREAT_CLEARANCE / 2, _RETREAT_CLEARANCE / 4):
                retreat = here + (short + clearance) * np.asarray(zone.outward)
                if self._robot.reachable(retreat):
                    backed = yield from self.move_tool(retreat, speed=_RETREAT_SPEED)
                    if not backed.reached:
                        return backed
                    break
        allowed = float(zone.excursion(self._robot.tool_position()))
        return (yield from self._watched(self._robot.move_tool_home(), allowed))

    def set_gripper(self, closed: bool) -> Motion:
        allowed = float(self._zone_base().excursion(self._robot.tool_position()))
        return (yield from self._watched(self._robot.set_gripper(closed), allowed))

    def _watched(self, motion: Motion, allowed: float) -> Motion:
        """Advance ``motion``; close it as soon as the tool, going on as in the last tick,
        would be more than ``WATCH_MARGIN`` further outside the zone than ``allowed``."""
        before = allowed
        try:
            while True:
                try:
                    next(motion)
                except StopIteration as done:
                    return done.value
                out = float(self._zone_base().excursion(self._robot.tool_position()))
                if out + max(0.0, out - before) > allowed + WATCH_MARGIN:
                    motion.close()
                    return MotionResult(False, reason=self._violation(
                        f"stopped: the tool was being carried out of the device's safe zone "
                        f"({out * 1000:.1f} mm out, {(out - before) * 1000:.1f} mm in the "
                        f"last tick)"))
                before = out
                yield
        finally:
            motion.close()


def _last_allowed_point(zone: SafeZone, start: np.ndarray, target: np.ndarray,
                        allowed: float) -> tuple[np.ndarray | None, float]:
    """How far along the straight segment start → target the tool may go.

    Returns (end, out_by): ``end`` is ``target`` when the whole segment stays within
    ``allowed`` of the zone, else the last checked point before it leaves (None when that is
    the start itself); ``out_by`` is how far beyond ``allowed`` the whole segment would go.
    """
    length = float(np.linalg.norm(target - start))
    n = max(2, int(np.ceil(length / _SAMPLE_SPACING)) + 1)
    t = np.linspace(0.0, 1.0, n)[:, None]
    points = start + t * (target - start)
    beyond = np.asarray(zone.excursion(points)) - allowed
    outside = beyond > PLAN_TOLERANCE
    if not outside.any():
        return target, 0.0
    first = int(np.argmax(outside))
    out_by = float(beyond.max())
    if first <= 1:
        return None, out_by
    return points[first - 1], out_by
