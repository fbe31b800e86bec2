"""Seeing a device: :class:`Perceive` captures it and computes the candidates' features."""
from __future__ import annotations

from typing import Generator

import numpy as np

from executive.context import Capture
from executive.looking import LookRequest, look, map_to_base, stored_basis
from executive.nodes.base import GeneratorNode, Status
from perception.errors import PerceptionError
from skills.params import REQUIRED, Param

__all__ = ["Perceive", "map_to_base", "stored_basis"]


class Perceive(GeneratorNode):
    """Look at the device, park the tool, capture, sample candidates and compute their features.

    The reference is the device's stored hint seen from where the robot believes it is, or the
    ``next_point`` the complement handed over. Candidates come from the skill's search prior
    (or a spherical σ), features are projected with the skill's PCA basis; with ``fit_basis``
    the basis is fitted on this capture (the home tour) and stored for both skills of the pair.
    A capture that cannot show the device (out of view, too few points near it) is a fault,
    or with ``if_unseen: failure`` this node's ordinary FAILURE.
    """

    kind = "perceive"
    summary = "Capture the device and compute candidate features for a skill (into the context)."
    progress = "looking"
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill whose search prior and PCA basis are used"),
        Param("reference", str, "device", "sample around the device's stored hint, or around "
              "the next_point its complement handed over (the hint when none was)", choices=("device", "handoff")),
        Param("count", int, 0, "candidates to sample (0: the run's setting for practice or "
              "runtime)", low=0, high=100000),
        Param("sigma", float, 0.0, "spherical prior σ in metres (0: the skill's search_sigma)",
              low=0.0, high=1.0),
        Param("fit_basis", bool, False, "fit the PCA basis on this capture and store it (tour)"),
        Param("purpose", str, "runtime", "which candidate count of the settings applies",
              choices=("practice", "runtime", "tour")),
        Param("if_unseen", str, "fault", "a capture that does not show the device where the "
              "skill expects it: a fault that stops the run, or an ordinary failure of this "
              "node (a belief check: the device is not where the other skill would find it)",
              choices=("fault", "failure")),
    )

    def start(self) -> Generator:
        device, skill = self.config["device"], self.config["skill"]
        settings = self.handles["settings"]
        state = self.context.state(device, skill)
        centre = None
        if self.config["reference"] == "handoff" and state.handoff is not None:
            centre = np.asarray(state.handoff, float)
        purpose = self.config["purpose"]
        on_device = purpose == "tour" and settings.tour_on_device
        near = state.handoff if on_device and settings.tour_near_handoff else None
        count = self.config["count"] or (settings.candidates_runtime if purpose == "runtime"
                                         else settings.candidates_practice)
        chosen = self.context.practice_pose.get(device)
        pose_id = chosen[0] if chosen is not None and purpose == "practice" else None
        return look(self.handles, LookRequest(device, skill, count, centre=centre,
                                              sigma=self.config["sigma"] or None,
                                              fit_basis=self.config["fit_basis"],
                                              pose_id=pose_id,
                                              sigma_scale=settings.runtime_sigma_scale
                                              if purpose == "runtime" else 1.0,
                                              on_device=on_device,
                                              device_near=near,
                                              in_zone=settings.candidates_in_zone
                                              and purpose != "runtime"))

    def step(self) -> Status:
        try:
            return super().step()
        except PerceptionError as exc:
            if self.config["if_unseen"] != "failure":
                raise
            self._gen = None
            # the earlier capture stays for the next tries, but the last try's outcome is no
            # longer news: conditions on it (stopped_by_safety) read only this look's tries
            self.context.state(self.config["device"], self.config["skill"]).outcome = None
            return self.fail(f"not seen: {exc}")

    def finish(self, capture: Capture) -> Status:
        state = self.context.state(self.config["device"], self.config["skill"])
        state.new_capture(capture)
        return self.succeed(f"{len(capture.indices)} candidates around "
                            f"{np.round(capture.reference, 3).tolist()} in frame "
                            f"{capture.frame_id or '?'}")
