"""Test without a simulator: :class:`ScriptedRobot` and the skill contract :func:`check_skill`.

``ScriptedRobot`` implements :class:`skills.Robot` with straight-line kinematics and scripted
sensors: contact, brightness and acceleration are whatever callables you give it, evaluated on
the robot's current state. It records every call, counts ticks, and remembers whether it was
stopped, so a test can assert what a skill did.

``check_skill(MySkill)`` runs the contract every registered skill must meet (the analogue of
scikit-learn's ``check_estimator``); ``skill_checks(MySkill)`` yields the checks one by one for
``pytest.mark.parametrize``.
"""
from __future__ import annotations

import inspect
from dataclasses import dataclass, field
from typing import Any, Callable, Iterator, Mapping

import numpy as np

from homeskills.errors import ConfigError
from perception.frame import Frame
from skills.api import Outcome, SafeZone, Sensed, Skill, SkillRun, sense
from skills.params import Param
from skills.robot import Motion, MotionResult, Pose2D, Robot

__all__ = ["ScriptedRobot", "Call", "Latch", "wall", "never", "always", "TouchOn", "TouchOff",
           "check_skill", "skill_checks", "SkillContractError", "DEFAULT_POINT"]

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


# ------------------------------------------------------------------------------------------------
# A small reference pair, for tests that need real skills (registry, executive trees)
# ------------------------------------------------------------------------------------------------
class _Touch(Skill):
    """Reach to the point until fingertip contact, back off; success = the light changed."""

    search_sigma = (0.02, 0.03, 0.03)
    parameters = (
        Param("speed", float, 0.2, "reach speed in m/s", low=0.01, high=0.5),
        Param("standoff", float, 0.08, "start this far in front of the point, metres",
              low=0.0, high=0.3),
        Param("min_change", float, 0.03, "brightness change (0..1) that counts as success",
              low=0.0, high=1.0),
    )
    max_ticks = 400
    next_offset: float = 0.0              # vertical shift of next_point, metres

    def run(self, robot: Robot, point: np.ndarray) -> SkillRun:
        approach = point - np.array([self.config["standoff"], 0.0, 0.0])
        yield from robot.set_gripper(True)
        before = sense(robot, with_image=True)
        start = yield from robot.move_tool(approach, speed=self.config["speed"])
        if not start.reached:
            yield from robot.move_tool_home()
            return Outcome(False, None, f"could not reach the approach point: {start.reason}")
        beyond = point + np.array([0.03, 0.0, 0.0])
        reach = yield from robot.move_tool(beyond, speed=self.config["speed"], stop_on_contact=True)
        yield from robot.move_tool(approach, speed=self.config["speed"])
        after = sense(robot, with_image=True)
        yield from robot.move_tool_home()
        if not reach.contact:
            return Outcome(False, None, "no contact within 3 cm beyond the point")
        changed = self.verify(before, after)
        change = abs((after.brightness or 0.0) - (before.brightness or 0.0))
        return Outcome(changed, point + np.array([0.0, 0.0, self.next_offset]),
                       f"brightness changed by {change:.3f} "
                       f"({'>' if changed else '<='} {self.config['min_change']})")

    def verify(self, before: Sensed, after: Sensed) -> bool:
        if before.brightness is None or after.brightness is None:
            return False
        return abs(after.brightness - before.brightness) > self.config["min_change"]


class TouchOn(_Touch):
    """Touch the top of a scripted switch; success when the image brightness changes."""

    name = "touch.on"
    complement = "touch.off"
    next_offset = -0.05


class TouchOff(_Touch):
    """Touch the bottom of a scripted switch; success when the image brightness changes."""

    name = "touch.off"
    complement = "touch.on"
    next_offset = 0.05


# ------------------------------------------------------------------------------------------------
# The contract
# ------------------------------------------------------------------------------------------------
class SkillContractError(AssertionError):
    """A skill class breaks the plugin contract; the message lists every failed check."""


def _wrong_value(param: Param) -> Any:
    """A value of the wrong type for ``param``."""
    return 12345 if param.type is str else "not-a-valid-value"


def _drive(gen: Any, limit: int) -> tuple[Outcome | None, int]:
    """Advance a skill generator to its end, or ``limit`` ticks; (outcome or None, ticks)."""
    ticks = 0
    try:
        while ticks < limit:
            next(gen)
            ticks += 1
    except StopIteration as done:
        return done.value, ticks
    gen.close()
    return None, ticks


class _Checks:
    """The contract checks for one skill class; each method raises AssertionError on a breach."""

    def __init__(self, cls: type[Skill], params: Mapping[str, Any], point: np.ndarray,
                 make_robot: Callable[..., ScriptedRobot], complement_cls: type[Skill] | None):
        self.cls, self.params, self.point = cls, dict(params), np.asarray(point, float)
        self.make_robot, self.complement_cls = make_robot, complement_cls

    def skill(self) -> Skill:
        return self.cls(**self.params)

    def check_declaration(self) -> None:
        """Class attributes: name, complement, search_sigma, max_ticks, parameters."""
        from skills.registry import skill_problems   # the registry's own rules, not a copy
        problems = skill_problems(self.cls)
        assert not problems, "; ".join(f"expected {e}, found {f}" for e, f in problems)
        assert (self.cls.description or inspect.getdoc(self.cls) or "").strip(), \
            "expected a description (class attribute or docstring), found none"

    def check_constructs_without_robot(self) -> None:
        """Constructs from parameters alone; config holds every declared parameter."""
        skill = self.skill()
        declared = {p.name for p in self.cls.parameters}
        assert set(skill.config) == declared, f"config keys {sorted(skill.config)} != {sorted(declared)}"
        repr(skill)

    def check_complement(self) -> None:
        """The complement names this skill back (only when the complement class is given)."""
        if self.complement_cls is None:
            return
        c = self.complement_cls
        assert self.cls.complement == c.name, \
            f"expected complement '{c.name}', found '{self.cls.complement}'"
        assert c.complement == self.cls.name, \
            f"expected '{c.name}'.complement == '{self.cls.name}', found '{c.complement}'"

    def check_params_validate(self) -> None:
        """Unknown parameters and wrongly typed values raise ConfigError naming the parameter."""
        try:
            self.cls(**self.params, no_such_parameter_xyz=1)
        except ConfigError as exc:
            assert "no_such_parameter_xyz" in str(exc), f"message does not name the key: {exc}"
        else:
            raise AssertionError("an unknown parameter was accepted")
        for p in self.cls.parameters:
            try:
                self.cls(**{**self.params, p.name: _wrong_value(p)})
            except (ConfigError, ValueError) as exc:
                assert p.name in str(exc), f"message does not name '{p.name}': {exc}"
            else:
                raise AssertionError(f"parameter '{p.name}' accepted {_wrong_value(p)!r}")

    def _closed_at(self, k: int) -> None:
        robot = self.make_robot()
        robot.set_tool_position(robot.tool_home)
        gen = self.skill().execute(robot, self.point)
        outcome, ticks = _drive(gen, k)
        if outcome is None:       # _drive closed it mid-run
            assert robot.stop_calls >= 1, f"closed after {k} ticks: stop() was not called"
            assert not robot.gripper_closed, f"closed after {k} ticks: gripper left closed"
            last_stop = robot.calls_to("stop")[-1].tick
            assert last_stop == robot.ticks, "the robot ticked after its last stop()"

    def check_close_midrun_stops(self) -> None:
        """Closing execute() after 1, 7 or 40 ticks calls stop() and leaves the gripper open."""
        for k in (1, 7, 40):
            self._closed_at(k)

    def _run_to_end(self, robot: ScriptedRobot) -> tuple[Outcome, int]:
        skill = self.skill()
        gen = skill.execute(robot, self.point)
        outcome, ticks = _drive(gen, skill.max_ticks + 1)
        assert outcome is not None, \
            f"still running after max_ticks = {skill.max_ticks} ticks"
        assert isinstance(outcome, Outcome), f"returned {type(outcome).__name__}, expected Outcome"
        assert robot.stop_calls >= 1, "stop() was not called at the end of execute()"
        if outcome.next_point is not None:
            npt = np.asarray(outcome.next_point, float)
            assert npt.shape == (3,) and np.all(np.isfinite(npt)), \
                f"next_point must be a finite (3,) point, found {outcome.next_point!r}"
        assert isinstance(outcome.success, bool), f"success must be a bool, found {outcome.success!r}"
        return outcome, ticks

    def check_miss_ends_and_fails(self) -> None:
        """With no contact and no brightness change it ends within max_ticks and fails."""
        outcome, _ = self._run_to_end(self.make_robot(contact=never, brightness=0.5))
        assert not outcome.success, f"reported success with nothing to sense: {outcome.reason!r}"
        assert not outcome.refused, f"refused a reachable point: {outcome.reason!r}"
        assert outcome.reason, "a failure must say why (Outcome.reason is empty)"

    def check_contact_everywhere_ends(self) -> None:
        """Touching something from the first tick, it still ends within max_ticks."""
        self._run_to_end(self.make_robot(contact=always, acceleration=50.0))

    def check_refuses_out_of_reach(self) -> None:
        """A target out of reach, outside the safe zone or not finite: refused, zero motions."""
        far = np.array([5.0, 0.0, 1.0])
        zone_elsewhere = SafeZone(center=(-3.0, -3.0, 1.0), half_extents=(0.2, 0.2, 0.2))
        for target, zone, what in ((far, None, "out of reach"),
                                   (self.point, zone_elsewhere, "outside the safe zone"),
                                   (np.array([np.nan, 0.0, 1.0]), None, "not finite")):
            robot = self.make_robot()
            gen = self.skill().execute(robot, target, safe_zone=zone)
            outcome, ticks = _drive(gen, 5)
            assert outcome is not None and ticks == 0, f"target {what}: it ticked instead of refusing"
            assert outcome.refused and not outcome.success, f"target {what}: not refused: {outcome}"
            assert not robot.motion_calls, \
                f"target {what}: motion calls {[c.method for c in robot.motion_calls]}"

    def check_deterministic(self) -> None:
        """Two runs on identical stand-in robots make the same calls and the same outcome."""
        logs = []
        for _ in range(2):
            robot = self.make_robot(contact=wall(float(self.point[0])))
            outcome, ticks = self._run_to_end(robot)
            logs.append(([(c.method, c.tick) for c in robot.calls], outcome.success, ticks))
        assert logs[0] == logs[1], "two identical runs differed: use a seeded Generator, not global state"

    def check_no_simulator_access(self) -> None:
        """The skill's module does not use pybullet or worlds (skills see only the Robot)."""
        module = inspect.getmodule(self.cls)
        for value in vars(module).values() if module else ():
            owner = getattr(value, "__name__", "") if inspect.ismodule(value) \
                else getattr(value, "__module__", "") or ""
            top = owner.split(".")[0]
            assert top not in ("pybullet", "pybullet_data", "worlds"), \
                f"module {module.__name__} uses {owner}"


def skill_checks(skill_cls: type[Skill], *, params: Mapping[str, Any] | None = None,
                 point: np.ndarray = DEFAULT_POINT,
                 make_robot: Callable[..., ScriptedRobot] = ScriptedRobot,
                 complement_cls: type[Skill] | None = None
                 ) -> Iterator[tuple[str, Callable[[], None]]]:
    """Yield ``(check_name, check)`` pairs; each check raises AssertionError on a breach.

    ``params`` are the constructor parameters to use (needed when some are required);
    ``point`` a base-frame target the robots from ``make_robot`` can reach;
    ``make_robot(**sensors)`` builds a fresh stand-in (keyword arguments as ScriptedRobot's).
    The declaration check comes first: the others assume it passed.
    """
    checks = _Checks(skill_cls, params or {}, point, make_robot, complement_cls)
    order = ["check_declaration", "check_constructs_without_robot", "check_complement",
             "check_params_validate", "check_close_midrun_stops", "check_miss_ends_and_fails",
             "check_contact_everywhere_ends", "check_refuses_out_of_reach", "check_deterministic",
             "check_no_simulator_access"]
    for name in order:
        yield name, getattr(checks, name)


def check_skill(skill_cls: type[Skill], **kwargs: Any) -> None:
    """Run every contract check on ``skill_cls``; raise SkillContractError listing the failures.

    Keyword arguments are those of :func:`skill_checks`.
    """
    failures = []
    for name, check in skill_checks(skill_cls, **kwargs):
        try:
            check()
        except AssertionError as exc:
            failures.append(f"{name}: {exc}")
        except Exception as exc:               # a crash is a breach too; say which check
            failures.append(f"{name}: raised {type(exc).__name__}: {exc}")
        if failures and name == "check_declaration":
            break
    if failures:
        raise SkillContractError(f"skill {skill_cls.__module__}.{skill_cls.__qualname__} breaks "
                                 f"the skill contract:\n  " + "\n  ".join(failures))
