"""A :class:`skills.Robot` with no simulator: :class:`ScriptedRobot` and its scripted sensors.

``ScriptedRobot`` moves the tool in straight lines and reads contact, brightness and
acceleration from whatever callables you give it, evaluated on the robot's current state. It
records every call, counts ticks, and remembers whether it was stopped, so a test can assert
what a skill did. ``never``, ``always``, ``wall(x)`` and ``Latch`` are ready-made sensors.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Iterator, Mapping

import numpy as np

from perception.frame import Frame
from skills.robot import Motion, MotionResult, Pose2D

__all__ = ["ScriptedRobot", "Call", "Latch", "Sensor", "wall", "never", "always", "MOTIONS",
           "DEFAULT_POINT", "GRIPPER_OPEN"]

MOTIONS = frozenset({"navigate_to", "look_at", "move_tool", "move_tool_home", "set_gripper"})
DEFAULT_POINT = np.array([0.6, 0.0, 1.0])        # in reach of the default ScriptedRobot
GRIPPER_OPEN = 0.08                              # metres between the fingers
_CAMERA_POSITION = (0.1, 0.0, 1.0)               # base frame; sees DEFAULT_POINT's wall

Sensor = Callable[["ScriptedRobot"], Any]


def never(robot: "ScriptedRobot") -> bool:
    """A contact sensor that never fires."""
    return False


def always(robot: "ScriptedRobot") -> bool:
    """A contact sensor that always fires."""
    return True


def wall(x: float) -> Sensor:
    """A contact sensor for a flat wall facing the robot at base-frame ``x`` (metres)."""
    def touching(robot: "ScriptedRobot") -> bool:
        return bool(robot.tool_position()[0] >= x - 1e-9)
    return touching


class Latch:
    """A light that flips between ``off`` and ``on`` brightness each time ``when(robot)`` becomes
    true (rising edge) — a scripted switch. Use it as ``ScriptedRobot(brightness=Latch(...))``."""

    def __init__(self, when: Sensor, *, off: float = 0.3, on: float = 0.7, lit: bool = False):
        self.when, self.off, self.on, self.lit = when, off, on, lit
        self._was = False

    def update(self, robot: "ScriptedRobot") -> None:
        now = bool(self.when(robot))
        if now and not self._was:
            self.lit = not self.lit
        self._was = now

    def __call__(self, robot: "ScriptedRobot") -> float:
        return self.on if self.lit else self.off


@dataclass(frozen=True)
class Call:
    """One recorded call on the robot: method name, arguments, and the tick it happened at."""

    method: str
    args: tuple
    kwargs: Mapping[str, Any]
    tick: int


def _default_reachable(point: np.ndarray) -> bool:
    shoulder = np.array([0.0, 0.0, 1.0])
    return bool(0.15 <= point[0] and 0.05 <= point[2] <= 1.8
                and np.linalg.norm(point - shoulder) <= 1.0)


@dataclass(eq=False)
class ScriptedRobot:
    """A :class:`skills.Robot` with no simulator: straight-line motion, scripted sensors.

    ``contact``, ``brightness`` and ``acceleration`` are callables of the robot (or constants);
    they are read whenever a skill asks. The tool moves ``speed * tick_s`` per tick towards its
    target; with ``stop_on_contact`` it stops on the first tick the contact sensor fires.
    ``faults`` maps a method name to an exception raised when that method is called.
    ``capture()`` renders a uniform image at the current brightness and the depth of a flat
    wall at base ``x = scene_x``, seen by a fixed camera at (0.1, 0, 1.0) looking along +x.
    """

    contact: Sensor | bool = never
    brightness: Sensor | float = 0.5
    acceleration: Sensor | float = 0.0
    reachable_fn: Callable[[np.ndarray], bool] = _default_reachable
    pose: Pose2D = field(default_factory=lambda: Pose2D(0.0, 0.0, 0.0))
    tool_home: tuple[float, float, float] = (0.25, -0.2, 0.8)
    tick_s: float = 0.05
    image_size: tuple[int, int] = (32, 24)           # (width, height)
    scene_x: float = 0.6                             # the camera sees a flat wall at this base x
    faults: Mapping[str, BaseException] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self._tool = np.array(self.tool_home, float)
        self._gripper_closed = False
        self.ticks = 0
        self.calls: list[Call] = []
        self.stop_calls = 0
        self.motions_closed_early = 0

    # --- what a test inspects -----------------------------------------------------------------
    @property
    def motion_calls(self) -> list[Call]:
        """The recorded calls that start a motion."""
        return [c for c in self.calls if c.method in MOTIONS]

    @property
    def gripper_closed(self) -> bool:
        return self._gripper_closed

    def calls_to(self, method: str) -> list[Call]:
        return [c for c in self.calls if c.method == method]

    def set_tool_position(self, point: np.ndarray) -> None:
        """Teleport the tool (test setup only)."""
        self._tool = np.asarray(point, float).reshape(3).copy()

    # --- internals ----------------------------------------------------------------------------
    def _record(self, method: str, *args: Any, **kwargs: Any) -> None:
        self.calls.append(Call(method, args, dict(kwargs), self.ticks))
        fault = self.faults.get(method)
        if fault is not None:
            raise fault

    def _read(self, sensor: Sensor | Any) -> Any:
        return sensor(self) if callable(sensor) else sensor

    def _tick(self) -> None:
        self.ticks += 1
        for sensor in (self.contact, self.brightness, self.acceleration):
            update = getattr(sensor, "update", None)
            if update is not None:
                update(self)

    def _motion(self, steps: Iterator[None], result: Callable[[], MotionResult]) -> Motion:
        """Wrap a motion so that closing it early is counted."""
        finished = False
        try:
            for _ in steps:
                self._tick()
                yield
            finished = True
        finally:
            if not finished:
                self.motions_closed_early += 1
        return result()

    # --- Robot protocol -----------------------------------------------------------------------
    def navigate_to(self, pose: Pose2D) -> Motion:
        self._record("navigate_to", pose)

        def steps() -> Iterator[None]:
            for _ in range(10):
                yield
            self.pose = pose
        return self._motion(steps(), lambda: MotionResult(True, reason="arrived"))

    def estimated_pose(self) -> Pose2D:
        self._record("estimated_pose")
        return self.pose

    def look_at(self, point_base: np.ndarray) -> Motion:
        self._record("look_at", np.asarray(point_base, float))
        return self._motion(iter([None] * 3), lambda: MotionResult(True, reason="looking"))

    def capture(self) -> Frame:
        self._record("capture")
        w, h = self.image_size
        level = float(np.clip(self._read(self.brightness), 0.0, 1.0))
        rgb = np.full((h, w, 3), round(level * 255), np.uint8)
        T = np.eye(4)                                          # fixed camera, looking along +x
        T[:3, :3] = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]        # optical z forward = base x
        T[:3, 3] = _CAMERA_POSITION
        depth = np.full((h, w), self.scene_x - _CAMERA_POSITION[0], np.float32)
        K = np.array([[w, 0, w / 2], [0, w, h / 2], [0, 0, 1]], float)
        return Frame(rgb, depth, K, T, stamp=self.time(), frame_id=f"scripted-{len(self.calls)}")

    def reachable(self, point_base: np.ndarray) -> bool:
        self._record("reachable", np.asarray(point_base, float))
        p = np.asarray(point_base, float).reshape(3)
        return bool(np.all(np.isfinite(p)) and self.reachable_fn(p))

    def move_tool(self, target: np.ndarray, *, speed: float = 0.1,
                  stop_on_contact: bool = False) -> Motion:
        target = np.asarray(target, float).reshape(3)
        self._record("move_tool", target, speed=speed, stop_on_contact=stop_on_contact)
        if not (np.all(np.isfinite(target)) and self.reachable_fn(target)) or speed <= 0:
            return self._motion(iter(()), lambda: MotionResult(False, reason="out of reach"))
        return self._glide(target, speed, stop_on_contact)

    def move_tool_home(self) -> Motion:
        self._record("move_tool_home")
        return self._glide(np.array(self.tool_home, float), 0.2, False)

    def _glide(self, target: np.ndarray, speed: float, stop_on_contact: bool) -> Motion:
        start = self._tool.copy()
        state = {"contact": False, "reached": False}

        def steps() -> Iterator[None]:
            step = speed * self.tick_s
            while True:
                if stop_on_contact and self._contact_now():
                    state["contact"] = True
                    return
                gap = target - self._tool
                dist = float(np.linalg.norm(gap))
                if dist <= 1e-9:
                    state["reached"] = True
                    return
                self._tool = target.copy() if dist <= step else self._tool + gap / dist * step
                yield

        def result() -> MotionResult:
            travelled = float(np.linalg.norm(self._tool - start))
            reason = "contact" if state["contact"] else "reached" if state["reached"] else "stopped"
            return MotionResult(state["reached"], state["contact"], travelled, reason)
        return self._motion(steps(), result)

    def set_gripper(self, closed: bool) -> Motion:
        self._record("set_gripper", closed)

        def steps() -> Iterator[None]:
            for _ in range(4):
                yield
            self._gripper_closed = bool(closed)
        return self._motion(steps(), lambda: MotionResult(True, reason="closed" if closed else "open"))

    def stop(self) -> None:
        self._record("stop")
        self.stop_calls += 1
        self._gripper_closed = False

    def tool_position(self) -> np.ndarray:
        self._record("tool_position")
        return self._tool.copy()

    def gripper_opening(self) -> float:
        self._record("gripper_opening")
        return 0.0 if self._gripper_closed else GRIPPER_OPEN

    def fingertip_contact(self) -> bool:
        self._record("fingertip_contact")
        return self._contact_now()

    def _contact_now(self) -> bool:
        return bool(self._read(self.contact))

    def tool_acceleration(self) -> float:
        self._record("tool_acceleration")
        return float(self._read(self.acceleration))

    def time(self) -> float:
        return self.ticks * self.tick_s

