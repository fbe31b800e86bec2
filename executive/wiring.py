"""Where the executive meets the simulator: the ONE module that imports ``worlds``.

It opens the home, the robot (a plugin of ``homeskills.robots``: the simulated home,
:class:`SimulatedHome`, unless ``robot=`` names another), the skill registry and the store, and
hands them out as one :class:`Session`.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from executive.armcheck import ArmCalibration, CalibratedRobot
from executive.robots import RobotPlugin
from executive.settings import Settings
from learning.errors import StoreError

__all__ = ["Session", "open_session", "default_store_path", "load_home", "STORE_ENV",
           "SimulatedHome"]

STORE_ENV = "HOMESKILLS_STORE"


def default_store_path() -> Path:
    """``$HOMESKILLS_STORE``, else ``store.sqlite`` in the per-user data directory."""
    if os.environ.get(STORE_ENV):
        return Path(os.environ[STORE_ENV])
    import platformdirs
    return Path(platformdirs.user_data_dir("homeskills")) / "store.sqlite"


def _import_pybullet_quietly() -> None:
    """pybullet prints a build banner on stderr when imported; the CLIs promise one clear line
    on stderr for an error, so import it once with stderr silenced."""
    import sys
    if "pybullet" in sys.modules:
        return
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 2)
            try:
                import pybullet  # noqa: F401
            except ImportError:
                pass
    finally:
        os.dup2(saved, 2)
        os.close(saved)


def load_home(name_or_path: str) -> Any:
    """A home by name (``aware_home``) or path; ConfigError when it is not valid."""
    _import_pybullet_quietly()
    import worlds
    return worlds.load_home(name_or_path)


@dataclass
class Session:
    """Everything a tree needs to run: robot, store, registry, home, rng, settings."""

    home: Any
    store: Any
    registry: Any
    rng: np.random.Generator
    settings: Settings = field(default_factory=Settings)
    world: Any = None
    robot: Any = None
    rate: Any = None          # executive.runner.TickRate: the robot's tick period and clock
    _models: Any = field(default=None, repr=False)
    _close_robot: Any = field(default=None, repr=False)

    @property
    def models(self) -> Any:
        """The classifiers fitted from ``store`` (a ``learning.models.SkillModels``, kept for the
        session so that a fit is reused until the examples change)."""
        if self._models is None or self._models.store is not self.store:
            self._models = self.settings.models(self.store)
        return self._models

    arm: ArmCalibration = field(default_factory=ArmCalibration)
    """The arm's calibration as the head camera measured it this session (``arm_check``)."""

    def handles(self) -> dict[str, Any]:
        robot = self.robot
        if robot is not None and self.settings.arm_check:
            robot = CalibratedRobot(robot, self.arm)
        return dict(robot=robot, store=self.store, models=self.models,
                    registry=self.registry, home=self.home, rng=self.rng,
                    settings=self.settings, rate=self.rate)

    world_state_path: Path | None = None

    def close(self) -> None:
        if self.world is not None:
            if self.world_state_path is not None:
                save_world_state(self.world, self.world_state_path)
            if self._close_robot is None:
                self.world.close()
            self.world = None
        try:
            if self._close_robot is not None:
                close, self._close_robot = self._close_robot, None
                close()                   # stops and disconnects the robot
        finally:
            if self.store is not None:
                self.store.close()
                self.store = None


def open_session(world: str | Any = "aware_home", store: str | Path | Any | None = None, *,
                 seed: int = 0, image_size: tuple[int, int] = (640, 480),
                 settings: Settings | None = None, simulate: bool = True,
                 persist_world: bool = True, robot: str | None = None,
                 robot_config: str | Path | dict | None = None) -> Session:
    """Open home, registry and store; with ``simulate`` also connect the robot.

    ``robot`` names a plugin of the entry-point group ``homeskills.robots`` (default
    ``'sim'``: the simulated home in pybullet); ``robot_config`` is its settings file (YAML or
    TOML) or a mapping of them. ``simulate=False`` opens no robot at all (checks, listings).

    ``world`` is a home name/path or an already loaded home; ``store`` a path, an open
    DeviceStore, or None for :func:`default_store_path`. With a store path and
    ``persist_world``, the simulated devices' states persist between sessions in
    ``<store>.<home>.world.json`` beside it (an experiment that must start from the home file's
    states passes ``persist_world=False``). Opening a session limits BLAS to one thread for the
    process: multi-threaded sums differ in the last bits, and the same seed must give the same
    classifiers and choices.
    """
    from threadpoolctl import threadpool_limits
    from learning.store import DeviceStore
    from skills.registry import SkillRegistry
    threadpool_limits(limits=1)   # one BLAS thread: the same seed gives the same SVMs everywhere
    home = load_home(world) if isinstance(world, (str, Path)) else world
    if store is None or isinstance(store, (str, Path)):
        path = Path(store) if store is not None else default_store_path()
        store = DeviceStore.open(path)        # creates the folder, or says why it cannot
    else:
        path = None
    try:
        _check_homes(store, home)
    except StoreError:
        if path is not None:
            store.close()
        raise
    session = Session(home=home, store=store, registry=SkillRegistry.discover(),
                      rng=np.random.default_rng(seed),
                      settings=settings or Settings.for_image(image_size[0]))
    if simulate:
        from executive.robots import DEFAULT_ROBOT, open_robot
        from executive.runner import TickRate
        try:
            handle = open_robot(robot or DEFAULT_ROBOT, home, seed=seed, image_size=image_size,
                                config=robot_config)
        except BaseException:
            if path is not None:
                store.close()
            raise
        session.robot, session.world, session._close_robot = (handle.robot, handle.world,
                                                               handle.close)
        session.rate = TickRate(handle.tick_period, realtime=handle.realtime)
        if session.world is not None and path is not None and persist_world:
            session.world_state_path = path.with_name(f"{path.stem}.{home.name}.world.json")
            restore_world_state(session.world, session.world_state_path)
    return session


def _check_homes(store: Any, home: Any) -> None:
    """A device name of this home that the store holds for another home is an error: its
    poses and examples belong to that other home."""
    for record in store.devices():
        if record.name in home.devices and record.home != home.name:
            raise StoreError(f"{store.path}: device '{record.name}' was toured in home "
                             f"'{record.home}', not '{home.name}' — use one store per home "
                             f"(--store)")


def save_world_state(world: Any, path: Path) -> None:
    """Remember the simulated devices' states (a light left on stays on for the next command,
    as in a real home). Written atomically and synced; the simulator's business, never the
    skills'. A world that keeps its states in ``path`` already wrote every change."""
    world.save_states()
    if world.state_path != path:
        from worlds.statefile import WorldStateFile
        WorldStateFile(path, world.home.name).write(world.device_states())


def restore_world_state(world: Any, path: Path) -> None:
    """Put the simulated devices back where the last command left them (if it left a file),
    and from then on keep ``path`` up to date after every control tick that changes a device,
    so a crash (``kill -9``) does not roll the home back while the store keeps its beliefs."""
    world.keep_states_in(path)


class SimulatedHome(RobotPlugin):
    """The simulated home in pybullet (``--robot sim``, the default): a ``SimWorld`` of the
    home and its ``SimRobot``. Robot time is simulated time; a tick is one control step."""

    name = "sim"
    summary = "the simulated home in pybullet (SimWorld / SimRobot); ground truth for evaluation"
    ground_truth = True
    parameters = ()

    def open(self, home, *, seed, image_size, config):
        from executive.robots import RobotHandle
        _import_pybullet_quietly()
        import worlds
        from worlds.engine import TICK_DT
        world = worlds.SimWorld(home, seed=seed, image_size=image_size)
        return RobotHandle(world.robot, tick_period=TICK_DT, realtime=False, world=world,
                           close=world.close)
