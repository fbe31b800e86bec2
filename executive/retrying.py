"""Retry after failure: one labelled try, what follows a failed one, the belief check.

The execution half of the paper's algorithm as subtree builders (``executive.subtrees``
composes them into ``operate``, the tour and practice): act, record and verify; after a failure
drive again when the safety limits stopped the try or its capture did not locate the device,
try the complement once when the try moved the device, and after every try failed check
whether the device was already where the skill leads.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import py_trees
from py_trees.behaviours import Failure
from py_trees.composites import Selector, Sequence as Seq
from py_trees.decorators import FailureIsSuccess, Inverter, Retry

from executive.nodes import Act, NavToDevice, Perceive, Record, SelectPoint, Verify
from executive.nodes.armcheck import CheckArm
from executive.nodes.conditions import (FarFromBelief, MovedTheDevice, NewStopWhenMoved,
                                        NotLocated, ResolveBelief, StoppedBySafety,
                                        WrongStateSuspected)

if TYPE_CHECKING:
    from executive.subtrees import BuildEnv

__all__ = ["attempt", "good_stop", "retry_after_failure", "complement_check", "check_belief",
           "retry_with_belief_check", "BELIEF_STREAK", "BELIEF_CHECK_TRIES",
           "MOVED_CHECK_STOPS", "GOOD_STOP_DRIVES"]


def attempt(device: str, skill: str, strategy: str, origin: str = "",
            when_converged: str = "fail", params: dict | None = None) -> Seq:
    """select → act → record → verify: one labelled execution (``params``: the skill's)."""
    return Seq(f"attempt {skill}", memory=True, children=[
        SelectPoint(device=device, skill=skill, strategy=strategy, when_converged=when_converged),
        Act(device=device, skill=skill, params=dict(params or {})),
        Record(device=device, skill=skill, origin=origin),
        Verify(device=device, skill=skill)])


GOOD_STOP_DRIVES = 3
"""Drives again, at most, for a stop that left the device far from where the pose belief put
it (``repark_shift``); after them the try is made from the last stop."""


def good_stop(device: str, skill: str, drives: int = GOOD_STOP_DRIVES,
              if_unseen: str = "failure") -> FailureIsSuccess:
    """After a capture for ``skill``: while it located the device farther than the settings'
    ``repark_shift`` from where the pose belief put it, or did not locate it, drive to the
    device again and capture afresh — at most ``drives`` times; SUCCESS (with the setting off
    it does nothing). No try is spent: the arm has not moved. A capture from a new stop that
    does not show the device means driving again; ``if_unseen`` says what the last one does:
    ``"failure"`` keeps the capture before it for the tries, as the fresh look after a
    stopped try does (taken from another stop; the zone still guards every motion), a
    ``"fault"`` stops the run."""
    def near():
        return Inverter("near enough", FarFromBelief(device=device, skill=skill))

    def again(k: int):
        last = k == drives
        return Seq(f"drive again ({k} of {drives})", memory=True, children=[
            NavToDevice(device=device),
            Perceive(device=device, skill=skill, purpose="runtime",
                     if_unseen=if_unseen if last else "failure"),
            *([] if last else [near()])])          # the last stop is taken as it is
    return FailureIsSuccess(f"a stop near where the belief puts {device}", Selector(
        "near enough, else drive again", memory=True,
        children=[near(), *(again(k) for k in range(1, drives + 1))]))


def retry_after_failure(device: str, skill: str, tries: int, strategy: str = "mode",
                        origin: str = "", when_converged: str = "closest",
                        params: dict | None = None, repark: bool = False,
                        env: BuildEnv | None = None, check_arm: bool = False) -> Retry:
    """Act; on failure the negative is recorded and the classifier refit, and the next point is
    chosen from the same capture — up to ``tries`` executions. SUCCESS on the first success.

    With ``repark``, a try that the safety limits refused or cut (the safe zone and the reach
    are placed by where the base believes it stands) makes the robot drive to the device again
    and capture afresh before the next try, when the settings' ``repark_when_stopped`` is on:
    the base stops with another error — and so does a try that failed from a capture in which
    the device was not located (``repark_when_unlocated``). With ``env``, a try that failed but
    moved the device (a push that stayed in contact for centimetres) is followed, when the
    settings' ``look_again_when_moved`` is on, by :func:`complement_check` — the complement
    once, from a fresh capture: did the push shut the drawer after all? — and by a fresh capture
    for the next try whatever the check found: the same capture shows the device where it no
    longer is.
    With both, that look is taken from a new stop (``repark_when_moved``), and a complement the
    safety limits refused is tried again from a new stop, up to ``MOVED_CHECK_STOPS`` stops in
    all: the refusal says nothing about the device.
    With ``check_arm``, every failed try is followed by :class:`~executive.nodes.armcheck.CheckArm`
    (with the settings' ``arm_check`` on): the tool held in front of the device, where the
    camera sees it, and the arm's calibration corrected when it is off."""
    one = attempt(device, skill, strategy, origin, when_converged, params)
    if not repark and env is None and not check_arm:
        return Retry(f"retry {skill} (≤{tries} tries)", one, num_failures=tries)

    def drive_again():   # before any capture: a new one forgets the try's outcome
        why = Selector("stopped, or it moved the device", memory=True, children=[
            StoppedBySafety(device=device, skill=skill),
            NewStopWhenMoved(device=device, skill=skill)])
        return FailureIsSuccess("drive again, if the safety limits stopped it or it moved the "
                                "device", Seq("from a new stop", memory=True,
                                              children=[why, NavToDevice(device=device)]))

    def fresh_look():
        # a push the guard cut may have left the drawer nearly shut, where the close's prior
        # finds nothing: an ordinary failure, and the next tries use the earlier capture
        # (taken from the earlier stop, showing the device where it was; the zone still
        # guards every motion)
        return Perceive(device=device, skill=skill, purpose="runtime", if_unseen="failure")

    def the_complement():
        return complement_check(env, device, skill, origin=origin, if_unseen="failure")

    def complement_from_a_new_stop(stop: int):
        # the zone and the reach that refused the complement are placed by the pose belief
        # too: a drawer the push shut has its handle where a badly placed zone may leave out
        return Seq(f"the complement from a new stop ({stop} of {MOVED_CHECK_STOPS}), if the "
                   "safety limits stopped it",
                   memory=True, children=[
                       StoppedBySafety(device=device, skill=env.complement(device, skill)),
                       NavToDevice(device=device), *the_complement()])

    ways = []
    if env is not None:
        more_stops = range(2, MOVED_CHECK_STOPS + 1) if repark else ()
        ways.append(Seq("if the try moved the device: where is it now?", memory=True, children=[
            MovedTheDevice(device=device, skill=skill),
            *([drive_again()] if repark else []),
            FailureIsSuccess("looked", Selector(
                "the complement once, else a fresh look", memory=True, children=[
                    Seq("the complement once", memory=True, children=the_complement()),
                    *(complement_from_a_new_stop(k) for k in more_stops),
                    fresh_look()]))]))
    if repark:
        ways.append(Seq("from a new stop, if the safety limits stopped it", memory=True,
                        children=[StoppedBySafety(device=device, skill=skill),
                                  NavToDevice(device=device), fresh_look(),
                                  good_stop(device, skill)]))
        ways.append(Seq("from a new stop, if the capture did not locate the device",
                        memory=True, children=[NotLocated(device=device, skill=skill),
                                               NavToDevice(device=device), fresh_look(),
                                               good_stop(device, skill)]))
    after = [CheckArm(device=device, skill=skill)] if check_arm else []
    if ways:
        after.append(FailureIsSuccess("seen why", Selector("why?", memory=True, children=ways)))
    one = Selector(f"{skill}, else see why", memory=True, children=[
        one, Seq("after the failed try", memory=True, children=[
            *after, Failure(name="tried again next")])])
    return Retry(f"retry {skill} (≤{tries} tries)", one, num_failures=tries)


MOVED_CHECK_STOPS = 3
"""Stops from which, after a try that moved the device, the complement is tried while the
safety limits refuse it (with ``repark_when_stopped``): a push that shut a drawer but was cut
by a zone the pose belief misplaced leaves the shut handle outside that zone too, and the
close's own look then finds no open front — every later try would push air."""

BELIEF_STREAK = (3, 6)
"""Failures in a row of a skill that has succeeded before after which practice checks whether
the device is in the state the robot believes: at least 3, at most 6 — as many as the skill's
own success rate makes unlikely (executive.nodes.conditions.suspicious_streak)."""
BELIEF_CHECK_TRIES = 1
"""Executions of the complement (at its best point) in one such check."""


def complement_check(env: BuildEnv, device: str, skill: str, purpose: str = "runtime",
                     origin: str = "", if_unseen: str = "fault"
                     ) -> list[py_trees.behaviour.Behaviour]:
    """The nodes that find out, after ``skill`` failed, whether the device is already where
    ``skill`` leads: the complement once at its best point from a fresh capture. It succeeded:
    the failures of ``skill`` since its last success are marked wrong_state (kept, never
    trained on), the belief is the complement's success, ``skill`` gets a fresh capture —
    SUCCESS. Otherwise FAILURE, with the check's own failures marked wrong_state; a capture
    that does not show the device where the complement would find it (a drawer believed open:
    no shut front where the open's prior looks) is such a FAILURE too, not a fault.
    ``if_unseen``: what the last capture (for ``skill``) does when it cannot see the device."""
    comp = env.complement(device, skill)
    return [
        Perceive(device=device, skill=comp, purpose="runtime", if_unseen="failure"),
        FailureIsSuccess(f"{comp} tried", Retry(
            f"try {comp} (≤{BELIEF_CHECK_TRIES})", attempt(device, comp, "mode", origin),
            num_failures=BELIEF_CHECK_TRIES)),
        ResolveBelief(device=device, skill=skill),
        Perceive(device=device, skill=skill, purpose=purpose, if_unseen=if_unseen)]


def check_belief(env: BuildEnv, device: str, skill: str,
                 streak: tuple[int, int] = BELIEF_STREAK, purpose: str = "runtime",
                 origin: str = "", before_success: bool = False) -> Seq:
    """After ``skill`` failed: is the device already where ``skill`` leads (a person flipped the
    switch, a crash rolled the home back)? When the failure streak suggests so,
    :func:`complement_check`: SUCCESS when the device was in the other state (``skill`` has a
    fresh capture), FAILURE otherwise."""
    return Seq(f"check the belief about {device}", memory=True, children=[
        WrongStateSuspected(device=device, skill=skill, streak=streak[0], most=streak[1],
                            before_success=before_success),
        *complement_check(env, device, skill, purpose=purpose, origin=origin)])


def retry_with_belief_check(env: BuildEnv, device: str, skill: str, tries: int,
                            strategy: str = "mode", origin: str = "", purpose: str = "runtime",
                            params: dict | None = None, repark: bool = False,
                            check_when_moved: bool = False, check_arm: bool = False
                            ) -> Selector:
    """:func:`retry_after_failure`; when every try failed, :func:`check_belief` and, if the
    device was in the other state, ``tries`` more from a fresh capture. ``repark``,
    ``check_arm`` and ``check_when_moved`` (the complement once after a try that moved the
    device) as there."""
    moved = env if check_when_moved else None
    return Selector(f"{skill}, else check the belief", memory=True, children=[
        retry_after_failure(device, skill, tries, strategy, origin, params=params,
                            repark=repark, env=moved, check_arm=check_arm),
        Seq(f"belief corrected: {skill} again", memory=True, children=[
            check_belief(env, device, skill, streak=(1, 1), purpose=purpose, origin=origin),
            retry_after_failure(device, skill, tries, strategy, origin, params=params,
                                repark=repark, env=moved, check_arm=check_arm)])])
