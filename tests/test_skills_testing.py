"""skills.testing: the scripted stand-in robot, and check_skill catching contract breaches."""
from __future__ import annotations

import numpy as np
import pytest

from skills import Outcome, Param, Robot, SafeZone
from skills.testing import (Latch, ScriptedRobot, SkillContractError, TouchOff, TouchOn, always,
                            check_skill, skill_checks, wall)


def drive(gen, limit=10_000):
    """Advance a generator to its end; return (value, ticks)."""
    ticks = 0
    try:
        while ticks < limit:
            next(gen)
            ticks += 1
    except StopIteration as done:
        return done.value, ticks
    raise AssertionError(f"still running after {limit} ticks")


def test_scripted_robot_implements_the_protocol():
    """ScriptedRobot satisfies the runtime-checkable Robot protocol."""
    assert isinstance(ScriptedRobot(), Robot)


def test_move_tool_travels_in_ticks_and_stops_on_contact():
    """move_tool moves speed*tick per tick and, with stop_on_contact, stops at the wall."""
    robot = ScriptedRobot(contact=wall(0.5), tick_s=0.05)
    robot.set_tool_position([0.3, 0.0, 1.0])
    result, ticks = drive(robot.move_tool(np.array([0.7, 0.0, 1.0]), speed=0.1,
                                          stop_on_contact=True))
    assert result.contact and not result.reached
    assert ticks == 40 and robot.ticks == 40
    assert robot.tool_position()[0] == pytest.approx(0.5)
    assert result.travelled == pytest.approx(0.2)


def test_out_of_reach_motion_is_refused_without_a_tick():
    """A move_tool target outside the reach returns reached=False without ticking."""
    robot = ScriptedRobot()
    result, ticks = drive(robot.move_tool(np.array([3.0, 0.0, 1.0])))
    assert not result.reached and ticks == 0 and not robot.reachable(np.array([3.0, 0, 1.0]))


def test_closing_a_motion_early_is_recorded():
    """Closing a motion generator mid-way counts as closed early and leaves the tool there."""
    robot = ScriptedRobot()
    robot.set_tool_position([0.3, 0.0, 1.0])
    motion = robot.move_tool(np.array([0.7, 0.0, 1.0]), speed=0.1)
    for _ in range(5):
        next(motion)
    motion.close()
    assert robot.motions_closed_early == 1
    assert robot.tool_position()[0] == pytest.approx(0.3 + 5 * 0.005)


def test_latch_flips_on_each_rising_edge_and_capture_shows_it():
    """A Latch brightness flips once per new contact, and capture() renders that level."""
    robot = ScriptedRobot(contact=wall(0.6), brightness=Latch(wall(0.6), off=0.2, on=0.8))
    assert robot.capture().rgb.mean() == pytest.approx(0.2 * 255, abs=1)
    robot.set_tool_position([0.5, 0.0, 1.0])
    drive(robot.move_tool(np.array([0.6, 0, 1.0]), stop_on_contact=True))
    assert robot.capture().rgb.mean() == pytest.approx(0.8 * 255, abs=1)
    drive(robot.move_tool(np.array([0.6, 0, 1.1])))        # sliding along: still touching
    assert robot.capture().rgb.mean() == pytest.approx(0.8 * 255, abs=1)
    drive(robot.move_tool(np.array([0.5, 0, 1.1])))
    drive(robot.move_tool(np.array([0.7, 0, 1.1])))
    assert robot.capture().rgb.mean() == pytest.approx(0.2 * 255, abs=1)


def test_stop_opens_the_gripper_and_faults_raise():
    """stop() opens the gripper; a scripted fault raises from the named method."""
    robot = ScriptedRobot(faults={"capture": RuntimeError("camera unplugged")})
    drive(robot.set_gripper(True))
    assert robot.gripper_closed and robot.gripper_opening() == 0.0
    robot.stop()
    assert not robot.gripper_closed and robot.stop_calls == 1
    with pytest.raises(RuntimeError, match="camera unplugged"):
        robot.capture()


def test_reference_touch_pair_succeeds_on_a_scripted_switch():
    """TouchOn on a latching wall switch succeeds and hands on the point 5 cm lower."""
    robot = ScriptedRobot(contact=wall(0.6), brightness=Latch(wall(0.6)))
    outcome, ticks = drive(TouchOn().execute(robot, np.array([0.6, 0.0, 1.0])))
    assert outcome.success, outcome.reason
    assert np.allclose(outcome.next_point, [0.6, 0.0, 0.95])
    assert ticks <= TouchOn.max_ticks and robot.stop_calls == 1


def test_reference_pair_passes_the_contract():
    """The reference pair in skills.testing passes check_skill, complement included."""
    check_skill(TouchOn, complement_cls=TouchOff)
    check_skill(TouchOff, complement_cls=TouchOn)


def test_skill_checks_yields_named_checks():
    """skill_checks yields one named callable per contract check, declaration first."""
    names = [name for name, _ in skill_checks(TouchOn)]
    assert names[0] == "check_declaration" and len(names) == len(set(names)) >= 8


# --- skills that break the contract, one way each -------------------------------------------------
class _Good(TouchOn):
    """A correct skill to derive broken variants from."""


class RunsForever(_Good):
    """Never ends when nothing is touched."""

    def run(self, robot, point):
        while True:
            yield from robot.move_tool(point, speed=0.1)
            yield


class SucceedsBlindly(_Good):
    """Reports success without sensing anything."""

    def run(self, robot, point):
        yield from robot.move_tool(point)
        return Outcome(True, point)


class NeverStops(_Good):
    """Overrides execute and forgets stop()."""

    def execute(self, robot, point, *, safe_zone=None):
        return (yield from self.run(robot, point))


class MovesBeforeChecking(_Good):
    """Moves before the safety checks."""

    def execute(self, robot, point, *, safe_zone=None):
        yield from robot.set_gripper(True)
        return (yield from super().execute(robot, point, safe_zone=safe_zone))


class IgnoresParams(_Good):
    """Swallows its parameters without validating them."""

    parameters = (Param("speed", float, 0.2, "m/s", low=0.01),)

    def __init__(self, **params):
        self.config = {"speed": 0.2, **params}


class BadSigma(_Good):
    """Declares a negative search prior."""

    search_sigma = (0.02, -0.01, 0.02)


class Nondeterministic(_Good):
    """Uses unseeded randomness in its motion."""

    def run(self, robot, point):
        yield from robot.move_tool(point + np.random.default_rng().normal(0, 0.05, 3))
        return Outcome(False, None, "random")


class EndsAtOnce(_Good):
    """Returns before its first tick: there is nothing to close mid-run."""

    def run(self, robot, point):
        return Outcome(False, None, "nothing to do")
        yield


@pytest.mark.parametrize("cls, check", [
    (EndsAtOnce, "check_close_midrun_stops"),
    (RunsForever, "check_miss_ends_and_fails"),
    (SucceedsBlindly, "check_miss_ends_and_fails"),
    (NeverStops, "check_close_midrun_stops"),
    (MovesBeforeChecking, "check_refuses_out_of_reach"),
    (IgnoresParams, "check_params_validate"),
    (BadSigma, "check_declaration"),
    (Nondeterministic, "check_deterministic"),
])
def test_check_skill_names_the_breached_check(cls, check):
    """check_skill raises SkillContractError that names the check each broken skill fails."""
    with pytest.raises(SkillContractError) as err:
        check_skill(cls)
    assert check in str(err.value), str(err.value)


def test_complement_mismatch_is_caught():
    """check_skill with complement_cls flags a pair that does not point back."""
    with pytest.raises(SkillContractError, match="check_complement"):
        check_skill(TouchOn, complement_cls=TouchOn)


def test_safe_zone_allows_points_inside():
    """A safe zone around the target, open towards the robot, lets execute() run the whole
    skill: not refused, and the guard never acts (the outcome is the skill's own)."""
    zone = SafeZone(center=(0.6, 0.0, 1.0), half_extents=(0.2, 0.2, 0.2), outward=(-1, 0, 0))
    robot = ScriptedRobot(contact=always)
    outcome, _ = drive(TouchOn().execute(robot, np.array([0.6, 0.0, 1.0]), safe_zone=zone))
    assert not outcome.refused and outcome.reason.startswith("brightness changed by")
    # the last move_tool is the guard backing out of the zone's open face before stowing
    assert [c.method for c in robot.motion_calls] == ["set_gripper", "move_tool", "move_tool",
                                                      "move_tool", "move_tool", "move_tool_home"]
    assert np.allclose(robot.calls_to("move_tool")[-1].args[0], [0.38, 0.0, 1.0])


def test_capture_sees_a_wall_at_scene_x():
    """capture()'s depth and pose put the image centre on the wall at scene_x, at tool height."""
    frame = ScriptedRobot(scene_x=0.7, image_size=(40, 30)).capture()
    v, u = 15, 20
    ray = np.linalg.inv(frame.K) @ np.array([u, v, 1.0]) * frame.depth[v, u]
    point = (frame.T_base_cam @ np.append(ray, 1.0))[:3]
    assert np.allclose(point, [0.7, 0.0, 1.0])
    assert frame.rgb.shape == (30, 40, 3) and np.isfinite(frame.depth).all()


def test_an_import_of_the_simulator_inside_a_method_is_caught(tmp_path, monkeypatch):
    """check_no_simulator_access reads the module's source: an import of pybullet inside run()
    and an importlib.import_module("worlds...") are both named, with their lines."""
    (tmp_path / "sneaky_skill.py").write_text(
        "import importlib\n"
        "from skills.testing import TouchOn\n"
        "class Sneaky(TouchOn):\n"
        "    def run(self, robot, point):\n"
        "        import pybullet\n"
        "        importlib.import_module('worlds.sim')\n"
        "        return (yield from super().run(robot, point))\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    import sneaky_skill
    with pytest.raises(SkillContractError) as err:
        check_skill(sneaky_skill.Sneaky)
    failures = str(err.value).splitlines()[1:]
    assert failures == ["  check_no_simulator_access: module sneaky_skill imports pybullet (line 5)"]
