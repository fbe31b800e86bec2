"""Where the executive meets the simulator: the ONE module that imports ``worlds``.

It opens the home, the simulated world, the skill registry and the store, and hands them out as
one :class:`Session`. A real robot would replace :func:`open_session` and nothing else.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from executive.settings import Settings
from learning.errors import StoreError

__all__ = ["Session", "open_session", "default_store_path", "load_home", "STORE_ENV"]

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


def make_models(store: Any, settings: Settings) -> Any:
    """The classifiers of ``store`` as the settings describe them: the feature space and, with
    ``prior='auto'``, examples borrowed from the other devices of each device's kind (in this
    store and in ``settings.prior_stores``)."""
    from learning.models import SkillModels
    from learning.priors import PriorSource
    priors = None
    if settings.prior == "auto":
        priors = PriorSource.from_paths(settings.prior_stores, stores=[store])
    return SkillModels(store, settings.feature_space(), priors=priors,
                       prior_weight=settings.prior_weight, prior_half=settings.prior_half)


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
    _models: Any = field(default=None, repr=False)

    @property
    def models(self) -> Any:
        """The classifiers fitted from ``store`` (a ``learning.models.SkillModels``, kept for the
        session so that a fit is reused until the examples change)."""
        if self._models is None or self._models.store is not self.store:
            self._models = make_models(self.store, self.settings)
        return self._models

    def handles(self) -> dict[str, Any]:
        return dict(robot=self.robot, store=self.store, models=self.models,
                    registry=self.registry, home=self.home, rng=self.rng,
                    settings=self.settings)

    world_state_path: Path | None = None

    def close(self) -> None:
        if self.world is not None:
            if self.world_state_path is not None:
                save_world_state(self.world, self.world_state_path)
            self.world.close()
            self.world = None
        if self.store is not None:
            self.store.close()
            self.store = None


def open_session(world: str | Any = "aware_home", store: str | Path | Any | None = None, *,
                 seed: int = 0, image_size: tuple[int, int] = (640, 480),
                 settings: Settings | None = None, simulate: bool = True,
                 persist_world: bool = True) -> Session:
    """Open home, registry and store; with ``simulate`` also build the pybullet world.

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
        path.parent.mkdir(parents=True, exist_ok=True)
        store = DeviceStore.open(path)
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
        _import_pybullet_quietly()
        import worlds
        session.world = worlds.SimWorld(home, seed=seed, image_size=image_size)
        session.robot = session.world.robot
        if path is not None and persist_world:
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
    as in a real home). Written atomically; the simulator's business, never the skills'."""
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps({"home": world.home.name, "devices": world.device_states()},
                              indent=1))
    os.replace(tmp, path)


def restore_world_state(world: Any, path: Path) -> None:
    """Put the simulated devices back where the last command left them (if it left a file)."""
    try:
        saved = json.loads(path.read_text())
    except (OSError, ValueError):
        return
    if saved.get("home") != world.home.name:
        return
    for name, state in saved.get("devices", {}).items():
        if name in world.devices and state:
            world.set_device_state(name, **state)
