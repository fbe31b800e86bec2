"""What the device store holds, as plain records: devices, skills, examples, runs, visits."""
from __future__ import annotations

import io
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np

from learning.pca import PCABasis

__all__ = ["Example", "DeviceRecord", "SkillRecord", "RunRecord", "Visit", "ORIGINS",
           "STATUSES", "RUN_OUTCOMES", "npy_bytes", "npy_load"]

ORIGINS = ("tour", "practice", "runtime", "evaluation", "dataset", "manual")

STATUSES = ("ok", "wrong_state")
"""An example's status: ``ok`` (a label the classifier learns from) or ``wrong_state`` (a failure
that says nothing about where the skill works — the device was in the other state, or the arm
check found the arm off right after it — kept for the record, never trained on)."""

RUN_OUTCOMES = ("success", "failure", "already_done", "fault", "interrupted")


@dataclass(frozen=True, eq=False)
class Example:
    """One labelled try: the raw feature vector of a candidate and whether the skill succeeded."""

    features: np.ndarray             # (D,) raw patch features (projected by the skill's basis)
    label: bool                      # True / 1 = success
    point: np.ndarray                # (3,) base frame, where the skill acted
    frame_id: str = ""
    pose_id: int | None = None       # practice pose index, None when not practising
    origin: str = "practice"         # one of ORIGINS
    stamp: float = 0.0
    tag: str = ""                    # free label, e.g. an evaluation trial; see DeviceStore.discard
    id: int | None = None            # set when read back from the store
    status: str = "ok"               # one of STATUSES; only a failure can be 'wrong_state'
    reference: np.ndarray | None = None   # (3,) base frame: the device's located reference

    @property
    def usable(self) -> bool:
        """Whether a classifier learns from this example."""
        return self.status == "ok"


@dataclass(frozen=True, eq=False)
class DeviceRecord:
    """A device as the home tour left it. Poses are (x, y, theta) in the map frame."""

    name: str
    home: str
    kind: str
    skills: tuple[str, str]                         # (B, B*)
    parking_pose: tuple[float, float, float]
    hint: np.ndarray                                # (3,) map frame
    practice_poses: tuple[tuple[float, float, float], ...]
    created: float = 0.0
    info: Mapping[str, Any] = field(default_factory=dict)
    converged: Mapping[str, tuple[bool, ...]] = field(default_factory=dict)  # skill -> per pose


@dataclass(frozen=True, eq=False)
class SkillRecord:
    """What is stored per (device, skill) besides the examples."""

    device: str
    skill: str
    basis: PCABasis | None
    hyperparams: Mapping[str, Any]
    features: Mapping[str, Any]
    version: int
    updated: float


@dataclass(frozen=True, eq=False)
class RunRecord:
    """One operation of a device: a skill run with retries, from a tree, and how it ended."""

    device: str
    skill: str
    started: float                   # wall-clock time (seconds since the epoch)
    outcome: str                     # one of RUN_OUTCOMES (older stores may hold other words)
    tries: int = 1                   # executions of the skill (0: nothing was done)
    reason: Any = None               # JSON-able detail: why it ended so
    tag: str = ""
    id: int | None = None
    tree: str = ""                   # the tree that ran it: a file, or the API call
    duration: float | None = None    # wall-clock seconds (None: not recorded, older stores)


@dataclass(frozen=True)
class Visit:
    """One practice visit: the skill practised from one practice pose of a device."""

    id: int
    device: str
    skill: str
    pose_index: int
    started: float


def npy_bytes(a: np.ndarray) -> bytes:
    """An array as ``.npy`` bytes (how the store keeps arrays: no pickle)."""
    buf = io.BytesIO()
    np.save(buf, np.asarray(a), allow_pickle=False)
    return buf.getvalue()


def npy_load(b: bytes) -> np.ndarray:
    """The array of :func:`npy_bytes`; refuses anything that would need pickle."""
    return np.load(io.BytesIO(b), allow_pickle=False)
