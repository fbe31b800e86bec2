"""Open a drawer by its handle and push it closed: ``drawer.open`` / ``drawer.close``.

``drawer.open`` (the paper's pull): open the gripper, reach until contact, back off a little,
close the gripper, pull. It fails when the grasp fails (the gripper closes fully: nothing held)
or when the gripper does not travel ``min_travel`` while still holding. ``drawer.close`` pushes
with the closed gripper and fails unless the tool stays in contact over ``min_travel``, the push
ends with the drawer stopping the tool, and — seen in depth once the tool has backed off —
nothing around where the push ended still stands proud of it (a palm pushing the front's top
edge can be stopped by the cabinet frame with the drawer still a finger's length open).
Both hand on the tool tip where the motion ended as ``next_point``.
"""
from __future__ import annotations

from abc import abstractmethod
from typing import ClassVar, Generator

import numpy as np

from perception.cloud import RegisteredCloud
from perception.errors import PerceptionError
from perception.frame import Frame
from skills.api import Outcome, Sensed, Skill, SkillRun, sense
from skills.builtin._motion import (FORWARD, STANDOFF_X, TRANSIT_SPEED, OutOfTicks, TickBudget,
                                    go_to_start, watch)
from skills.params import Param
from skills.robot import MotionResult, Robot

__all__ = ["DrawerOpen", "DrawerClose"]

_COMMON = (
    Param("approach", float, 0.10, "distance in front of the point where the reach starts (m)",
          0.03, 0.3),
    Param("overshoot", float, 0.04, "how far past the point the reach looks for contact (m)",
          0.0, 0.15),
    Param("speed", float, 0.05, "speed of the reach (m/s)", 0.01, 0.3),
    Param("pull_speed", float, 0.12, "speed of the pull or push (m/s)", 0.02, 0.3),
    TRANSIT_SPEED,
    STANDOFF_X,
    Param("min_travel", float, 0.10, "travel while holding / in contact that counts as "
          "success (m)", 0.01, 0.3),
)


class _Drawer(Skill):
    """What both drawer skills share: set the gripper, a guarded reach that must end in contact,
    then the skill's own motion (:meth:`_after_contact`), all within the tick budget."""

    closed_for_reach: ClassVar[bool]      # the gripper's state during the reach
    max_ticks = 900

    def run(self, robot: Robot, point: np.ndarray) -> SkillRun:
        budget = TickBudget(self.max_ticks)
        point = np.asarray(point, float)
        try:
            yield from budget.run(robot.set_gripper(self.closed_for_reach))
            reach = yield from self._reach(robot, budget, point)
            if not reach.contact:
                return Outcome(False, robot.tool_position(), f"no contact: {reach.reason}")
            return (yield from self._after_contact(robot, budget))
        except OutOfTicks as exc:
            return Outcome(False, robot.tool_position(), f"gave up: {exc}")

    @abstractmethod
    def _after_contact(self, robot: Robot, budget: TickBudget) -> SkillRun:
        """Pull or push from the contact; return the Outcome."""

    def _reach(self, robot: Robot, budget: TickBudget,
               point: np.ndarray) -> Generator[None, None, MotionResult]:
        cfg = self.config
        start = point - cfg["approach"] * FORWARD
        moved = yield from go_to_start(robot, budget, start, speed=cfg["transit_speed"],
                                       standoff_x=cfg["standoff_x"])
        if moved.contact:
            # The surface is nearer than expected (an open drawer) and was met at transit speed:
            # back off and meet it again gently, as the reach would have.
            here = robot.tool_position()
            yield from budget.run(robot.move_tool(here - cfg["approach"] / 2 * FORWARD,
                                                  speed=cfg["transit_speed"]))
        elif not moved.reached:
            return moved
        return (yield from budget.run(robot.move_tool(
            point + cfg["overshoot"] * FORWARD, speed=cfg["speed"], stop_on_contact=True)))


class DrawerOpen(_Drawer):
    """Grasp a drawer's handle and pull it open."""

    name = "drawer.open"
    complement = "drawer.close"
    description = "grasp a drawer handle and pull; verified by the gripper travelling while holding"
    search_sigma = (0.02, 0.06, 0.03)
    parameters = _COMMON + (
        Param("back_off", float, 0.01, "how far the gripper backs off the contact before "
              "closing (m)", 0.0, 0.04),
        Param("pull_distance", float, 0.22, "how far the gripper pulls (m)", 0.05, 0.3),
        Param("held_opening", float, 0.004, "a closed gripper wider than this holds something "
              "(m)", 0.0005, 0.03),
    )
    closed_for_reach = False

    def _after_contact(self, robot: Robot, budget: TickBudget) -> SkillRun:
        """Back off, grasp, and pull while watching the grip."""
        cfg = self.config
        here = robot.tool_position()
        yield from budget.run(robot.move_tool(here - cfg["back_off"] * FORWARD,
                                              speed=cfg["speed"]))
        yield from budget.run(robot.set_gripper(True))
        before = sense(robot)
        if before.gripper_opening <= cfg["held_opening"]:
            return Outcome(False, robot.tool_position(),
                           "grasp failed: the gripper closed on nothing")
        held = {"travel": 0.0}

        def lost_grip(tick: int) -> str | None:
            if robot.gripper_opening() <= cfg["held_opening"]:
                return "lost the handle"
            held["travel"] = float(before.tool_position[0] - robot.tool_position()[0])
            return None

        target = before.tool_position - cfg["pull_distance"] * FORWARD
        yield from watch(robot.move_tool(target, speed=cfg["pull_speed"]), budget, lost_grip)
        after = sense(robot, held_travel=held["travel"])
        next_point = after.tool_position
        yield from budget.run(robot.set_gripper(False))
        clear = robot.tool_position() - 0.05 * FORWARD
        if robot.reachable(clear):
            yield from budget.run(robot.move_tool(clear, speed=cfg["transit_speed"]))
        ok = self.verify(before, after)
        moved = not ok and after.values["held_travel"] >= MOVED_TRAVEL
        return Outcome(ok, next_point, f"pulled {after.values['held_travel'] * 100:.1f} cm "
                                       f"while holding", moved=moved)

    def verify(self, before: Sensed, after: Sensed) -> bool:
        """Held something at the start and travelled ``min_travel`` while still holding it."""
        threshold = self.config["held_opening"]
        return bool(before.gripper_opening > threshold
                    and after.values.get("held_travel", 0.0) >= self.config["min_travel"])


class DrawerClose(_Drawer):
    """Push a drawer closed with the closed gripper."""

    name = "drawer.close"
    complement = "drawer.open"
    description = ("push a drawer front; verified by the tool staying in contact until the drawer "
                   "stops it, and a look that nothing stands proud where the push ended")
    search_sigma = (0.02, 0.08, 0.05)
    parameters = tuple(p for p in _COMMON if p.name != "min_travel") + (
        Param("min_travel", float, 0.02, "travel in contact that counts as having closed the "
              "drawer (m): a drawer left a few centimetres open closes too; the look after "
              "the push says whether it is shut", 0.005, 0.3),
        Param("push_distance", float, 0.32, "how far past the contact the gripper pushes (m)",
              0.05, 0.4),
        Param("contact_gap", float, 0.1, "contact may drop out this long and still count as "
              "staying in contact (s); a tool standing still keeps counting as blocked",
              0.0, 1.0),
        Param("probe", float, 0.03, "after a push that ran its whole way, how far a slow probe "
              "pushes on to feel the closed drawer (m)", 0.005, 0.08),
        Param("flush_margin", float, 0.02, "after the push, surface this much nearer than where "
              "the push ended counts as the drawer still open (m; 0 skips the look)", 0.0, 0.1),
        Param("flush_window", float, 0.06, "half size of the square around where the push "
              "ended that the look checks (m)", 0.01, 0.1),
    )
    closed_for_reach = True
    max_ticks = 1200                      # the look after the push

    def _after_contact(self, robot: Robot, budget: TickBudget) -> SkillRun:
        """Push while the tool stays in contact and keeps moving."""
        cfg = self.config
        before = sense(robot)
        track = {"travel": 0.0, "last_touch": robot.time(), "x": before.tool_position[0],
                 "still": 0}

        def pushing(tick: int) -> str | None:
            x = robot.tool_position()[0]
            track["still"] = track["still"] + 1 if x - track["x"] < 0.0005 else 0
            track["travel"] += max(0.0, x - track["x"])
            track["x"] = x
            if robot.fingertip_contact():
                track["last_touch"] = robot.time()
            elif robot.time() - track["last_touch"] > cfg["contact_gap"] and not track["still"]:
                # only a tool that moves on has lost the drawer: one held still against a
                # shut drawer is blocked, though its pressure sensor may flicker off
                return "lost contact"
            return "blocked" if track["still"] >= 6 else None

        # keep the arm's last centimetres for the probe: a drawer that closes there is felt
        reach = _reachable_push(robot, before.tool_position, cfg["push_distance"] + cfg["probe"])
        target = before.tool_position + max(reach - cfg["probe"], 0.5 * reach) * FORWARD
        ended = yield from watch(robot.move_tool(target, speed=cfg["pull_speed"]), budget,
                                 pushing)
        stopped = getattr(ended, "reason", "") == "blocked"
        probe = robot.tool_position() + cfg["probe"] * FORWARD
        if getattr(ended, "reached", False) and robot.reachable(probe):
            # the push ran its whole way: a closed drawer stops a short, slow probe at once
            track["still"], track["x"] = 0, robot.tool_position()[0]
            ended = yield from watch(robot.move_tool(probe, speed=cfg["speed"]), budget, pushing)
            stopped = getattr(ended, "reason", "") == "blocked"
        stop_point = robot.tool_position()
        look = stopped and track["travel"] >= cfg["min_travel"] and cfg["flush_margin"] > 0
        # to look, back off far enough that the tool's image falls below the square looked at
        back = stop_point - (LOOK_CLEARANCE if look else 0.05) * FORWARD
        if not robot.reachable(back):
            back = stop_point - 0.05 * FORWARD
        yield from budget.run(robot.move_tool(back, speed=cfg["transit_speed"]))
        proud = 0.0
        if look:
            yield from budget.run(robot.look_at(stop_point))
            nearest = float(stop_point[0] - robot.tool_position()[0]) - 0.01
            proud = proud_fraction(robot.capture(), stop_point, cfg["flush_margin"],
                                   cfg["flush_window"], nearest=nearest)
        after = sense(robot, contact_travel=track["travel"], stopped=float(stopped), proud=proud)
        ok = self.verify(before, after)
        if not stopped:
            ending = "without the drawer stopping (not closed)"
        elif proud > PROUD_LIMIT:
            ending = (f"stopped, but {proud:.0%} of the surface around the stop stands "
                      f"{cfg['flush_margin'] * 100:.0f}+ cm proud of it (not closed)")
        else:
            ending = "until the drawer stopped against the cabinet"
        return Outcome(ok, stop_point, f"pushed {track['travel'] * 100:.1f} cm in contact, "
                                       f"{ending}",
                       moved=not ok and before.contact and track["travel"] >= MOVED_TRAVEL)

    def verify(self, before: Sensed, after: Sensed) -> bool:
        """The tool stayed in contact while it travelled at least ``min_travel``, the push
        ended with the drawer stopping the tool (it hit its closed end stop), and the look
        afterwards found at most ``PROUD_LIMIT`` of the surface around the stop standing
        proud (``proud``: 0 when the look was skipped)."""
        return bool(before.contact
                    and after.values.get("contact_travel", 0.0) >= self.config["min_travel"]
                    and after.values.get("stopped", 0.0) > 0.5
                    and after.values.get("proud", 0.0) <= PROUD_LIMIT)


MOVED_TRAVEL = 0.02
"""Metres a failed pull held, or a failed push stayed in contact, over which the try moved the
drawer (``Outcome.moved``): it may now be shut, or open, whatever the robot believed."""


PROUD_LIMIT = 0.25
"""Above this fraction of the looked-at square standing proud, the drawer did not close."""


LOOK_CLEARANCE = 0.15
"""Metres the tool backs off from where a push stopped before the look."""


def proud_fraction(frame: Frame, stop_point: np.ndarray, margin: float, half: float, *,
                   nearest: float = 0.14) -> float:
    """The fraction of the depth points in a square of half size ``half`` (base y, z) around
    ``stop_point`` that lie more than ``margin`` nearer the robot than it (base x) — 0 when the
    square holds too few points to say (a handle the sensor cannot see, a view from the side).

    Points more than ``nearest`` nearer (the tool itself) or 10 cm beyond (the room) are
    something else."""
    try:
        cloud = RegisteredCloud.from_frame(frame)
    except PerceptionError:
        return 0.0
    d = cloud.points - np.asarray(stop_point, float)
    near = (np.abs(d[:, 1]) <= half) & (np.abs(d[:, 2]) <= half) \
        & (d[:, 0] > -nearest) & (d[:, 0] < 0.10)
    if near.sum() < 20:
        return 0.0
    return float(np.mean(d[near, 0] < -margin))


def _reachable_push(robot: Robot, start: np.ndarray, distance: float) -> float:
    """How far along FORWARD from ``start`` the tool can push, up to ``distance``."""
    if robot.reachable(start + distance * FORWARD):
        return distance
    low, high = 0.0, distance
    for _ in range(12):
        middle = 0.5 * (low + high)
        low, high = (middle, high) if robot.reachable(start + middle * FORWARD) else (low, middle)
    return low
