"""``SimWorld``: one simulated home in its own pybullet DIRECT client, with its robot.

Everything random — navigation error, depth noise, daylight drift, the arm's execution noise —
draws from generators spawned from the one ``seed``, each its own stream, so the same seed gives
the same images and outcomes and adding captures does not change navigation errors.
Ground truth (:meth:`ground_truth`, :meth:`true_pose`) is for tests and the evaluation only.
With :meth:`SimWorld.keep_states_in` the device states follow every change into a file, so a
crash does not roll the home back (:mod:`worlds.statefile`).
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pybullet as p

from homeskills.schema import At
from perception.frame import Frame
from skills.robot import Pose2D
from worlds import engine
from worlds.engine import STEPS_PER_TICK
from worlds.arm import Arm, ArmConfig
from worlds.camera import CameraSpec, HeadCamera
from worlds.devices import build_device
from worlds.home import Home, load_home
from worlds.navigation import NavigationErrorModel
from worlds.robot import SimRobot
from worlds.scene import LightingModel, build_scene
from worlds.statefile import WorldStateFile

__all__ = ["SimWorld"]


class SimWorld:
    """A home built in pybullet, its devices, and ``robot`` (a :class:`SimRobot`).

    ``home`` is a :class:`Home` or a name/path for :func:`worlds.load_home`;
    ``image_size`` is (width, height) of the head camera's images.
    """

    def __init__(self, home: Home | str | Path, seed: int = 0,
                 image_size: tuple[int, int] = (640, 480), *,
                 camera: CameraSpec | None = None,
                 navigation_error: NavigationErrorModel | None = None,
                 arm: ArmConfig | None = None):
        self.home = home if isinstance(home, Home) else load_home(home)
        self.seed = int(seed)
        streams = np.random.SeedSequence(self.seed).spawn(4)
        self.navigation_rng, camera_rng, light_rng, arm_rng = (np.random.default_rng(s)
                                                               for s in streams)
        self.navigation_error = navigation_error or NavigationErrorModel()
        self._steps = 0
        self._true_pose = self.home.robot.start_pose
        self._state_file: WorldStateFile | None = None
        self._saved_states: dict[str, dict[str, Any]] = {}
        self.client = engine.new_client(self.seed)
        try:
            self.scene_bodies = build_scene(self.client, self.home)
            self.devices = {}
            for name, spec in self.home.devices.items():
                device = build_device(self.client, spec, spec.T_map_device)
                if spec.initial_state:
                    device.set_state(**spec.initial_state)
                self.devices[name] = device
            self.arm = Arm(self.client, self.step, self._T_map_base, arm_rng, arm)
            no_depth = [link for d in self.devices.values() for link in d.no_depth_links]
            self.camera = HeadCamera(self.client, camera or CameraSpec(), image_size, camera_rng,
                                     no_depth)
            self.lighting = LightingModel(self.home, light_rng)
            self.robot = SimRobot(self)
        except BaseException:
            p.disconnect(self.client)
            raise

    # --- time and physics -------------------------------------------------------------------
    def step(self, n: int = 1) -> None:
        """Run ``n`` physics steps, each preceded by every device's ``before_step``; at every
        control tick's end the state file (if any) follows the devices."""
        devices = list(self.devices.values())
        for _ in range(int(n)):
            for device in devices:
                device.before_step()
            p.stepSimulation(physicsClientId=self.client)
            self._steps += 1
            if self._state_file is not None and self._steps % STEPS_PER_TICK == 0:
                self._sync_states()

    def advance_clock(self, n: int = 1) -> None:
        """Let ``n`` physics steps of robot time pass without simulating them.

        Only for stretches where nothing in the world moves (the base driving with the tool
        stowed, long after the devices came to rest): it skips the physics, not the time.
        """
        self._steps += int(n)

    @property
    def time(self) -> float:
        """Robot time in seconds (physics steps × the engine's time step)."""
        return self._steps * engine.PHYSICS_DT

    # --- the base's truth -------------------------------------------------------------------
    def true_pose(self) -> Pose2D:
        """Where the base really is (tests and evaluation only)."""
        return self._true_pose

    def _set_true_pose(self, pose: Pose2D) -> None:
        self._true_pose = pose

    def _T_map_base(self) -> np.ndarray:
        return self._true_pose.matrix()

    def place_robot(self, pose: Pose2D) -> None:
        """Put the base exactly at ``pose`` and make the robot believe it (tests, demos)."""
        self._true_pose = Pose2D(float(pose.x), float(pose.y), float(pose.theta))
        self.robot._reset_belief(self._true_pose)
        self.arm.on_base_moved()

    # --- devices and lights -----------------------------------------------------------------
    def _device(self, name: str):
        try:
            return self.devices[name]
        except KeyError:
            raise KeyError(f"home '{self.home.name}' has no device '{name}' "
                           f"(devices: {', '.join(self.devices)})") from None

    def ground_truth(self, name: str) -> dict[str, Any]:
        """The device's true state, plus ``light_on`` for switches (tests and evaluation only)."""
        device = self._device(name)
        state = dict(device.state())
        light = device.light_on()
        if light is not None:
            state["light_on"] = bool(light)
        return state

    def set_device_state(self, name: str, **state: Any) -> None:
        """Put a device into a known state (tests and evaluation only).

        The tool is parked first: a drawer teleported onto it would be flung open."""
        device = self._device(name)
        self.arm.on_base_moved()
        device.set_state(**state)
        if self._state_file is not None:
            self._sync_states()

    def device_states(self) -> dict[str, dict[str, Any]]:
        """Each device's state as ``set_device_state`` takes it (``{'on': True}``,
        ``{'open': 0.12}``, the fields of its kind's ``state`` schema): what a persisted home
        remembers between runs."""
        return {name: self.home.devices[name].device_kind.persisted(device.state())
                for name, device in self.devices.items()}

    # --- durable device states --------------------------------------------------------------
    def keep_states_in(self, path: str | Path) -> None:
        """Keep the device states in the file ``path``: put the devices back in the states it
        holds (from an earlier session of this home), then rewrite it — atomically and synced —
        after every control tick in which a device's state changed, so that a crash or
        ``kill -9`` leaves at most the last tick's change unsaved."""
        state_file = WorldStateFile(path, self.home.name)
        for name, state in state_file.read().items():
            if name in self.devices and state:
                kind = self.home.devices[name].device_kind
                where = At(file=str(state_file.path), path=f"devices/{name}")
                self._device(name).set_state(**kind.state.validate(state, where))
        self.arm.on_base_moved()
        self._state_file = state_file
        self._sync_states(force=True)

    @property
    def state_path(self) -> Path | None:
        """The file the device states are kept in (:meth:`keep_states_in`), or None."""
        return None if self._state_file is None else self._state_file.path

    def save_states(self) -> None:
        """Write the state file now (a no-op without :meth:`keep_states_in`)."""
        if self._state_file is not None:
            self._sync_states(force=True)

    def _sync_states(self, force: bool = False) -> None:
        states = self.device_states()
        if force or _rounded(states) != _rounded(self._saved_states):
            self._state_file.write(states)
            self._saved_states = states

    def lights_on(self) -> dict[str, bool]:
        """Which rooms' ceiling lights are on (a room is lit when any of its switches is on)."""
        lit = {room.name: False for room in self.home.rooms}
        for name, device in self.devices.items():
            room = self.home.devices[name].light
            if room is not None and device.light_on():
                lit[room] = True
        return lit

    # --- rendering --------------------------------------------------------------------------
    def _render(self, frame_id: str = "") -> Frame:
        T_map_base = self._T_map_base()
        T_map_cam = T_map_base @ self.camera.T_base_cam()
        target = T_map_cam[:3, 3] + T_map_cam[:3, 2]
        light = self.lighting.at(self.time, T_map_cam[:3, 3], target, self.lights_on())
        return self.camera.render(T_map_base, light, self.time, frame_id)

    # --- lifetime ---------------------------------------------------------------------------
    def close(self) -> None:
        """Save the device states (when kept in a file) and disconnect the pybullet client
        (idempotent)."""
        if self.client is not None and self.client >= 0:
            self.save_states()
            try:
                p.disconnect(self.client)
            except p.error:  # pragma: no cover - already gone
                pass
            self.client = -1

    def __enter__(self) -> "SimWorld":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"SimWorld({self.home.name!r}, seed={self.seed})"


def _rounded(states: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """States with floats to the millimetre (radian/1000): changes below that are not saved."""
    return {name: {k: round(v, 3) if isinstance(v, float) else v for k, v in state.items()}
            for name, state in states.items()}
