"""The safe zone along the whole motion: SafeZone geometry and ZoneGuard, on the scripted robot.

The zone used here is a switch's: a box 16 cm deep, 30 × 30 cm, around the wall point
(0.6, 0, 1.0) that the default ScriptedRobot faces; its open side faces the robot (−x).
"""
import numpy as np
import pytest

from skills import Outcome, Pose2D, SafeZone, Skill
from skills.guard import WATCH_MARGIN, ZoneGuard
from skills.testing import ScriptedRobot, TouchOn, always, wall

ZONE = SafeZone(center=(0.6, 0.0, 1.0), half_extents=(0.08, 0.15, 0.15), outward=(-1, 0, 0))


def drive(gen, limit=10_000):
    ticks = 0
    try:
        while ticks < limit:
            next(gen)
            ticks += 1
    except StopIteration as done:
        return done.value, ticks
    raise AssertionError(f"still running after {limit} ticks")


def robot_at(tool, **kw):
    robot = ScriptedRobot(**kw)
    robot.set_tool_position(tool)
    return robot


def test_excursion_is_zero_inside_and_on_the_open_side_and_the_distance_elsewhere():
    """0 in the box and beyond its open face; beside or behind it, the distance to the box."""
    assert ZONE.excursion([0.6, 0.1, 1.1]) == 0.0
    assert ZONE.excursion([0.30, 0.5, 0.4]) == 0.0                    # the robot's side
    assert ZONE.excursion([0.6, 0.20, 1.0]) == pytest.approx(0.05)     # beside the device
    assert ZONE.excursion([0.75, 0.0, 1.0]) == pytest.approx(0.07)     # behind the face
    assert ZONE.excursion([0.55, 0.0, 1.25]) == pytest.approx(0.03)    # nearer box than side
    closed = SafeZone(ZONE.center, ZONE.half_extents)
    assert closed.excursion([0.30, 0.5, 1.0]) == pytest.approx(np.hypot(0.22, 0.35))


def test_the_zone_in_a_robots_base_frame_gives_the_same_excursions():
    """in_base re-expresses the zone: a map point and its base-frame coordinates agree."""
    zone = SafeZone((2.0, 1.0, 1.1), (0.1, 0.2, 0.15), yaw=0.7,
                    outward=(np.cos(0.7), np.sin(0.7), 0.0))
    pose = Pose2D(1.2, 0.4, 0.5)
    points = np.random.default_rng(0).uniform([1.6, 0.5, 0.8], [2.4, 1.5, 1.4], (200, 3))
    T = np.linalg.inv(pose.matrix())
    base = points @ T[:3, :3].T + T[:3, 3]
    assert np.allclose(zone.in_base(pose).excursion(base), zone.excursion(points))
    assert np.isclose(np.linalg.norm(zone.in_base(pose).outward), 1.0)


def test_inside_tells_each_point_what_contains_base_tells_one():
    """The vectorised membership (candidates drawn inside the zone) agrees point by point with
    the check a skill's target gets, and the open side is not inside."""
    zone = SafeZone((2.0, 1.0, 1.1), (0.1, 0.2, 0.15), yaw=0.7,
                    outward=(np.cos(0.7), np.sin(0.7), 0.0))
    pose = Pose2D(1.2, 0.4, 0.5)
    base = np.random.default_rng(1).uniform([0.2, -0.6, 0.8], [1.2, 0.6, 1.4], (400, 3))
    inside = zone.in_base(pose).inside(base)
    assert inside.any() and not inside.all()
    assert inside.tolist() == [zone.contains_base(p, pose) for p in base]
    assert not ZONE.inside(np.array([0.30, 0.0, 1.0]))          # beyond the open face


def test_a_move_inside_the_zone_runs_as_asked():
    """A segment that stays in the zone reaches its target; nothing is recorded."""
    robot = robot_at([0.55, 0.0, 1.0])
    guard = ZoneGuard(robot, ZONE)
    result, ticks = drive(guard.move_tool(np.array([0.65, 0.1, 1.1])))
    assert result.reached and ticks > 0 and guard.violations == []
    assert np.allclose(robot.tool_position(), [0.65, 0.1, 1.1])


def test_a_move_that_would_leave_on_the_device_side_stops_at_the_edge():
    """Sliding up past the top face: the tool stops at the face, reached=False with why."""
    robot = robot_at([0.6, 0.0, 1.1])
    guard = ZoneGuard(robot, ZONE)
    result, _ = drive(guard.move_tool(np.array([0.6, 0.0, 1.25]), speed=0.05))
    assert not result.reached
    assert result.reason == ("stopped at the safe zone's edge: the move to [0.6, 0.0, 1.25] "
                             "(base) would have left it by 8.0 cm")
    assert robot.tool_position()[2] == pytest.approx(1.15, abs=0.0015)
    assert guard.violations == [result.reason]


def test_a_move_that_leaves_at_once_is_refused_without_a_tick():
    """On the top face, a move further up is refused before any motion."""
    robot = robot_at([0.6, 0.0, 1.15])
    guard = ZoneGuard(robot, ZONE)
    result, ticks = drive(guard.move_tool(np.array([0.6, 0.0, 1.2])))
    assert ticks == 0 and not result.reached and robot.ticks == 0
    assert result.reason.startswith("refused: the move to [0.6, 0.0, 1.2] (base) would leave")


def test_approach_from_the_stowed_pose_and_through_the_open_side_is_allowed():
    """From outside the box a move that never gets further out runs; so does one on the robot's
    side of the zone."""
    robot = ScriptedRobot()                                   # tool at its home, outside
    guard = ZoneGuard(robot, ZONE)
    assert drive(guard.move_tool(np.array([0.6, 0.0, 1.0])))[0].reached
    robot.set_tool_position([0.3, 0.5, 1.0])
    assert drive(guard.move_tool(np.array([0.45, 0.0, 1.3])))[0].reached
    assert guard.violations == []


class DriftingRobot(ScriptedRobot):
    """A scripted robot whose tool a contact push carries 2 mm up every tick."""

    def _tick(self):
        super()._tick()
        self._tool = self._tool + np.array([0.0, 0.0, 0.002])


def test_a_push_that_carries_the_tool_out_is_stopped_on_that_tick():
    """A slow motion that drifts out of the top is closed on the tick after which one more
    tick would carry it more than WATCH_MARGIN out: it stops less than WATCH_MARGIN out."""
    robot = DriftingRobot()
    robot.set_tool_position([0.6, 0.0, 1.12])
    guard = ZoneGuard(robot, ZONE)
    result, ticks = drive(guard.move_tool(np.array([0.6, 0.05, 1.12]), speed=0.01))
    assert not result.reached
    assert result.reason == ("stopped: the tool was being carried out of the device's safe "
                             "zone (1.4 mm out, 1.4 mm in the last tick)")
    out = robot.tool_position()[2] - 1.15
    assert 0.0 < out <= WATCH_MARGIN and ticks == 16
    assert robot.motions_closed_early == 1


def test_going_home_backs_out_through_the_open_side_first():
    """move_tool_home from the device retreats straight out of the zone's open face, then stows."""
    robot = robot_at([0.6, 0.0, 1.0])
    guard = ZoneGuard(robot, ZONE)
    result, _ = drive(guard.move_tool_home())
    assert result.reached and guard.violations == []
    moves = [c.method for c in robot.motion_calls]
    assert moves == ["move_tool", "move_tool_home"]
    assert np.allclose(robot.calls_to("move_tool")[0].args[0], [0.50, 0.0, 1.0])


def test_going_home_backs_out_as_far_as_the_arm_reaches_when_the_full_clearance_is_beyond_it():
    """With the zone's open face where the arm can barely reach (0.52 m here, and nothing
    nearer than 0.505 m reachable), the retreat takes a smaller clearance instead of none:
    the tool still leaves through the open face before it stows."""
    robot = robot_at([0.6, 0.0, 1.0], reachable_fn=lambda p: p[0] >= 0.505)
    guard = ZoneGuard(robot, ZONE)
    result, _ = drive(guard.move_tool_home())
    assert guard.violations == []
    retreat = robot.calls_to("move_tool")[0].args[0]
    assert 0.505 <= retreat[0] < 0.52, retreat


class SlidesOutTheTop(Skill):
    """Reaches the point, slides 20 cm up, and reports success."""

    name = "test.slide_up"
    complement = "test.slide_up"
    search_sigma = (0.01, 0.01, 0.01)

    def run(self, robot, point):
        yield from robot.move_tool(point - [0.05, 0.0, 0.0])
        yield from robot.move_tool(point)
        yield from robot.move_tool(point + [0.0, 0.0, 0.2], speed=0.05)
        yield from robot.move_tool(robot.tool_position() - [0.1, 0.0, 0.0])
        return Outcome(True, point, "slid")

    def verify(self, before, after):
        return True


def test_execute_turns_a_guarded_run_into_a_failure_with_the_reason():
    """With the safe zone, a skill that slides out of the top ends in a failed Outcome that says
    where the guard stopped it; the arm is stopped. Without a zone, nothing is guarded."""
    robot = ScriptedRobot()
    outcome, _ = drive(SlidesOutTheTop().execute(robot, np.array([0.6, 0.0, 1.05]),
                                                 safe_zone=ZONE))
    assert not outcome.success and not outcome.refused
    assert outcome.reason == ("safe zone: stopped at the safe zone's edge: the move to "
                              "[0.6, 0.0, 1.25] (base) would have left it by 8.0 cm "
                              "(the skill reported: slid)")
    assert robot.stop_calls == 1 and robot.tool_position()[2] <= 1.1515
    assert outcome.guarded and outcome.moved   # the skill said success: the device changed
    unguarded = ScriptedRobot()
    outcome, _ = drive(SlidesOutTheTop().execute(unguarded, np.array([0.6, 0.0, 1.05])))
    assert outcome.success and unguarded.tool_position()[2] == pytest.approx(1.25)


def test_a_guarded_run_the_skill_calls_a_failure_did_not_move_the_device():
    """The guard cuts a run whose skill reports failure (and no motion of the device): the
    Outcome is guarded but not moved — only a skill's own success, or its ``moved``, says the
    device changed."""
    class SlidesOutAndFails(SlidesOutTheTop):
        def run(self, robot, point):
            yield from super().run(robot, point)
            return Outcome(False, point, "slid, nothing changed")

    outcome, _ = drive(SlidesOutAndFails().execute(ScriptedRobot(), np.array([0.6, 0.0, 1.05]),
                                                   safe_zone=ZONE))
    assert outcome.guarded and not outcome.success and not outcome.moved


def test_the_reference_skill_runs_unhindered_inside_its_zone():
    """TouchOn at a point inside the zone: the guard never acts, the outcome is the skill's."""
    robot = ScriptedRobot(contact=wall(0.6), brightness=0.5)
    outcome, _ = drive(TouchOn().execute(robot, np.array([0.6, 0.0, 1.0]), safe_zone=ZONE))
    assert outcome.reason == "brightness changed by 0.000 (<= 0.03)"


def test_a_closed_zone_keeps_the_tool_in_once_it_is_in():
    """Without an open side, a move out of the box on any side stops at the edge."""
    closed = SafeZone(ZONE.center, ZONE.half_extents)
    robot = robot_at([0.6, 0.0, 1.0], contact=always)
    guard = ZoneGuard(robot, closed)
    result, _ = drive(guard.move_tool(np.array([0.3, 0.0, 1.0])))
    assert not result.reached and robot.tool_position()[0] == pytest.approx(0.52, abs=0.0015)
