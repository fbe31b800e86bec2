"""Bookkeeping of the home tour and of practice: register a device, choose and close poses."""
from __future__ import annotations

import numpy as np

from executive.nodes.base import ExecutiveNode, Status
from executive.nodes.conditions import last_success
from homeskills.errors import ConfigError
from learning.store import DeviceRecord
from skills.params import REQUIRED, Param, did_you_mean
from skills.robot import Pose2D

__all__ = ["RegisterDevice", "ChoosePracticePose", "MarkPoseConverged", "Practising"]


def _pose_tuple(pose) -> tuple[float, float, float]:
    if isinstance(pose, Pose2D):
        return (pose.x, pose.y, pose.theta)
    return tuple(float(v) for v in pose)


class RegisterDevice(ExecutiveNode):
    """Store what the home tour shows for a device: pair, parking pose, hint, practice poses.
    A device stored before is replaced; its examples stay."""

    kind = "register_device"
    summary = "Store the device's tour stop (skill pair, parking pose, hint, practice poses)."
    parameters = (Param("device", str, REQUIRED, "device name, as in the home's tour"),)

    def step(self) -> Status:
        device, home = self.config["device"], self.handles["home"]
        stops = {stop.device: stop for stop in home.tour}
        if device not in stops:
            raise ConfigError(f"device '{device}' is not on the tour of home '{home.name}'"
                              f"{did_you_mean(device, stops)}")
        stop = stops[device]
        spec = home.devices.get(device)
        record = DeviceRecord(
            name=device, home=home.name, kind=getattr(spec, "kind", ""),
            skills=tuple(stop.skills), parking_pose=_pose_tuple(stop.parking_pose),
            hint=np.asarray(stop.hint, float),
            practice_poses=tuple(_pose_tuple(p) for p in stop.practice_poses))
        self.store.add_device(record, replace=True)
        return self.succeed(f"stored '{device}': {record.skills[0]} / {record.skills[1]}, "
                            f"{len(record.practice_poses)} practice poses")


class ChoosePracticePose(ExecutiveNode):
    """Choose the next (skill, practice pose) to practise, round-robin over those not converged.

    The skill is the one the device's state allows (the complement of the last success) when it
    still has poses to practise, else the other one. FAILURE when every pair has converged.
    Each choice is logged in the store as a visit, so a training that was stopped (Ctrl-C, a
    crash) resumes after the pose it last visited rather than at pose 0.
    """

    kind = "choose_practice_pose"
    summary = "Pick the next not-converged practice pose (round-robin) and the skill to practise."
    parameters = (Param("device", str, REQUIRED, "device name"),)

    def step(self) -> Status:
        device = self.config["device"]
        info = self.store.device(device)
        n = len(info.practice_poses)
        last = last_success(self.store, self.context, device)
        first, second = info.skills
        order = [second, first] if last == first else [first, second]
        start = self._after_last_visit(device)
        for skill in order:
            flags = info.converged.get(skill, (False,) * n)
            open_poses = [i for i in range(n) if not flags[i]]
            if not open_poses:
                continue
            index = min(open_poses, key=lambda i: (i - start) % n)
            self.context.practice_pose[device] = (index, Pose2D(*info.practice_poses[index]))
            self.context.practice_skill[device] = skill
            self.store.add_visit(device, skill, index)
            visits = self.store.visit_counts(device).get((skill, index), 0)
            return self.succeed(f"practise {skill} from pose {index} "
                                f"({len(open_poses)} of {n} open for it; visit {visits} there)")
        return self.fail(f"every practice pose of '{device}' has converged")

    def _after_last_visit(self, device: str) -> int:
        """The pose index the round-robin starts from: after this run's last choice, else after
        the last visit the store logged (a resumed training), else 0."""
        previous = self.context.practice_pose.get(device)
        if previous is not None:
            return previous[0] + 1
        last = self.store.last_visit(device)
        return last.pose_index + 1 if last is not None else 0


class MarkPoseConverged(ExecutiveNode):
    """Remember that the chosen practice pose has converged for the skill."""

    kind = "mark_pose_converged"
    summary = "Flag the chosen practice pose as converged for the skill (in the store)."
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill that converged"),
    )

    def step(self) -> Status:
        device, skill = self.config["device"], self.config["skill"]
        chosen = self.context.practice_pose.get(device)
        if chosen is None:
            return self.fail(f"no practice pose was chosen for '{device}'")
        self.store.set_pose_converged(device, skill, chosen[0], True)
        return self.succeed(f"pose {chosen[0]} converged for {skill} on {device}")


class Practising(ExecutiveNode):
    """SUCCESS when choose_practice_pose chose this skill for the device's current visit."""

    kind = "practising"
    summary = "SUCCESS if the current practice visit of the device is for this skill."
    parameters = (
        Param("device", str, REQUIRED, "device name"),
        Param("skill", str, REQUIRED, "skill asked about"),
    )

    def step(self) -> Status:
        device, skill = self.config["device"], self.config["skill"]
        chosen = self.context.practice_skill.get(device)
        if chosen == skill:
            return self.succeed(f"this visit practises {skill}")
        return self.fail(f"this visit practises {chosen or 'nothing'}")
