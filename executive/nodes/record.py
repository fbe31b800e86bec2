"""Learning from an outcome: :class:`Record` appends the example to the store and refits."""
from __future__ import annotations

import numpy as np

import time

from learning.store import ORIGINS, Example
from executive.nodes.base import ExecutiveNode, Status
from skills.params import REQUIRED, Param

__all__ = ["Record"]


class Record(ExecutiveNode):
    """Append the last outcome as a labelled example (features, label, point, frame, pose,
    origin), committed before the robot acts again, then refit the classifier."""

    kind = "record"
    summary = "Store the last outcome as a labelled example and refit the classifier."
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill whose outcome is recorded"),
        Param("origin", str, "", "origin stored with the example (empty: the run's origin)",
              choices=("",) + ORIGINS),
    )

    def step(self) -> Status:
        device, skill = self.config["device"], self.config["skill"]
        state = self.context.state(device, skill)
        outcome, capture, chosen = state.outcome, state.capture, state.selected
        if outcome is None or capture is None or chosen is None:
            return self.fail("nothing to record: no outcome for a selected candidate")
        if chosen in state.tried:
            return self.succeed(f"candidate {chosen} already recorded")
        if getattr(outcome, "refused", False):
            # nothing was tried: no label (a safe zone placed from a poor pose belief must not
            # teach the learner that the device fails where it was never touched)
            state.tried.add(chosen)
            count, _ = self.context.refusals.get(device, (0, ""))
            self.context.refusals[device] = (count + 1, outcome.reason)
            self.context.refused_in_a_row[device] = \
                self.context.refused_in_a_row.get(device, 0) + 1
            return self.succeed(f"candidate {chosen} was refused before any motion: not a "
                                f"label ({outcome.reason})")
        example = Example(
            features=np.asarray(capture.raw_features[chosen], np.float32),
            label=bool(outcome.success),
            point=np.asarray(capture.points[chosen], float), frame_id=capture.frame_id,
            pose_id=capture.pose_id, origin=self.config["origin"] or self.context.origin,
            stamp=time.time(), tag=self.context.tag,
            reference=None if capture.located is None else np.asarray(capture.located, float))
        self.store.append(device, skill, example)
        self.context.refused_in_a_row[device] = 0
        state.tried.add(chosen)
        state.labels += 1
        self.context.log.append({"device": device, "skill": skill, "label": example.label,
                                 "origin": example.origin, "frame": example.frame_id,
                                 "pose": example.pose_id, "tag": example.tag})
        negatives, positives = self.store.counts(device, skill)
        self.models.get(device, skill)          # refit now, so the next pick uses it
        kind = "positive" if example.label else "negative"
        return self.succeed(f"recorded a {kind} ({positives} positive, {negatives} negative "
                            f"for {skill} on {device})")
