"""The paper's algorithm as composed subtrees, each usable as one named node in YAML.

Every builder takes the validated parameters and a :class:`BuildEnv` (the home and the skill
registry, to resolve a device's skill pair) and returns a plain py_trees subtree built from the
leaf nodes, so ``show`` draws the whole algorithm and a trace names every step. The retry and
belief-check builders live in :mod:`executive.retrying` and are importable from here too.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Sequence

import py_trees
from py_trees.composites import Selector, Sequence as Seq
from py_trees.behaviours import Failure
from py_trees.decorators import FailureIsSuccess, Inverter, Repeat, Retry

from executive.nodes import (Act, AllPosesConverged, AlreadyDone, Applicable, ChoosePracticePose,
                             Converged, Labelled, MarkPoseConverged, NavToDevice, NavToPose, Perceive,
                             Practising, Record, RegisterDevice, SelectPoint, Verify)
from executive.nodes.conditions import FailingInARow, RefusedInARow, WithinLabels
from executive.nodes.runlog import LogRun
from executive.retrying import (BELIEF_CHECK_TRIES, BELIEF_STREAK, attempt, check_belief,
                                complement_check, good_stop, retry_after_failure,
                                retry_with_belief_check)
from executive.nodes.select import LEARNING_STRATEGIES, STRATEGIES
from homeskills.errors import ConfigError
from skills.params import REQUIRED, Param, did_you_mean

__all__ = ["BuildEnv", "Subtree", "SUBTREES", "attempt", "retry_after_failure",
           "complement_check", "check_belief", "retry_with_belief_check", "BELIEF_STREAK",
           "BELIEF_CHECK_TRIES", "complementary_swap", "label_loop", "practice_visit", "training",
           "tour", "operate"]


@dataclass
class BuildEnv:
    """What builders may consult: the home (devices, tour) and the skill registry."""

    home: Any = None
    registry: Any = None

    def pair(self, device: str) -> tuple[str, str]:
        """The (B, B*) skill pair the home's tour names for ``device``."""
        stops = {stop.device: stop for stop in (self.home.tour if self.home else [])}
        if device not in stops:
            raise ConfigError(f"device '{device}' is not on the home tour"
                              f"{did_you_mean(device, stops)}")
        return tuple(stops[device].skills)

    def complement(self, device: str, skill: str) -> str:
        if self.registry is not None and skill in self.registry:
            return self.registry.get(skill).complement
        first, second = self.pair(device)
        return second if skill == first else first


def _ok(name: str) -> py_trees.behaviour.Behaviour:
    return py_trees.behaviours.Success(name=name)


def complementary_swap(env: BuildEnv, device: str, skill: str, tries: int = 10,
                       origin: str = "", purpose: str = "practice") -> Seq:
    """After ``skill`` succeeded: practise its complement around the handed-over next_point
    (a fresh capture, active learning) until its first success, at most ``tries`` executions."""
    comp = env.complement(device, skill)
    return Seq(f"swap to {comp}", memory=True, children=[
        Perceive(device=device, skill=comp, reference="handoff", purpose=purpose),
        retry_after_failure(device, comp, tries, strategy="active", origin=origin,
                            when_converged="mode")])


def _label_once(env: BuildEnv, device: str, skill: str, strategy: str, origin: str,
                swap_tries: int, purpose: str) -> Seq:
    return Seq(f"label {skill}", memory=True, children=[
        SelectPoint(device=device, skill=skill, strategy=strategy),
        Act(device=device, skill=skill),
        Record(device=device, skill=skill, origin=origin),
        Selector("swap on success", memory=True, children=[
            Seq("on failure", memory=True, children=[
                Inverter("failed?", Verify(device=device, skill=skill)),
                Selector("belief", memory=True, children=[
                    check_belief(env, device, skill, purpose=purpose, origin=origin),
                    _ok("belief kept")])]),
            complementary_swap(env, device, skill, swap_tries, origin, purpose)])])


def label_loop(env: BuildEnv, device: str, skill: str, labels: int = 6,
               swap_tries: int = 10) -> Selector:
    """Label at most ``labels`` candidates of this view (pick → act → record → swap on success);
    stopping early because the learner converged is a success too."""
    return Selector(f"label ≤{labels} or converge", memory=True, children=[
        Repeat(f"≤{labels} labels", _label_once(env, device, skill, "active", "practice",
                                                 swap_tries, "practice"), num_success=labels),
        Converged(device=device, skill=skill)])


def _practise_skill(env: BuildEnv, device: str, skill: str, labels: int, swap_tries: int) -> Seq:
    comp = env.complement(device, skill)
    return Seq(f"practise {skill}", memory=True, children=[
        Practising(device=device, skill=skill),
        Selector(f"device ready for {skill}", memory=True, children=[
            Applicable(device=device, skill=skill),
            Seq(f"reset with {comp}", memory=True, children=[
                Perceive(device=device, skill=comp, purpose="runtime"),
                retry_with_belief_check(env, device, comp, 5, "mode", "practice")])]),
        Perceive(device=device, skill=skill, purpose="practice"),
        Selector("converged on arrival?", memory=True, children=[
            Seq("pose done", memory=True, children=[
                Converged(device=device, skill=skill),
                MarkPoseConverged(device=device, skill=skill)]),
            label_loop(env, device, skill, labels, swap_tries)])])


def _visit_body(env: BuildEnv, device: str, labels: int, swap_tries: int) -> list:
    first, second = env.pair(device)
    return [NavToPose(device=device),
            NavToDevice(device=device),
            Selector("skill of this visit", memory=True, children=[
                _practise_skill(env, device, first, labels, swap_tries),
                _practise_skill(env, device, second, labels, swap_tries)])]


def practice_visit(env: BuildEnv, device: str, labels: int = 6, swap_tries: int = 10) -> Seq:
    """Choose a not-converged practice pose, drive there and back to the device, perceive; if
    the learner has converged on arrival, mark the pose; else label up to ``labels``."""
    return Seq(f"practice visit {device}", memory=True, children=[
        ChoosePracticePose(device=device), *_visit_body(env, device, labels, swap_tries)])


def training(env: BuildEnv, device: str, max_visits: int = 100, labels: int = 6,
             swap_tries: int = 10) -> Seq:
    """Practice visits, round-robin over the poses not yet converged, until all are (SUCCESS)
    or ``max_visits`` visits were made (FAILURE: run it again to continue). A visit that ends
    in an ordinary failure does not end training; a fault stops the whole run."""
    round_ = Seq(f"visit round {device}", memory=True, children=[
        ChoosePracticePose(device=device),
        Selector("visit", memory=True, children=[
            Seq(f"practice visit {device}", memory=True,
                children=_visit_body(env, device, labels, swap_tries)),
            _ok("visit ended early")])])
    return Seq(f"training {device}", memory=True, children=[
        Selector(f"≤{max_visits} visits", memory=True, children=[
            Repeat(f"visits {device}", round_, num_success=max_visits),
            _ok("stopped visiting")]),
        AllPosesConverged(device=device)])


TOUR_BELIEF_STREAK = 5
"""Failures in a row of the tour's complement after which the first skill is tried once."""
TOUR_LOOKS = 3
"""Stops the tour drives to, at most, until its first capture shows the device."""
TOUR_REPARK_STREAK = 20
"""Failures in a row of the tour's complement — or targets refused in a row — after which the
robot drives to the parking pose again: the base stops somewhere else each time, and one bad
stop must not spoil the tour."""


def tour(env: BuildEnv, device: str, max_attempts: int = 100, sigma: float = 0.04,
         strategy: str = "explore", swap_tries: int = 100, max_labels: int = 300) -> Seq:
    """Initialization: store the device, drive to its parking pose, capture, fit the PCA basis
    there, sample around the pointer hint (σ = ``sigma``) and run the pair at candidates picked
    by ``strategy`` ('explore': away from the points tried; the paper: 'random') until the
    first skill has a success and a failure and its complement a success (FAILURE after
    ``max_attempts``). After each failure of the complement the device is captured again (a
    failed try may have moved it: a push stopped half-way), and after every
    :data:`TOUR_BELIEF_STREAK` failures in a row the first skill is tried once at its best
    point, as practice's belief check does: a push that shut the drawer although it failed
    leaves the complement nothing to do until the drawer is open again; on a switch already up
    the try fails and is marked wrong_state (never trained on), and the complement goes on.
    After ``swap_tries`` failures in a row (or a capture of the complement that failed) the next
    attempt goes on with the complement while the first skill's success is the last one. The
    complement's failures are recorded when they happen; some complements hardly ever fail near
    the hint (an open drawer closes wherever it is pushed), and waiting for one would never end.
    After every :data:`TOUR_REPARK_STREAK` failures of the complement in a row, or as many
    targets refused in a row (the safe zone, placed by the pose belief, may miss the device from
    one stop), the robot drives to the parking pose again (a stop from which the arm cannot get
    around the open drawer is not the device's fault either), and a device with ``max_labels``
    labels stops the tour with a fault that says so: every label is an arm motion.

    A first capture that does not show the device (the base stopped too far off) is taken
    again from a new stop, up to :data:`TOUR_LOOKS` stops; no landmark or basis comes from it.

    Both skills sample on the device's region (the settings' ``tour_on_device``) found around
    the located reference — around the point the other skill handed over when that region lies
    outside the safe zone (``tour_near_handoff``: an open drawer's landmark can be the cabinet
    top above it); the paper samples both around the user's hint."""
    first, second = env.pair(device)
    def swap() -> Seq:
        return Seq(f"swap to {second}", memory=True, children=[
            Perceive(device=device, skill=second, reference="device", sigma=sigma,
                     purpose="tour"),
            Retry(f"retry {second} (≤{swap_tries} tries)", Selector(
                f"{second}, else look again", memory=True, children=[
                    attempt(device, second, strategy, "tour"),
                    # a push stopped half-way may have shut the drawer: every
                    # TOUR_BELIEF_STREAK failures in a row, the first skill is tried once
                    # (its failure marked wrong_state, never trained on)
                    Seq(f"{first} once, if {second} keeps failing", memory=True, children=[
                        FailureIsSuccess(f"{first} tried", check_belief(
                            env, device, second, streak=(TOUR_BELIEF_STREAK,) * 2,
                            purpose="tour", origin="tour", before_success=True)),
                        Failure(name="belief checked")]),
                    # a failed try may have moved the device (a push stopped half-way):
                    # the next one starts from a fresh capture, not a stale one
                    Seq("look again", memory=True, children=[
                        WithinLabels(device=device, most=max_labels),
                        FailureIsSuccess("park again after a streak", Seq(
                            "streak of failures: park again", memory=True, children=[
                                Selector("failing or refused in a row?", memory=True,
                                         children=[
                                    FailingInARow(device=device, skill=second,
                                                  every=TOUR_REPARK_STREAK),
                                    RefusedInARow(device=device, every=TOUR_REPARK_STREAK)]),
                                NavToDevice(device=device)])),
                        Perceive(device=device, skill=second, reference="device",
                                 sigma=sigma, purpose="tour"),
                        Failure(name="tried from a fresh capture next")])]),
                  num_failures=min(swap_tries, max_attempts))])

    one = Seq(f"tour attempt {first}", memory=True, children=[
        WithinLabels(device=device, most=max_labels),
        FailureIsSuccess("park again after refusals", Seq(
            "refused in a row: park again", memory=True, children=[
                RefusedInARow(device=device, every=TOUR_REPARK_STREAK),
                NavToDevice(device=device),
                Perceive(device=device, skill=first, sigma=sigma, purpose="tour",
                         if_unseen="failure")])),
        Selector(f"{first}, unless it succeeded last", memory=True, children=[
            Seq(f"{first} and swap on success", memory=True, children=[
                Applicable(device=device, skill=first),
                SelectPoint(device=device, skill=first, strategy=strategy),
                Act(device=device, skill=first),
                Record(device=device, skill=first, origin="tour"),
                Selector("swap on success", memory=True, children=[
                    Inverter("failed?", Verify(device=device, skill=first)),
                    swap()])]),
            # the first skill's success left the device where the complement starts (its
            # swap ran out of tries, or a capture failed): go on with the complement — the
            # first skill cannot succeed on a drawer that is already open
            swap()]),
        Labelled(device=device, skill=first),
        Labelled(device=device, skill=second, negatives=0)])

    def first_look(unseen: str) -> Seq:
        return Seq("drive and look", memory=True, children=[
            NavToDevice(device=device),
            Perceive(device=device, skill=first, sigma=sigma, fit_basis=True, purpose="tour",
                     if_unseen=unseen)])

    # a stop from which the camera does not see the device (a base that localizes badly) is
    # not the device's fault: drive again, up to TOUR_LOOKS stops, the last one's miss a fault
    return Seq(f"tour {device}", memory=True, children=[
        RegisterDevice(device=device),
        Selector(f"seen within {TOUR_LOOKS} stops", memory=True, children=[
            *(first_look("failure") for _ in range(TOUR_LOOKS - 1)), first_look("fault")]),
        Retry(f"until both labels (≤{max_attempts})", one, num_failures=max_attempts)])


def operate(env: BuildEnv, device: str, skill: str, tries: int = 3,
            strategy: str = "mode", skip_if_done: bool = True,
            params: dict | None = None) -> py_trees.behaviour.Behaviour:
    """Execution with retry: drive to the device, capture, act at the best point; on failure
    record the negative, refit and reselect from the same capture, up to ``tries``. ``params``
    are the skill's own parameters (a skill plugin's declared ``parameters``).

    With ``skip_if_done`` nothing moves when the skill's own last success on the device already
    left it in the end state (the light is already off): acting would only fail and teach the
    learner a wrong negative. A try that the safety limits refused or cut is followed by a
    drive to the device and a fresh capture (``repark_when_stopped``: the zone and the reach
    are placed by where the base believes it stands); a try that failed but moved the device is
    followed by its complement once from a fresh capture, to learn which state it is in, and a
    fresh capture (``look_again_when_moved``). With the settings' ``repark_shift`` a stop that
    left the device farther than that from where the pose belief put it is driven again before
    a try (:func:`~executive.retrying.good_stop`). When every try failed, the belief about the
    device is checked (:func:`retry_with_belief_check`). After every failed try the arm's
    calibration is checked by the camera (the settings' ``arm_check``). Every operation writes
    one run record to the store."""
    act = Seq(f"operate {device}: {skill}", memory=True, children=[
        NavToDevice(device=device),
        Perceive(device=device, skill=skill, purpose="runtime"),
        good_stop(device, skill),
        retry_with_belief_check(env, device, skill, tries, strategy, params=params,
                                repark=True, check_when_moved=True, check_arm=True)])
    if skip_if_done:
        act = Selector(f"{skill} on {device} unless done", memory=True, children=[
            AlreadyDone(device=device, skill=skill), act])
    return LogRun(act, device=device, skill=skill)


@dataclass(frozen=True)
class Subtree:
    """A named, parametrised subtree usable as one node in a YAML tree."""

    kind: str
    summary: str
    parameters: Sequence[Param]
    build: Callable[..., py_trees.behaviour.Behaviour]
    needs_skill: bool = False


_DEVICE = Param("device", str, REQUIRED, "device name, as in the home file")
_SKILL = Param("skill", str, REQUIRED, "skill to run (must be usable on the device)")

_PARAMS = Param("params", dict, {}, "parameters given to the skill (its declared parameters; "
                "see `python -m skills show SKILL`)")
_TRIES = Param("tries", int, 3, "executions at most", low=1, high=50)
_STRATEGY = Param("strategy", str, "mode", "point choice", choices=STRATEGIES)
_LABELS = Param("labels", int, 6, "labels per visit at most", low=1, high=100)
_SWAP_TRIES = Param("swap_tries", int, 10, "complement executions at most after a success",
                    low=1, high=100)

# Each subtree is a module attribute so that an entry point of 'homeskills.nodes' can name it:
# pyproject.toml registers the built-ins there, exactly as a plugin package would.
OPERATE = Subtree(
    "operate", "Drive to the device, perceive, act at the best point; retry after failure from "
    "the same capture, learning from every outcome.",
    (_DEVICE, _SKILL, _TRIES, _STRATEGY,
     Param("skip_if_done", bool, True, "do nothing when the skill's own last success already "
           "left the device in its end state"), _PARAMS),
    lambda env, **c: operate(env, **c), needs_skill=True)
RETRY_AFTER_FAILURE = Subtree(
    "retry_after_failure", "Act on the current capture; on failure record, refit, reselect "
    "from the same capture, up to N tries.",
    (_DEVICE, _SKILL, _TRIES, _STRATEGY, _PARAMS),
    lambda env, **c: retry_after_failure(**c), needs_skill=True)
COMPLEMENTARY_SWAP = Subtree(
    "complementary_swap", "After the skill succeeded, practise its complement around the "
    "handed-over point until its first success.",
    (_DEVICE, _SKILL, Param("tries", int, 10, "complement executions at most", low=1,
                            high=100)),
    lambda env, **c: complementary_swap(env, **c), needs_skill=True)
PRACTICE_VISIT = Subtree(
    "practice_visit", "One practice visit: a not-converged practice pose, back to the device, "
    "perceive, label ≤ N or mark the pose converged.",
    (_DEVICE, _LABELS, _SWAP_TRIES),
    lambda env, **c: practice_visit(env, **c))
TRAINING = Subtree(
    "training", "Practice visits round-robin over the not-converged poses until all have "
    "converged (or max_visits).",
    (_DEVICE, Param("max_visits", int, 100, "safety cap on visits", low=1, high=100000),
     _LABELS, _SWAP_TRIES),
    lambda env, **c: training(env, **c))
TOUR = Subtree(
    "tour", "Home-tour initialization of one device: store it, fit the PCA basis, run the pair "
    "until each skill has a success and a failure.",
    (_DEVICE, Param("max_attempts", int, 100, "attempts before giving up", low=1, high=1000),
     Param("sigma", float, 0.04, "σ (m) of the spherical prior around the hint", low=0.001,
           high=0.5),
     Param("strategy", str, "explore", "how the tour picks its tries (the paper: random; any "
           "registered query strategy)", choices=LEARNING_STRATEGIES),
     Param("swap_tries", int, 100, "complement executions in a row before the attempt ends "
           "(the next one goes on with the complement)", low=1, high=1000),
     Param("max_labels", int, 300, "labels of the device that stop the tour with a fault",
           low=1, high=100000)),
    lambda env, **c: tour(env, **c))

SUBTREES: dict[str, Subtree] = {s.kind: s for s in (
    OPERATE, RETRY_AFTER_FAILURE, COMPLEMENTARY_SWAP, PRACTICE_VISIT, TRAINING, TOUR)}
"""The built-in subtrees by YAML name (the loader reads them through ``homeskills.nodes``)."""
