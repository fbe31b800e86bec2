"""Fresh views of a device and candidates labelled by executing the skill there.

Labelling by execution is what the evaluation (held-out sets, overlays) and the offline tuning
tool may do; practice never does it. Each label resets the device to the skill's start state.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from executive.evaluation.worldops import drive, finish, rescue, start_state
from skills.errors import RobotError

__all__ = ["look", "execute_at", "label_by_execution", "heldout_set", "LabelledSet"]


@dataclass
class LabelledSet:
    """Candidates of several views (raw features, geometry), labelled by execution."""

    raw: np.ndarray
    geometry: np.ndarray
    labels: np.ndarray
    view_of: np.ndarray

    def features(self, space, basis) -> np.ndarray:
        """The candidates as a classifier in ``space`` with ``basis`` sees them."""
        return space.transform(self.raw, self.geometry, basis)

    @property
    def positives(self) -> int:
        return int(self.labels.sum())


def look(session, device: str, skill: str, count: int, rng: np.random.Generator,
         sigma=None, sigma_scale: float = 1.0):
    """Stow the tool, look at the device, capture, sample ``count`` candidates with the skill's
    search prior (σ × ``sigma_scale``, or ``sigma``) and featurise them — the executive's own
    Perceive routine (:func:`executive.looking.look`)."""
    from executive.looking import LookRequest, look as executive_look
    handles = dict(session.handles(), rng=rng)
    return finish(executive_look(handles, LookRequest(device, skill, count, sigma=sigma,
                                                      sigma_scale=sigma_scale)))


def execute_at(session, device: str, skill: str, point):
    """Run ``skill`` at ``point`` (base frame) to its Outcome the way the executive's Act node
    does — its own ``start``: the registry's skill, the device's safe zone, the session's
    robot — but with nothing recorded (labelling by execution, the open-loop baselines)."""
    from executive.context import Context
    from executive.nodes.act import Act
    act = Act(device=device, skill=skill)
    act.setup(robot=session.robot, registry=session.registry, home=session.home,
              context=Context())
    act.context.state(device, skill).point = np.asarray(point, float)
    run = act.start()
    if run is None:                     # the skill plugin's constructor is broken
        raise RuntimeError(act._broken)
    return finish(run)


def new_view(session, device: str, pose_index: int, seed: int) -> None:
    """Drive to a practice pose and back to the parking pose (a view with navigation error)."""
    info = session.store.device(device)
    session.world.navigation_rng = np.random.default_rng(seed)
    drive(session.robot, info.practice_poses[pose_index])
    drive(session.robot, info.parking_pose)


def label_by_execution(session, device: str, skill: str, points: np.ndarray, *, kind: str,
                       pair) -> np.ndarray:
    """Execute ``skill`` at each point from the device's start state; the skill's own verdicts."""
    labels = []
    for point in points:
        session.world.set_device_state(device, **start_state(kind, pair, skill))
        labels.append(bool(execute_at(session, device, skill, point).success))
    return np.asarray(labels, bool)


def heldout_set(session, device: str, skill: str, *, views: int, per_view: int, seed: int,
                kind: str, pair, sigma_scale: float = 1.0) -> LabelledSet:
    """``views`` fresh views × ``per_view`` candidates, each labelled by executing the skill.

    Candidates come from the skill's search prior with σ scaled by ``sigma_scale`` (< 1 puts
    more of them on the device, so the set holds enough successes to score)."""
    from executive.evaluation.config import derive_seed
    info = session.store.device(device)
    raws, geometry, labels, view_of = [], [], [], []
    for v in range(views):
        s = derive_seed(seed, "heldout", device, skill, v)
        rng = np.random.default_rng(s)
        try:
            new_view(session, device, int(rng.integers(len(info.practice_poses))), s)
        except RobotError:              # this view cannot be reached: the set is smaller
            rescue(session, device)
            continue
        session.world.set_device_state(device, **start_state(kind, pair, skill))
        view = look(session, device, skill, per_view, rng, sigma_scale=sigma_scale)
        raws.append(view.raw_features)
        geometry.append(view.geometry)
        labels.append(label_by_execution(session, device, skill, view.points, kind=kind,
                                         pair=pair))
        view_of.append(np.full(len(view.indices), v))
    if not raws:
        return LabelledSet(np.zeros((0, session.settings.features.dim), np.float32),
                           np.zeros((0, 3)), np.zeros(0, bool), np.zeros(0, int))
    return LabelledSet(np.concatenate(raws), np.concatenate(geometry), np.concatenate(labels),
                       np.concatenate(view_of))
