"""The arm check (executive.armcheck, executive.nodes.armcheck): after a missed try the tool is
held in front of the device, the head camera finds it, and a drifted arm is corrected."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from executive.armcheck import ArmCalibration, CalibratedRobot
from executive.context import Context
from executive.evaluation.worldops import MiscalibratedRobot, drive
from executive.nodes import RegisterDevice
from executive.nodes.armcheck import CheckArm
from executive.runner import run_tree
from executive.testing import DEVICE as STAND_IN_DEVICE, stand_in_handles
from executive.wiring import open_session
from learning import Example

DEVICE = "rocker_switch"


class _Arm:
    """Records the arm commands it receives."""

    def __init__(self):
        self.targets = []

    def move_tool(self, target, *, speed=0.1, stop_on_contact=False):
        self.targets.append(np.asarray(target, float))
        yield

    def reachable(self, point):
        self.targets.append(np.asarray(point, float))
        return True

    def tool_position(self):
        return np.array([0.5, 0.0, 1.0])

    def tool_boxes(self):
        return [(np.eye(4), np.full(3, 0.01))]

    def time(self):
        return 0.0


def test_the_calibrated_robot_commands_the_point_minus_the_offset_and_reads_it_plus():
    calibration = ArmCalibration()
    arm = _Arm()
    robot = CalibratedRobot(arm, calibration)
    calibration.correct([0.0, 0.0, -0.02])
    calibration.correct([0.001, 0.0, 0.0])
    list(robot.move_tool(np.array([0.5, 0.1, 1.0])))
    assert np.allclose(arm.targets[-1], [0.499, 0.1, 1.02])
    robot.reachable(np.array([0.5, 0.1, 1.0]))
    assert np.allclose(arm.targets[-1], [0.499, 0.1, 1.02])
    assert np.allclose(robot.tool_position(), [0.501, 0.0, 0.98])
    assert np.allclose(robot.tool_boxes()[0][0][:3, 3], [0.001, 0.0, -0.02])
    assert robot.time() == 0.0                  # everything else is the wrapped robot's
    assert len(calibration.corrections) == 2


@pytest.fixture
def session(tmp_path):
    s = open_session("aware_home", tmp_path / "s.sqlite", seed=0, image_size=(160, 120),
                     persist_world=False)
    s.settings = dataclasses.replace(s.settings, arm_check=True)
    assert run_tree(RegisterDevice(device=DEVICE), context=Context(), **s.handles()).ok
    drive(s.robot, s.home.tour_stop(DEVICE).parking_pose)
    yield s
    s.close()


def _check(session):
    node = CheckArm(device=DEVICE, skill="rocker.on")
    result = run_tree(node, context=Context(), **session.handles())
    assert result.ok, result
    return node.feedback_message


def _example(session, label):
    return session.store.append(DEVICE, "rocker.on", Example(np.zeros(4), label, np.zeros(3),
                                                              origin="runtime"))


def test_a_drifted_arm_is_seen_and_corrected_and_a_second_check_finds_it_right(session):
    """The arm lands every point 2 cm low: the check measures that to within 3 mm, corrects
    the arm and keeps the failed try just recorded out of training (the older failure stays);
    the next check, through the correction, finds the tool where the arm says."""
    older, failed = _example(session, 0), _example(session, 0)
    session.robot = MiscalibratedRobot(session.robot, [0.0, 0.0, -0.02])
    message = _check(session)
    assert "corrected" in message and "marked wrong_state" in message, message
    assert np.linalg.norm(session.arm.offset - [0.0, 0.0, -0.02]) < 0.003, session.arm.offset
    status = {e.id: e.status for e in session.store.examples(DEVICE, "rocker.on")}
    assert status == {older: "ok", failed: "wrong_state"}
    again = _check(session)
    assert "where the arm says" in again, again
    assert len(session.arm.corrections) == 1


def test_a_calibrated_arm_is_left_alone(session):
    failed = _example(session, 0)
    message = _check(session)
    assert "where the arm says" in message, message
    assert not np.any(session.arm.offset)
    assert [e.status for e in session.store.examples(DEVICE, "rocker.on")] == ["ok"]
    assert session.store.newest_id(DEVICE, "rocker.on") == failed


def test_with_the_setting_off_nothing_moves(session):
    session.settings = dataclasses.replace(session.settings, arm_check=False)
    session.robot = MiscalibratedRobot(session.robot, [0.0, 0.0, -0.02])
    before = session.robot.tool_position()
    assert _check(session) == "arm check off"
    assert np.allclose(session.robot.tool_position(), before)
    assert not np.any(session.arm.offset)


def test_a_robot_that_does_not_report_its_tool_is_not_checked(tmp_path):
    handles = stand_in_handles(tmp_path / "s.sqlite")
    calibration = ArmCalibration()
    handles["robot"] = CalibratedRobot(handles["robot"], calibration)
    handles["settings"] = dataclasses.replace(handles["settings"], arm_check=True)
    node = CheckArm(device=STAND_IN_DEVICE, skill="scripted.on")
    try:
        result = run_tree(node, context=Context(), **handles)
    finally:
        handles["store"].close()
    assert result.ok
    assert "does not report its tool" in node.feedback_message
    assert not np.any(calibration.offset)


def test_each_lifelong_run_meets_the_drift_afresh_and_leaves_the_calibration_as_it_was(
        monkeypatch):
    """run_adaptation drifts the arm for its own trials only: the arm check's correction starts
    from none in each run (the run with learning comes after the one without) and is dropped
    when the drift ends."""
    from types import SimpleNamespace

    import executive.evaluation.lifelong as lifelong
    from executive.evaluation.trials import TrialSpec
    seen = []

    def trial(session, spec, **kwargs):
        assert isinstance(session.robot, MiscalibratedRobot)
        seen.append(np.array(session.arm.offset))
        session.arm.correct([0.0, 0.0, -0.02])          # what a check would have measured
        return SimpleNamespace(success=True, tries=1, to_dict=lambda: {"success": True})
    monkeypatch.setattr(lifelong, "run_trial", trial)
    before = ArmCalibration()
    session = SimpleNamespace(robot=object(), arm=before)
    plan = [TrialSpec("d", "on", 1000 + i, 0, i) for i in range(2)]
    for learn in (False, True):
        lifelong.run_adaptation(session, plan, kind="rocker", pair=("on", "off"), tries=3,
                                offset=[0.0, 0.0, -0.02], learn=learn)
        assert session.arm is before and not np.any(before.offset)
    assert [np.linalg.norm(o) for o in seen] == pytest.approx([0.0, 0.02, 0.0, 0.02])
