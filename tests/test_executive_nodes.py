"""Each executive node alone, against the stand-in robot and scripted skills (no simulator)."""
import numpy as np
import pytest
from py_trees.common import Status

from executive.context import Context
from executive.nodes import (Act, Applicable, ChoosePracticePose, Converged, Labelled,
                             MarkPoseConverged, NavToDevice, NavToPose, Perceive, Record,
                             RegisterDevice, SelectPoint, Verify, LEAF_NODES)
from executive.testing import DEVICE, scripted_pair, stand_in_handles
from homeskills.errors import ConfigError
from skills.errors import NavigationError
from skills.api import Outcome
from skills.registry import SkillRegistry

ON, OFF = "scripted.on", "scripted.off"


@pytest.fixture
def world(tmp_path):
    handles = stand_in_handles(tmp_path / "s.db", seed=0,
                               skills=scripted_pair(lambda p: p[2] > 1.0))
    handles.update(trace=None, context=Context())
    yield handles
    handles["store"].close()


def tick(node, handles, limit=200):
    """Set up and tick a node until it stops running; return (status, ticks)."""
    node.setup(**handles)
    for n in range(1, limit + 1):
        node.tick_once()
        if node.status != Status.RUNNING:
            return node.status, n
    return node.status, limit


def registered(world):
    assert tick(RegisterDevice(device=DEVICE), world)[0] == Status.SUCCESS


def perceived(world, skill=ON, **kw):
    registered(world)
    status, _ = tick(Perceive(device=DEVICE, skill=skill, fit_basis=True, **kw), world)
    assert status == Status.SUCCESS
    return world["context"].state(DEVICE, skill)


def test_every_node_builds_without_a_robot_and_declares_parameters():
    """Every leaf node can be constructed from its declared parameters alone, with a docstring."""
    for cls in LEAF_NODES:
        required = {p.name: ("x" if p.type is str else 1) for p in cls.parameters if p.required}
        node = cls(**required)
        assert node.name and cls.kind and cls.summary and cls.__doc__
        assert all(p.description for p in cls.parameters)


def test_unknown_parameter_is_a_config_error():
    """A parameter a node does not declare is rejected with a suggestion."""
    with pytest.raises(ConfigError, match="did you mean 'skill'"):
        Act(device=DEVICE, skil=ON)


def test_nav_to_pose_drives_there_over_several_ticks(world):
    """NavToPose runs the navigation motion tick by tick and ends at the pose."""
    status, ticks = tick(NavToPose(pose=[1.0, 2.0, 0.5]), world)
    assert status == Status.SUCCESS and ticks > 1
    assert world["robot"].pose.x == 1.0 and world["robot"].calls_to("navigate_to")


def test_nav_to_device_uses_the_stored_parking_pose(world):
    """NavToDevice reads the parking pose from the store; without the device it is a fault."""
    status, _ = tick(NavToDevice(device=DEVICE), world)
    assert status == Status.FAILURE and "no device" in world["context"].fault
    world["context"] = Context()
    registered(world)
    assert tick(NavToDevice(device=DEVICE), world)[0] == Status.SUCCESS


def test_navigation_failure_is_a_fault_with_the_reason(world):
    """A NavigationError from the robot becomes FAILURE with the reason, recorded as a fault."""
    world["robot"].nav_fails = True
    status, _ = tick(NavToPose(pose=[1.0, 0.0, 0.0]), world)
    assert status == Status.FAILURE and "no path" in world["context"].fault


def test_perceive_samples_candidates_and_fits_the_basis(world):
    """Perceive parks the tool, looks at the hint, captures and projects candidate features."""
    state = perceived(world)
    calls = [c.method for c in world["robot"].calls if c.method in
             ("move_tool_home", "look_at", "capture")]
    assert calls == ["move_tool_home", "look_at", "capture"]
    # the default classifier sees geometry: where each candidate lies relative to the reference
    assert len(state.capture.indices) == 40 and state.capture.features.shape == (40, 3)
    assert state.capture.raw_features.shape[0] == 40
    record = world["store"].skill_record(DEVICE, OFF)
    assert record is not None and record.basis is not None     # shared with the complement


def test_perceive_without_basis_and_with_empty_cloud_fail_clearly(world):
    """No PCA basis, or an empty point cloud, is a fault that says so."""
    registered(world)
    assert tick(Perceive(device=DEVICE, skill=ON), world)[0] == Status.FAILURE
    assert "no PCA basis" in world["context"].fault
    world["context"] = Context()
    world["robot"].empty_cloud = True
    assert tick(Perceive(device=DEVICE, skill=ON, fit_basis=True), world)[0] == Status.FAILURE
    assert "empty point cloud" in world["context"].fault


def test_perceive_reports_a_device_out_of_view(world):
    """A reference far from every cloud point is 'out of view'."""
    registered(world)
    world["robot"].pose = __import__("skills").Pose2D(0.0, 3.0, 0.0)
    assert tick(Perceive(device=DEVICE, skill=ON, fit_basis=True), world)[0] == Status.FAILURE
    assert "out of view" in world["context"].fault


def test_select_point_random_before_a_model_then_active(world):
    """Without both labels SelectPoint picks at random; 'mode' picks nearest the reference."""
    state = perceived(world)
    node = SelectPoint(device=DEVICE, skill=ON, strategy="active")
    assert tick(node, world)[0] == Status.SUCCESS and "no classifier" in node.feedback_message
    assert state.point is not None and state.selected is not None
    tick(SelectPoint(device=DEVICE, skill=ON, strategy="mode"), world)
    d = np.linalg.norm(state.capture.points - state.capture.reference, axis=1)
    assert state.selected == int(np.argmin(d))


def test_act_advances_the_skill_one_tick_at_a_time_and_verify_reads_it(world):
    """Act stays RUNNING while the skill yields, then Verify reports its outcome."""
    state = perceived(world)
    state.point = state.capture.points[0]
    state.selected = 0
    act = Act(device=DEVICE, skill=ON)
    act.setup(**world)
    statuses = []
    for _ in range(10):
        act.tick_once()
        statuses.append(act.status)
        if act.status != Status.RUNNING:
            break
    assert statuses[:3] == [Status.RUNNING] * 3 and statuses[-1] == Status.SUCCESS
    expected = state.point[2] > 1.0
    assert state.outcome.success == expected and state.tries == 1
    assert tick(Verify(device=DEVICE, skill=ON), world)[0] == (
        Status.SUCCESS if expected else Status.FAILURE)


def test_terminating_act_closes_the_skill_and_stops_the_arm(world):
    """Interrupting Act mid-run closes the generator; the skill's finally stops the robot."""
    state = perceived(world)
    state.point, state.selected = state.capture.points[0], 0
    act = Act(device=DEVICE, skill=ON)
    act.setup(**world)
    act.tick_once()
    assert act.status == Status.RUNNING
    stops = world["robot"].stop_calls
    act.stop(Status.INVALID)
    assert world["robot"].stop_calls == stops + 1 and "interrupted" in act.feedback_message
    assert state.outcome is None


def test_a_plugin_that_raises_is_an_ordinary_failure_naming_the_plugin(world):
    """A non-homeskills exception inside a skill is caught at Act: FAILURE naming the plugin
    and the exception, no fault (the tree may go on), no outcome, the arm stopped once."""
    world["registry"] = SkillRegistry.from_classes(scripted_pair(raises=ZeroDivisionError("x")))
    state = perceived(world)
    state.point, state.selected = state.capture.points[0], 0
    stops = world["robot"].stop_calls
    act = Act(device=DEVICE, skill=ON)
    assert tick(act, world)[0] == Status.FAILURE
    assert world["context"].fault is None
    assert act.feedback_message.startswith("skill plugin 'scripted.on'")
    assert "raised ZeroDivisionError: x after 1 tick; nothing recorded" in act.feedback_message
    assert world["robot"].stop_calls == stops + 1
    assert state.outcome is None and state.tries == 0


def test_a_plugin_whose_constructor_raises_fails_without_moving(world):
    """A skill class that raises when created: FAILURE naming it, no motion, no fault."""
    on, off = scripted_pair()

    def broken_init(self, **params):
        raise KeyError("calibration")
    world["registry"] = SkillRegistry.from_classes((type("BrokenOn", (on,), {"__init__": broken_init}), off))
    state = perceived(world)
    state.point, state.selected = state.capture.points[0], 0
    moves = len(world["robot"].motion_calls)
    act = Act(device=DEVICE, skill=ON)
    assert tick(act, world) == (Status.FAILURE, 1)
    assert world["context"].fault is None
    assert "raised KeyError: 'calibration' when created" in act.feedback_message
    assert len(world["robot"].motion_calls) == moves


def test_record_appends_once_and_refits(world):
    """Record commits the example (label, point, frame, origin, tag) and refits the model."""
    state = perceived(world)
    world["context"].tag = "trial-7"
    for i, ok in ((0, True), (1, False)):
        state.selected, state.point = i, state.capture.points[i]
        state.outcome = Outcome(ok, None, "scripted")
        assert tick(Record(device=DEVICE, skill=ON, origin="practice"), world)[0] == Status.SUCCESS
    tick(Record(device=DEVICE, skill=ON), world)          # the same candidate again: no-op
    examples = world["store"].examples(DEVICE, ON)
    assert [e.label for e in examples] == [True, False]
    assert {e.origin for e in examples} == {"practice"} and examples[0].tag == "trial-7"
    assert np.allclose(examples[1].point, state.capture.points[1])
    assert world["models"].get(DEVICE, ON) is not None
    assert tick(Labelled(device=DEVICE, skill=ON), world)[0] == Status.SUCCESS
    assert tick(Labelled(device=DEVICE, skill=OFF), world)[0] == Status.FAILURE


def test_converged_needs_a_model_and_follows_the_stop_rule(world):
    """Converged is FAILURE without a classifier; with one, FAILURE while an untried candidate
    lies closer to the boundary than the support vectors, SUCCESS once every one is labelled."""
    state = perceived(world)
    node = Converged(device=DEVICE, skill=ON)
    assert tick(node, world)[0] == Status.FAILURE
    assert node.feedback_message.startswith("not converged: no classifier yet")
    for i, ok in ((0, True), (1, False)):
        state.selected, state.point = i, state.capture.points[i]
        state.outcome = Outcome(ok, None)
        tick(Record(device=DEVICE, skill=ON), world)
    model = world["models"].get(DEVICE, ON)
    untried = sorted(set(range(len(state.capture.indices))) - state.tried)
    closest = np.abs(model.decision_function(state.capture.features[untried])).min()
    assert closest < model.support_margin()          # the stop rule does not hold on this view
    node = Converged(device=DEVICE, skill=ON)
    assert tick(node, world)[0] == Status.FAILURE
    assert node.feedback_message.startswith("not converged: closest to the boundary")
    state.tried.update(range(len(state.capture.indices)))
    node = Converged(device=DEVICE, skill=ON)
    assert tick(node, world)[0] == Status.SUCCESS
    assert node.feedback_message == "converged: every candidate of this view is labelled"


def test_applicable_and_practice_pose_bookkeeping(world):
    """After ON succeeded, ON is not applicable; poses are chosen round-robin and marked."""
    registered(world)
    world["context"].last_success[DEVICE] = ON
    assert tick(Applicable(device=DEVICE, skill=ON), world)[0] == Status.FAILURE
    assert tick(Applicable(device=DEVICE, skill=OFF), world)[0] == Status.SUCCESS
    chosen = []
    for _ in range(3):
        assert tick(ChoosePracticePose(device=DEVICE), world)[0] == Status.SUCCESS
        chosen.append((world["context"].practice_skill[DEVICE],
                       world["context"].practice_pose[DEVICE][0]))
    assert chosen == [(OFF, 0), (OFF, 1), (OFF, 0)]
    tick(MarkPoseConverged(device=DEVICE, skill=OFF), world)
    assert world["store"].device(DEVICE).converged[OFF] == (True, False)


def test_converged_accepts_a_skill_that_never_failed_after_enough_successes(tmp_path):
    """No classifier can be fit from successes alone; after enough of them the pose is done."""
    from executive.context import Capture, Context
    from executive.nodes import Converged
    from executive.testing import DEVICE, stand_in_handles
    from learning import Example
    handles = stand_in_handles(tmp_path / "s.db")
    try:
        enough = handles["settings"].converged_without_failure
        context = Context(origin="practice")
        context.state(DEVICE, "scripted.off").new_capture(Capture(
            frame=None, cloud=None, reference=np.zeros(3), indices=np.arange(3),
            raw_features=np.zeros((3, 4)), features=np.zeros((3, 8))))
        node = Converged(device=DEVICE, skill="scripted.off")
        node.setup(context=context, **handles)
        statuses = []
        for i in range(enough):
            node.tick_once()
            statuses.append(node.status)
            handles["store"].append(DEVICE, "scripted.off", Example(
                features=np.zeros(4, np.float32), label=True, point=np.zeros(3), frame_id="f"))
        node.tick_once()
        assert set(statuses) == {Status.FAILURE} and node.status == Status.SUCCESS
        assert "no failure" in node.feedback_message
    finally:
        handles["store"].close()


def test_the_tour_looks_for_the_device_near_the_point_the_complement_handed_over(
        world, monkeypatch):
    """A tour capture asks for the device's region around the handed-over point (where an
    open drawer's front now is); practice and execution do not, nor does the tour with
    ``tour_near_handoff`` off. Candidates inside the zone only for the tour and practice, and
    only with ``candidates_in_zone``."""
    import executive.nodes.perceive as perceive_module
    asked = []
    real_look = perceive_module.look
    monkeypatch.setattr(perceive_module, "look",
                        lambda handles, request: asked.append(request) or real_look(handles,
                                                                                   request))
    registered(world)
    handed = np.array([0.5, 0.0, 1.1])
    world["context"].state(DEVICE, ON).handoff = handed
    settings = world["settings"]
    runs = [("tour", True, False), ("practice", True, False), ("runtime", True, True),
            ("tour", False, True)]
    for purpose, near_handoff, in_zone in runs:
        settings.tour_near_handoff, settings.candidates_in_zone = near_handoff, in_zone
        node = Perceive(device=DEVICE, skill=ON, fit_basis=True, purpose=purpose)
        assert tick(node, world)[0] == Status.SUCCESS
    tour, practice, runtime, tour_off = asked
    assert tour.on_device and np.array_equal(tour.device_near, handed)
    assert practice.device_near is None and runtime.device_near is None
    assert tour_off.on_device and tour_off.device_near is None
    assert [r.in_zone for r in asked] == [False, False, False, True]


def test_act_keeps_the_tool_in_the_safe_zone_moved_as_the_capture_says(world):
    """The zone Act hands the skill is the home's, moved by the capture's ``zone_offset`` (the
    base's localization error the device showed): a target outside the home's zone but inside
    the moved one is acted on, and the same target is refused without the offset."""
    from skills.zone import SafeZone
    state = perceived(world)
    state.point, state.selected = state.capture.points[0], 0
    world["home"].devices[DEVICE].safe_zone = SafeZone(
        tuple(state.point + np.array([0.0, 0.1, 0.0])), (0.05, 0.05, 0.05))
    outcomes = {}
    for offset in (None, np.array([0.0, -0.1, 0.0])):
        state.capture.zone_offset = offset
        status, _ = tick(Act(device=DEVICE, skill=ON), world)
        assert status == Status.SUCCESS
        outcomes[offset is None] = state.outcome
    assert outcomes[True].refused and "outside the device's safe zone" in outcomes[True].reason
    assert not outcomes[False].refused


def test_select_point_after_a_runtime_miss_keeps_to_where_it_has_worked(world):
    """Execution ('mode', context origin 'runtime'): once the skill's runtime labels hold a
    failure, SelectPoint takes a predicted success within `working_radius` of the runtime
    success no later failure contradicted, not the plain deepest point; practice (origin
    'practice') and `follow_working=0` keep the plain deepest point."""
    import dataclasses
    from learning import Example
    state = perceived(world)
    capture = state.capture
    store, located = world["store"], capture.located
    geometry = capture.geometry
    assert located is not None and geometry is not None

    def label(i, success, origin):
        store.append(DEVICE, ON, Example(capture.raw_features[i], success, capture.points[i],
                                         origin=origin, reference=located))

    for i in range(len(geometry)):           # practice: the scripted skill works above 1 m
        label(i, bool(capture.points[i][2] > 1.0), "practice")
    plain = SelectPoint(device=DEVICE, skill=ON, strategy="mode")
    assert tick(plain, world)[0] == Status.SUCCESS
    deepest = state.selected
    decision = world["models"].get(DEVICE, ON).decision_function(capture.features)
    # a runtime success at a predicted success 2 cm or more from the deepest point, then a miss
    far = [i for i in np.argsort(-decision) if decision[i] > 0.5 and
           np.linalg.norm(geometry[i] - geometry[deepest]) > 0.02]
    assert far, "the scripted view has predicted successes away from its deepest point"
    worked = int(far[0])
    label(worked, True, "runtime")
    label(deepest, False, "runtime")
    world["context"].origin = "runtime"
    node = SelectPoint(device=DEVICE, skill=ON, strategy="mode")
    assert tick(node, world)[0] == Status.SUCCESS
    assert np.linalg.norm(geometry[state.selected] - geometry[worked]) <= 0.01
    assert "where it has worked since it last failed" in state.choice_reason
    world["context"].origin = "practice"
    assert tick(SelectPoint(device=DEVICE, skill=ON, strategy="mode"), world)[0] == \
        Status.SUCCESS
    assert "worked since" not in state.choice_reason
    world["context"].origin = "runtime"
    world["settings"] = dataclasses.replace(world["settings"], follow_working=0)
    assert tick(SelectPoint(device=DEVICE, skill=ON, strategy="mode"), world)[0] == \
        Status.SUCCESS
    assert "worked since" not in state.choice_reason
