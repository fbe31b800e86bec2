"""Seeing a device: :class:`Perceive` captures it and computes the candidates' features."""
from __future__ import annotations

from typing import Any, Generator

import numpy as np

from executive.context import Capture
from executive.nodes.base import GeneratorNode, Status
from learning.errors import StoreError
from perception.errors import PerceptionError
from skills.params import REQUIRED, Param

__all__ = ["Perceive", "map_to_base", "stored_basis"]


def stored_basis(store, device: str, skill: str):
    """The PCA basis stored for (device, skill), or None."""
    record = store.skill_record(device, skill)
    return None if record is None else record.basis


def map_to_base(point_map: np.ndarray, pose) -> np.ndarray:
    """A map-frame point in the base frame of a robot believed to stand at ``pose``."""
    T = np.linalg.inv(pose.matrix())
    return (T @ np.append(np.asarray(point_map, float)[:3], 1.0))[:3]


class Perceive(GeneratorNode):
    """Look at the device, park the tool, capture, sample candidates and compute their features.

    The reference is the device's stored hint seen from where the robot believes it is, or the
    ``next_point`` the complement handed over. Candidates come from the skill's search prior
    (or a spherical σ), features are projected with the skill's PCA basis; with ``fit_basis``
    the basis is fitted on this capture (the home tour) and stored for both skills of the pair.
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
    )

    def start(self) -> Generator:
        return self._perceive()

    def _reference(self, state) -> np.ndarray:
        device = self.config["device"]
        if self.config["reference"] == "handoff" and state.handoff is not None:
            return np.asarray(state.handoff, float)
        info = self.store.device(device)
        return map_to_base(info.hint, self.robot.estimated_pose())

    def _perceive(self) -> Generator[None, None, Capture]:
        device, skill = self.config["device"], self.config["skill"]
        settings = self.handles["settings"]
        state = self.context.state(device, skill)
        reference = self._reference(state)
        yield from self.robot.move_tool_home()
        yield from self.robot.look_at(reference)
        from perception.candidates import sample_candidates
        from perception.cloud import RegisteredCloud
        frame = self.robot.capture()
        cloud = RegisteredCloud.from_frame(frame)
        offset = float(np.linalg.norm(cloud.points[cloud.nearest(reference)] - reference))
        if offset > settings.max_reference_offset:
            raise PerceptionError(f"device '{device}' is out of view: the nearest point of the "
                                  f"cloud is {offset:.2f} m from its reference")
        sigma = self.config["sigma"] or self.handles["registry"].get(skill).search_sigma
        purpose = self.config["purpose"]
        count = self.config["count"] or (settings.candidates_runtime if purpose == "runtime"
                                         else settings.candidates_practice)
        indices = sample_candidates(cloud, reference, sigma, count, self.handles["rng"])
        if len(indices) < 2:
            raise PerceptionError(f"only {len(indices)} candidate point(s) near the reference "
                                  f"of '{device}'")
        raw = np.asarray(self._features(device, skill, frame).compute(frame.rgb,
                                                                      cloud.pixels[indices]))
        basis = self._basis(device, skill, raw, frame)
        features = None if basis is None else np.asarray(basis.transform(raw))
        chosen = self.context.practice_pose.get(device)
        pose_id = chosen[0] if chosen is not None and purpose == "practice" else None
        return Capture(frame, cloud, reference, np.asarray(indices), raw, features, pose_id)

    def _features(self, device: str, skill: str, frame) -> Any:
        """The feature extractor the skill's basis was fitted with (the session's for a new
        device); a capture of another size than the tour's cannot use that basis."""
        record = self.store.skill_record(device, skill)
        if record is None or not record.features:
            return self.handles["settings"].features
        from perception.features import PatchFeatures
        stored = dict(record.features)
        size = stored.pop("image_size", None)
        if size is not None and tuple(size) != (frame.width, frame.height):
            raise StoreError(f"'{skill}' on '{device}' was learned from {size[0]}x{size[1]} "
                             f"images; this camera gives {frame.width}x{frame.height} — use "
                             f"--image-size {size[0]}x{size[1]} or another store")
        return PatchFeatures.from_dict(stored)

    def _basis(self, device: str, skill: str, raw: np.ndarray, frame) -> Any:
        basis = stored_basis(self.store, device, skill)
        if basis is not None or not self.config["fit_basis"]:
            if basis is None:
                raise StoreError(f"skill '{skill}' on '{device}' has no PCA basis — run the home "
                                 f"tour for '{device}' first")
            return basis
        from learning import PCABasis
        settings = self.handles["settings"]
        n = max(1, min(settings.pca_components, len(raw) - 1, raw.shape[1]))
        basis = PCABasis(n_components=n).fit(raw)
        complement = self.handles["registry"].get(skill).complement
        for name in (skill, complement):
            if stored_basis(self.store, device, name) is None:
                self.store.set_skill(device, name, basis=basis, features={
                    **settings.features.to_dict(), "image_size": [frame.width, frame.height]})
        return basis

    def finish(self, capture: Capture) -> Status:
        state = self.context.state(self.config["device"], self.config["skill"])
        state.new_capture(capture)
        return self.succeed(f"{len(capture.indices)} candidates around "
                            f"{np.round(capture.reference, 3).tolist()} in frame "
                            f"{capture.frame_id or '?'}")
