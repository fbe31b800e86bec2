"""Acting and reading the result: :class:`Act` and :class:`Verify`."""
from __future__ import annotations

from typing import Any, Generator

import numpy as np

from executive.looking import device_zone
from executive.nodes.base import GeneratorNode, ExecutiveNode, Status
from homeskills.errors import HomeskillsError
from skills.api import Outcome
from skills.params import REQUIRED, Param

__all__ = ["Act", "Verify"]


class Act(GeneratorNode):
    """Run a skill at the selected point, one control tick per tree tick.

    Calls ``skill.execute(robot, point, safe_zone=<the device's safe zone>)`` — moved as the
    capture says, with the settings' ``zone_follows_device`` — and stays RUNNING
    until the skill returns its Outcome (then SUCCESS: the outcome is in the context, Verify
    judges it). Terminating the node closes the skill, which stops the arm. A skill plugin that
    raises something other than a HomeskillsError — when created or mid-motion — or returns
    something other than an Outcome is broken: an ordinary FAILURE of this node naming the
    plugin and the exception (the skill's ``execute`` has stopped the arm), nothing is recorded,
    and the tree goes on (a ``force_success`` or a selector above decides what next).
    """

    kind = "act"
    summary = "Execute the skill at the selected point; RUNNING until it returns an Outcome."
    progress = "acting"
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill to run"),
        Param("params", dict, {}, "parameters given to the skill (its declared parameters)"),
    )

    def initialise(self) -> None:
        self._broken: str | None = None
        super().initialise()

    def start(self) -> Generator | None:
        device, skill_name = self.config["device"], self.config["skill"]
        state = self.context.state(device, skill_name)
        if state.point is None:
            raise HomeskillsError(f"no point selected for '{skill_name}' on '{device}'")
        state.outcome = None
        try:
            self._skill = self.handles["registry"].create(skill_name, **self.config["params"])
        except HomeskillsError:
            raise
        except Exception as exc:        # the plugin's constructor is broken
            self._broken = self._plugin_broke("raised", exc, "when created")
            return None
        capture = state.capture
        zone = device_zone(self.handles, device,
                           None if capture is None else capture.zone_offset)
        return self._skill.execute(self.robot, state.point, safe_zone=zone)

    def step(self) -> Status:
        if self._broken is not None:
            return self.fail(self._broken)
        try:
            return super().step()
        except HomeskillsError:
            raise
        except Exception as exc:        # a plugin bug is this node's failure, not the run's
            self._gen = None            # the generator has ended; execute() stopped the arm
            ticks = f"{self._ticks} tick{'' if self._ticks == 1 else 's'}"
            return self.fail(self._plugin_broke("raised", exc, f"after {ticks}"))

    def _plugin_broke(self, what: str, exc: Exception, when: str) -> str:
        registry = self.handles["registry"]
        try:
            source = f" (entry point {registry.source(self.config['skill']).entry_point})"
        except Exception:
            source = ""
        return (f"skill plugin '{self.config['skill']}'{source} {what} "
                f"{type(exc).__name__}: {exc} {when}; nothing recorded")

    def finish(self, outcome: Any) -> Status:
        device, skill_name = self.config["device"], self.config["skill"]
        if not isinstance(outcome, Outcome):
            return self.fail(f"skill plugin '{skill_name}' returned {type(outcome).__name__}, "
                             f"expected an Outcome; nothing recorded")
        state = self.context.state(device, skill_name)
        state.outcome = state.last_outcome = outcome
        state.tries += 1
        if outcome.success:
            self.context.last_success[device] = skill_name
            complement = self.handles["registry"].get(skill_name).complement
            handed = None if outcome.next_point is None else np.asarray(outcome.next_point, float)
            self.context.state(device, complement).handoff = handed
        verdict = "succeeded" if outcome.success else ("refused" if outcome.refused else "failed")
        return self.succeed(f"{skill_name} {verdict} after {self._ticks} ticks"
                            f"{': ' + outcome.reason if outcome.reason else ''}")


class Verify(ExecutiveNode):
    """SUCCESS when the last Outcome of the skill says so, FAILURE (with its reason) if not."""

    kind = "verify"
    summary = "SUCCESS if the skill's last outcome succeeded, else FAILURE with the reason."
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill whose outcome is read"),
    )

    def step(self) -> Status:
        state = self.context.state(self.config["device"], self.config["skill"])
        outcome = state.outcome
        if outcome is None:
            return self.fail("no outcome to verify: the skill has not run")
        if outcome.success:
            return self.succeed(f"success: {outcome.reason or 'verified'}")
        return self.fail(f"failure: {outcome.reason or 'not verified'}")
