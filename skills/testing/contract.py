"""The skill plugin contract: :func:`check_skill` and :func:`skill_checks`.

``check_skill(MySkill)`` runs the checks every registered skill must pass (the analogue of
scikit-learn's ``check_estimator``) against :class:`~skills.testing.ScriptedRobot`;
``skill_checks(MySkill)`` yields them one by one for ``pytest.mark.parametrize``.
"""
from __future__ import annotations

import ast
import importlib.util
import inspect
from typing import Any, Callable, Iterator, Mapping

import numpy as np

from homeskills.errors import ConfigError
from skills.api import Outcome, SafeZone, Skill
from skills.params import Param
from skills.testing.scripted import DEFAULT_POINT, ScriptedRobot, always, never, wall

__all__ = ["check_skill", "skill_checks", "SkillContractError"]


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

    def _fresh_run(self) -> tuple[ScriptedRobot, Any]:
        robot = self.make_robot()
        robot.set_tool_position(robot.tool_home)
        return robot, self.skill().execute(robot, self.point)

    def check_close_midrun_stops(self) -> None:
        """Closing execute() mid-run — after 1 and 7 ticks, half-way, and one tick before its
        end — calls stop(), leaves the gripper open, and no tick follows the stop."""
        _, gen = self._fresh_run()
        _, length = _drive(gen, self.cls.max_ticks + 1)      # how long a whole run takes here
        closing = sorted({k for k in (1, 7, length // 2, length - 1) if 0 < k < length})
        assert closing, (f"the run ended after {length} tick(s) on a reachable point: nothing "
                         f"to close mid-run (a skill must move to act)")
        for k in closing:
            robot, gen = self._fresh_run()
            outcome, ticks = _drive(gen, k)
            assert outcome is None, (f"a second identical run ended after {ticks} ticks, "
                                     f"before tick {k} (the first took {length})")
            assert robot.stop_calls >= 1, f"closed after {k} ticks: stop() was not called"
            assert not robot.gripper_closed, f"closed after {k} ticks: gripper left closed"
            last_stop = robot.calls_to("stop")[-1].tick
            assert last_stop == robot.ticks, \
                f"closed after {k} ticks: the robot ticked after its last stop()"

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
        """Neither the skill's module nor those of its base classes import pybullet or worlds
        (at the top or inside a function) or hold anything from them."""
        for module in {inspect.getmodule(c) for c in self.cls.__mro__} - {None}:
            for value in vars(module).values():
                owner = getattr(value, "__name__", "") if inspect.ismodule(value) \
                    else getattr(value, "__module__", "") or ""
                assert owner.split(".")[0] not in _SIMULATOR, \
                    f"module {module.__name__} holds {owner}"
            for name, line in _imports(module):
                assert name.split(".")[0] not in _SIMULATOR, \
                    f"module {module.__name__} imports {name} (line {line})"


_SIMULATOR = ("pybullet", "pybullet_data", "worlds")


def _imports(module: Any) -> list[tuple[str, int]]:
    """(module name, line) of every import in ``module``'s source, nested ones included, and
    of ``importlib.import_module("...")`` / ``__import__("...")`` calls; [] without source."""
    try:
        tree = ast.parse(inspect.getsource(module))
    except (OSError, TypeError, SyntaxError):
        return []
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(alias.name, node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            name = node.module or ""
            if node.level:
                try:
                    name = importlib.util.resolve_name("." * node.level + name,
                                                       module.__package__ or "")
                except (ImportError, ValueError):
                    pass
            found.append((name, node.lineno))
        elif isinstance(node, ast.Call) and node.args \
                and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str):
            func = node.func
            called = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
            if called in ("import_module", "__import__"):
                found.append((node.args[0].value, node.lineno))
    return found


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
