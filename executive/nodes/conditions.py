"""Questions a tree asks: has the learner converged, has a skill both labels, may it run now,
is the robot wrong about the state of a device."""
from __future__ import annotations

import math

import numpy as np

from executive.nodes.base import ExecutiveNode, Status
from skills.params import REQUIRED, Param

__all__ = ["Converged", "Labelled", "Applicable", "AllPosesConverged", "WrongStateSuspected",
           "ResolveBelief", "FailingInARow", "RefusedInARow", "StoppedBySafety", "MovedTheDevice",
           "NewStopWhenMoved", "NotLocated", "FarFromBelief", "WithinLabels",
           "last_success", "suspicious_streak"]


def last_success(store, context, device: str) -> str | None:
    """The skill that last succeeded on ``device``: this run's knowledge, else the store's."""
    if device in context.last_success:
        return context.last_success[device]
    return store.last_success(device, store.device(device).skills)


class Converged(ExecutiveNode):
    """SUCCESS when, on the current capture, no untried candidate is closer to the boundary
    than the support vectors (Schohn & Cohn's stop rule); FAILURE otherwise."""

    kind = "converged"
    summary = "SUCCESS if the skill's learner has converged on the current view."
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill whose learner is asked"),
    )

    def step(self) -> Status:
        device, skill = self.config["device"], self.config["skill"]
        state = self.context.state(device, skill)
        if state.capture is None or state.capture.features is None:
            return self.fail(f"no view of '{device}' to judge convergence on")
        model = self.models.get(device, skill)
        if model is None:
            neg, pos = self.store.counts(device, skill)
            enough = self.handles["settings"].converged_without_failure
            if neg == 0 and pos >= enough:
                state.converged = True
                return self.succeed(f"converged: {pos} successes and no failure — nothing to "
                                    f"tell apart")
            return self.fail("not converged: no classifier yet (needs a success and a failure)")
        untried = np.array([i for i in range(len(state.capture.indices))
                            if i not in state.tried], dtype=int)
        if not untried.size:
            return self.succeed("converged: every candidate of this view is labelled")
        from executive.querying import borrows, build_query, make_strategy, widens
        query = build_query(self.handles, device, skill, state.capture, untried)
        borrowed = borrows(self.handles, device, skill)
        pick = make_strategy("active", self.handles["settings"], self.handles, borrowed=borrowed,
                             widen=widens(self.handles, device, skill, borrowed)).select(query)
        if pick.index is None and pick.converged:
            state.converged = True
            return self.succeed(f"converged: {pick.reason}")
        return self.fail(f"not converged: {pick.reason}")


class Labelled(ExecutiveNode):
    """SUCCESS when the store holds at least the given numbers of positives and negatives."""

    kind = "labelled"
    summary = "SUCCESS if the skill has at least this many positive and negative examples."
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill whose examples are counted"),
        Param("positives", int, 1, "positives needed", low=0),
        Param("negatives", int, 1, "negatives needed", low=0),
    )

    def step(self) -> Status:
        neg, pos = self.store.counts(self.config["device"], self.config["skill"])
        text = f"{self.config['skill']}: {pos} positive, {neg} negative"
        if pos >= self.config["positives"] and neg >= self.config["negatives"]:
            return self.succeed(text)
        return self.fail(text)


class FailingInARow(ExecutiveNode):
    """SUCCESS when the skill's newest examples on the device end in a run of failures (of any
    status: a failure a belief check marked wrong_state was an arm motion that failed too)
    whose length is a non-zero multiple of ``every``: time to change something, e.g. drive to
    the parking pose again (the base stops somewhere else each time it drives)."""

    kind = "failing_in_a_row"
    summary = "SUCCESS at every ``every``-th failure in a row of the skill on the device."
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill whose failures are counted"),
        Param("every", int, 20, "failures in a row between two SUCCESSes", low=1),
    )

    def step(self) -> Status:
        device, skill = self.config["device"], self.config["skill"]
        streak = self.store.failures_in_a_row(device, skill)
        if streak and streak % self.config["every"] == 0:
            return self.succeed(f"{streak} failures of '{skill}' in a row")
        return self.fail(f"{streak} failure(s) of '{skill}' in a row")


class RefusedInARow(ExecutiveNode):
    """SUCCESS when at least ``every`` targets on the device were refused before any motion
    (outside its safe zone, out of reach) since its last label, and starts counting again: the
    zone as the pose belief places it may miss the device from this stop, and another stop may
    not."""

    kind = "refused_in_a_row"
    summary = "SUCCESS after ``every`` refused targets in a row on the device (then counts anew)."
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("every", int, 20, "refusals in a row that make it succeed", low=1),
    )

    def step(self) -> Status:
        device = self.config["device"]
        refused = self.context.refused_in_a_row.get(device, 0)
        if refused >= self.config["every"]:
            self.context.refused_in_a_row[device] = 0
            return self.succeed(f"{refused} targets on '{device}' refused in a row")
        return self.fail(f"{refused} target(s) on '{device}' refused in a row")


class _LastTryFailed(ExecutiveNode):
    """SUCCESS when the skill's last try failed in the way ``_which`` names and the setting
    ``_setting`` is on; FAILURE otherwise."""

    _setting: str
    _said: tuple[str, str]          # (what a match says, before the reason; what a miss says)
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill whose last outcome is read"),
    )

    def _which(self, state) -> bool:
        """Whether the failed try (``state.outcome``, from ``state.capture``) is of this kind."""
        raise NotImplementedError

    def step(self) -> Status:
        if not getattr(self.handles["settings"], self._setting):
            return self.fail(f"{self._setting} is off")
        state = self.context.state(self.config["device"], self.config["skill"])
        outcome = state.outcome
        if outcome is not None and not outcome.success and self._which(state):
            return self.succeed(f"{self._said[0]}: {outcome.reason}")
        return self.fail(self._said[1])


class StoppedBySafety(_LastTryFailed):
    """SUCCESS when the skill's last try was refused before any motion (outside the device's
    safe zone, out of reach) or cut by the zone's guard — limits placed by where the base
    believes it stands, which another stop places differently — and the settings'
    ``repark_when_stopped`` is on; FAILURE otherwise."""

    kind = "stopped_by_safety"
    summary = "SUCCESS when the skill's last try was refused or cut by the safety limits."
    _setting = "repark_when_stopped"
    _said = ("stopped by the safety limits", "the last try was not stopped by the safety limits")

    def _which(self, state) -> bool:
        return state.outcome.refused or state.outcome.guarded


class MovedTheDevice(_LastTryFailed):
    """SUCCESS when the skill's last try failed but moved the device (``Outcome.moved``: a push
    that stayed in contact over centimetres, a pull that held) — it may now be where the skill
    leads, or between — and the settings' ``look_again_when_moved`` is on; FAILURE otherwise."""

    kind = "moved_the_device"
    summary = "SUCCESS when the skill's last try failed but moved the device."
    _setting = "look_again_when_moved"
    _said = ("the failed try moved the device", "the last try did not move the device")

    def _which(self, state) -> bool:
        return state.outcome.moved


class NewStopWhenMoved(MovedTheDevice):
    """SUCCESS when the skill's last try failed but moved the device and the settings'
    ``repark_when_moved`` is on: the look that must follow is taken from a new stop — a push
    that moved a drawer and still failed came, every time it was traced, from a stop 5–8 cm
    farther back than the base believed, where the safe zone cuts a push before the drawer's
    end stop (``executive.retrying``); FAILURE otherwise."""

    kind = "new_stop_when_moved"
    summary = "SUCCESS when the skill's last try moved the device and a new stop should follow."
    _setting = "repark_when_moved"


class NotLocated(_LastTryFailed):
    """SUCCESS when the skill's last try failed, acting from a capture in which the device's
    landmark was not found — the candidates lay where the pose belief alone put the device,
    which a badly stopped base (a heading off by 10°: 10 cm at the device) misplaces — and the
    settings' ``repark_when_unlocated`` is on; FAILURE otherwise."""

    kind = "not_located"
    summary = ("SUCCESS when the skill's last try failed from a capture that did not locate "
               "the device.")
    _setting = "repark_when_unlocated"
    _said = ("the device was not located in the capture the try acted from",
             "the last try acted from a capture that located the device")

    def _which(self, state) -> bool:
        return state.capture is not None and state.capture.located_score is None


class FarFromBelief(ExecutiveNode):
    """SUCCESS when the skill's capture located the device farther than the settings'
    ``repark_shift`` (metres, along the floor) from where the skill's captures, through the
    pose belief, placed it on average — the base stopped that far off, and the safe zone and
    the reach, placed by the belief, are off by as much — or did not locate it at all (its
    candidates lie where the belief alone puts the device); FAILURE when it is nearer, before
    the skill has a few captures, or when the setting is 0."""

    kind = "far_from_belief"
    summary = ("SUCCESS when the capture located the device far from where the pose belief put "
               "it, or not at all.")
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill whose capture is read"),
    )

    def step(self) -> Status:
        limit = float(self.handles["settings"].repark_shift)
        if limit <= 0:
            return self.fail("repark_shift is off")
        capture = self.context.state(self.config["device"], self.config["skill"]).capture
        if capture is None:
            return self.fail("no capture")
        if capture.located_score is None:
            return self.succeed("the capture did not locate the device")
        if capture.stop_error is None:
            return self.fail("no estimate of the stop's error yet (too few captures)")
        off = float(np.linalg.norm(np.asarray(capture.stop_error, float)[:2]))
        if off > limit:
            return self.succeed(f"the device is {off * 100:.1f} cm from where the pose belief "
                                f"puts it on average (more than {limit * 100:.1f} cm)")
        return self.fail(f"the device is {off * 100:.1f} cm from where the pose belief puts "
                         f"it on average")


class WithinLabels(ExecutiveNode):
    """SUCCESS while the device's stored labels (all its skills, wrong_state ones included) are
    fewer than ``most``; a
    fault that stops the run once they are not (every label is an arm motion: a tour that
    cannot finish must stop in bounded time and say why). Checked between tries, so a try
    that comes without a check in between (a belief check's) may pass ``most`` by one."""

    kind = "within_labels"
    summary = "SUCCESS while the device has fewer than ``most`` labels; a fault once it has."
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("most", int, 300, "labels of the device (all its skills) that stop the run",
              low=1),
    )

    def step(self) -> Status:
        device = self.config["device"]
        balance = {s: self.store.label_balance(device, s)
                   for s in self.store.device(device).skills}
        total = sum(sum(b.values()) for b in balance.values())
        if total < self.config["most"]:
            return self.succeed(f"{total} labels of '{device}' (at most {self.config['most']})")
        return self.fault(f"gave up after {total} labels (" + ", ".join(
            f"{s} {b['positive']}+/{b['negative']}-/{b['wrong_state']} wrong state"
            for s, b in balance.items()) + ")")


class Applicable(ExecutiveNode):
    """SUCCESS unless the device is already in the state this skill produces (its last success
    was this skill: the light is already on), as far as the robot's own outcomes tell."""

    kind = "applicable"
    summary = "SUCCESS unless the skill's own last success left the device in its end state."
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill that is about to run"),
    )

    def step(self) -> Status:
        device, skill = self.config["device"], self.config["skill"]
        last = last_success(self.store, self.context, device)
        if last == skill:
            return self.fail(f"'{skill}' succeeded last on '{device}': its complement must run "
                             f"first")
        return self.succeed(f"last success on '{device}': {last or 'none'}")


class AlreadyDone(ExecutiveNode):
    """SUCCESS when the robot's own outcomes say the device is already in the state this skill
    produces (its last success on the device was this skill); FAILURE otherwise."""

    kind = "already_done"
    summary = "SUCCESS if the skill's own last success already left the device in its end state."
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill that would run"),
    )

    def step(self) -> Status:
        device, skill = self.config["device"], self.config["skill"]
        last = last_success(self.store, self.context, device)
        if last == skill:
            return self.succeed(f"already done: '{skill}' was the last success on '{device}'")
        return self.fail(f"not done yet: last success on '{device}' was {last or 'none'}")


class AllPosesConverged(ExecutiveNode):
    """SUCCESS when every practice pose of the device is converged for both skills."""

    kind = "all_poses_converged"
    summary = "SUCCESS if every practice pose of the device has converged for both skills."
    parameters = (Param("device", str, REQUIRED, "device name"),)

    def step(self) -> Status:
        device = self.config["device"]
        info = self.store.device(device)
        total = len(info.practice_poses) * len(info.skills)
        done = sum(sum(info.converged.get(skill, ())) for skill in info.skills)
        text = f"{done}/{total} (skill, pose) pairs converged on '{device}'"
        return self.succeed(text) if done == total else self.fail(text)


def _complement(store, device: str, skill: str) -> str:
    first, second = store.device(device).skills
    return second if skill == first else first


UNLIKELY = 0.25
"""A failure streak is suspicious once the skill's own success rate makes it this unlikely."""


def suspicious_streak(success_rate: float, fewest: int, most: int) -> int:
    """How many failures in a row are suspicious for a skill that succeeds at ``success_rate``:
    the shortest streak with probability below :data:`UNLIKELY`, within [fewest, most]."""
    if success_rate >= 1.0:
        return fewest
    if success_rate <= 0.0:
        return most
    needed = math.ceil(math.log(UNLIKELY) / math.log(1.0 - success_rate))
    return max(fewest, min(most, needed))


class WrongStateSuspected(ExecutiveNode):
    """SUCCESS when the skill's failures suggest the device is not in the state the robot
    believes (a person flipped the switch, a crash rolled the home back): it has failed so many
    times in a row since the robot last learned the device's state that its own success rate
    on the device makes that unlikely (between ``streak`` and ``most`` failures; a skill that
    rarely succeeds needs a longer streak), although it has succeeded there before, and the
    tries since the last capture touched the device (a refused target or a raising plugin says
    nothing about its state). Its complement should then be tried once to find out."""

    kind = "wrong_state_suspected"
    summary = "SUCCESS if the skill's recent failures in a row suggest a wrong belief."
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill that just failed"),
        Param("streak", int, 3, "fewest failures in a row that raise the suspicion", low=1),
        Param("most", int, 6, "failures in a row that always raise it", low=1),
        Param("before_success", bool, False, "suspect also before the skill's first success "
              "on the device (the tour: a push stopped half-way may have shut the drawer)"),
    )

    def step(self) -> Status:
        device, skill = self.config["device"], self.config["skill"]
        if _complement(self.store, device, skill) == skill:
            return self.fail(f"belief kept: '{skill}' is its own complement")
        state = self.context.state(device, skill)
        if not state.labels:
            return self.fail(f"belief kept: no try of '{skill}' since the last capture touched "
                             f"the device (refused, raised or none)")
        negatives, positives = self.store.counts(device, skill)
        if positives == 0 and not self.config["before_success"]:
            return self.fail(f"belief kept: '{skill}' has never succeeded on '{device}', so its "
                             f"failures say nothing about the device's state")
        needed = suspicious_streak(positives / max(positives + negatives, 1),
                                   self.config["streak"],
                                   max(self.config["streak"], self.config["most"]))
        streak = self.store.failure_streak(device, skill, self.store.device(device).skills)
        if streak < needed:
            return self.fail(f"belief kept: {streak} failure(s) of '{skill}' in a row "
                             f"(suspicious at {needed})")
        return self.succeed(f"suspect '{device}' is already where '{skill}' leads: {streak} "
                            f"failures in a row since the robot last knew its state")


class ResolveBelief(ExecutiveNode):
    """After the complement was tried to check a suspected wrong belief about ``skill``.

    The complement succeeded: the device was in the state ``skill`` produces, so the failures of
    ``skill`` since the previous success on the device are marked ``wrong_state`` (kept, never
    trained on) and the belief is now the complement's success — SUCCESS. The complement failed:
    the belief was right; the check's own failures are marked ``wrong_state`` (the complement
    could not have succeeded from that state) — FAILURE. The complement was refused before any
    motion (its target outside the safe zone as this stop places it): nothing was learned —
    FAILURE, the belief kept unchecked.
    """

    kind = "resolve_belief"
    summary = "Mark the failures a wrong belief caused, after the complement was tried."
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill whose failures raised the suspicion"),
    )

    def step(self) -> Status:
        device, skill = self.config["device"], self.config["skill"]
        complement = _complement(self.store, device, skill)
        probe = self.context.state(device, complement).outcome
        if probe is None:
            return self.fail(f"no check of '{device}' with '{complement}' ran")
        store = self.store
        if probe.refused:
            return self.fail(f"belief kept, unchecked: '{complement}' was refused before any "
                             f"motion ({probe.reason}), which says nothing about '{device}'")
        if not probe.success:
            marked = store.mark_wrong_state(device, complement,
                                            after_id=store.newest_id(device, skill))
            return self.fail(f"belief kept: '{complement}' failed too, so '{device}' was where "
                             f"'{skill}' starts; {marked} failure(s) of the check marked "
                             f"wrong_state")
        newest = store.newest_success(device, (complement,))
        before = store.newest_success(device, (skill, complement), before_id=newest[0])
        marked = store.mark_wrong_state(device, skill, after_id=before[0] if before else 0,
                                        before_id=newest[0])
        return self.succeed(f"'{complement}' succeeded: '{device}' was already where '{skill}' "
                            f"leads; {marked} failure(s) of '{skill}' marked wrong_state (kept, "
                            f"never trained on)")
