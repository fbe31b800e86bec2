"""Stand-ins to test trees without a simulator: a robot that sees a textured wall, a scripted
skill pair whose success depends on where it acts, and a home with one device.

Used by the executive's tests and handy for trying a tree by hand::

    robot, registry, home = stand_in_world()

``stand_in_handles`` gives everything a tree is set up with (robot, store, registry, home, rng,
settings) in one mapping, with settings small enough for tests.
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any, Callable

import numpy as np

from executive.settings import Settings
from learning import DeviceStore
from perception.features import PatchFeatures
from perception.frame import Frame
from skills.api import Outcome, Sensed, Skill, SkillRun
from skills.registry import SkillRegistry
from skills.robot import Pose2D, Robot
from skills.testing import ScriptedRobot

__all__ = ["WallRobot", "scripted_pair", "stand_in_home", "stand_in_world", "stand_in_handles",
           "DEVICE", "HINT"]

DEVICE = "test_switch"
HINT = np.array([0.8, 0.0, 1.0])          # map frame: the middle of the wall the robot faces


@dataclass(eq=False)
class WallRobot(ScriptedRobot):
    """A ScriptedRobot whose camera sees a textured wall 0.7 m ahead (so features differ by
    position), with an optional fault on capture (``empty_cloud``) and on navigation."""

    image_size: tuple[int, int] = (64, 48)
    empty_cloud: bool = False
    nav_fails: bool = False

    def capture(self) -> Frame:
        frame = super().capture()
        h, w = frame.rgb.shape[:2]
        v, u = np.mgrid[0:h, 0:w]
        rgb = np.stack([(u * 255 // w), (v * 255 // h), ((u // 8 + v // 8) % 2) * 200],
                       axis=-1).astype(np.uint8)
        depth = np.full_like(frame.depth, 0.7)
        if self.empty_cloud:
            depth[:] = np.nan
        return Frame(rgb, depth, frame.K, frame.T_base_cam, frame.stamp, frame.frame_id)

    def navigate_to(self, pose: Pose2D):
        if self.nav_fails:
            from skills.errors import NavigationError
            self._record("navigate_to", pose)
            raise NavigationError(f"no path to {pose}")
        return super().navigate_to(pose)


def scripted_pair(works: Callable[[np.ndarray], bool] = lambda p: p[2] > 1.0,
                  ticks: int = 3, raises: BaseException | None = None,
                  name: str = "scripted") -> tuple[type[Skill], type[Skill]]:
    """Two complementary skills ``<name>.on`` / ``<name>.off`` that take ``ticks`` ticks and
    succeed where ``works(point)`` (base frame) holds; ``raises`` makes ``on`` raise mid-run."""

    class _Scripted(Skill):
        search_sigma = (0.02, 0.1, 0.1)
        max_ticks = 100
        log: list = []

        def run(self, robot: Robot, point: np.ndarray) -> SkillRun:
            type(self).log.append((self.name, np.asarray(point, float).copy()))
            for i in range(ticks):
                if raises is not None and self.name.endswith(".on") and i == 1:
                    raise raises
                yield
            ok = bool(works(point))
            return Outcome(ok, point + np.array([0.0, 0.0, -0.05 if ok else 0.0]),
                           "scripted: " + ("inside" if ok else "outside") + " the good region")

        def verify(self, before: Sensed, after: Sensed) -> bool:
            return True

    on = type("ScriptedOn", (_Scripted,), {"name": f"{name}.on", "complement": f"{name}.off",
                                          "log": []})
    off = type("ScriptedOff", (_Scripted,), {"name": f"{name}.off", "complement": f"{name}.on",
                                            "log": on.log})
    return on, off


def stand_in_home(skills: tuple[str, str] = ("scripted.on", "scripted.off"),
                  practice_poses: int = 2) -> Any:
    """A home with one device on its tour, in the shape of ``worlds.Home``."""
    stop = SimpleNamespace(device=DEVICE, skills=skills, parking_pose=Pose2D(0.0, 0.0, 0.0),
                           hint=HINT.copy(),
                           practice_poses=tuple(Pose2D(-1.0, 0.5 * i, 0.0)
                                                for i in range(practice_poses)))
    device = SimpleNamespace(name=DEVICE, kind="toggle", safe_zone=None)
    return SimpleNamespace(name="stand_in_home", path=None, devices={DEVICE: device},
                           tour=[stop])


def stand_in_world(works: Callable[[np.ndarray], bool] = lambda p: p[2] > 1.0, **kw: Any):
    """``(robot, registry, home)`` for a scripted device."""
    pair = scripted_pair(works, **kw)
    return WallRobot(), SkillRegistry.from_classes(pair), stand_in_home()


def stand_in_handles(store_path: str | os.PathLike, *, seed: int = 0,
                     skills: tuple[type[Skill], type[Skill]] | None = None) -> dict[str, Any]:
    """The handles a tree is set up with, on the stand-in world, with small settings for tests.

    ``robot`` (a :class:`WallRobot`), ``store`` (opened at ``store_path``; the caller closes it),
    ``models`` (the classifiers fitted from that store),
    ``registry`` (of ``skills``, by default :func:`scripted_pair`), ``home``, ``rng`` (seeded by
    ``seed``) and ``settings`` (40 candidates, 8 PCA components, small patch features).
    """
    pair = skills if skills is not None else scripted_pair()
    store = DeviceStore.open(store_path)
    settings = Settings(candidates_practice=40, candidates_runtime=40, pca_components=8,
                        features=PatchFeatures((9, 17), 5))
    return dict(robot=WallRobot(), store=store, models=settings.models(store),
                registry=SkillRegistry.from_classes(pair), home=stand_in_home(),
                rng=np.random.default_rng(seed), settings=settings)
