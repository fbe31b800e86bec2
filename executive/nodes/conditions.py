"""Questions a tree asks: has the learner converged, has a skill both labels, may it run now."""
from __future__ import annotations

import numpy as np

from executive.nodes.base import ExecutiveNode, Status
from skills.params import REQUIRED, Param

__all__ = ["Converged", "Labelled", "Applicable", "AllPosesConverged", "last_success"]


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
        from executive.querying import borrows, build_query, make_strategy
        query = build_query(self.handles, device, skill, state.capture, untried)
        pick = make_strategy("active", self.handles["settings"], self.handles,
                             borrowed=borrows(self.handles, device, skill)).select(query)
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
