"""A minimal test bench for the devices, the arm and the built-in skills.

One pybullet client with a floor, a wall, one device and the arm, seen by a fixed head camera.
``BenchRobot`` implements the parts of ``skills.Robot`` the skills use; its ``capture`` renders a
real (small) TinyRenderer image whose lighting follows the device's room light. The base stands
still at the map origin facing +x; the device faces it from ``distance`` metres away.
"""
from __future__ import annotations

import types
from dataclasses import dataclass

import numpy as np
import pybullet as p

from perception.frame import Frame
from skills.robot import Pose2D
from worlds.arm import Arm
from worlds.bench import really_changed, run_to_end
from worlds.devices import build_device
from worlds.engine import PHYSICS_DT, new_client

DEVICE_SIZES = {"toggle": (0.07, 0.11), "rocker": (0.07, 0.11), "drawer": (0.46, 0.20)}
DEVICE_HEIGHTS = {"toggle": 1.15, "rocker": 1.15, "drawer": 0.62}
HEAD = np.array([0.0, 0.0, 1.35])


@dataclass
class Lighting:
    """TinyRenderer light coefficients for a room with the light on or off."""

    on_ambient: float = 0.65
    on_diffuse: float = 0.45
    off_ambient: float = 0.30
    off_diffuse: float = 0.20
    drift: float = 0.02


class BenchWorld:
    """Floor + wall + one device + arm, with ground truth for the tests."""

    def __init__(self, kind: str, *, seed: int = 0, image_size=(80, 60), distance: float = 0.62,
                 execution_noise: float | None = None, mechanics=None):
        from worlds.arm import ArmConfig
        self.client = c = new_client(seed)
        self.rng = np.random.default_rng(seed)
        self.time = 0.0
        self.image_size = image_size
        self.lighting = Lighting()
        self.T_map_base = np.eye(4)
        height = DEVICE_HEIGHTS[kind]
        T = np.eye(4)
        T[:3, :3] = [[-1, 0, 0], [0, -1, 0], [0, 0, 1]]    # device +x points back at the robot
        T[:3, 3] = [distance, 0.0, height]
        self.T_map_device = T
        spec = types.SimpleNamespace(name=f"bench-{kind}", kind=kind, size=DEVICE_SIZES[kind],
                                     mechanics=mechanics, appearance=None)
        self.device = build_device(c, spec, T)
        back = distance + (getattr(self.device.mechanics, "plate_thickness", 0.0)
                           if kind != "drawer" else self.device.mechanics.cabinet_depth + 0.02)
        wall = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.05, 2, 1.5], physicsClientId=c)
        wall_vis = p.createVisualShape(p.GEOM_BOX, halfExtents=[0.05, 2, 1.5],
                                       rgbaColor=[0.80, 0.78, 0.72, 1], physicsClientId=c)
        self.wall = p.createMultiBody(0, wall, wall_vis, [back + 0.05, 0, 1.5],
                                      physicsClientId=c)
        floor = p.createCollisionShape(p.GEOM_BOX, halfExtents=[3, 3, 0.05], physicsClientId=c)
        floor_vis = p.createVisualShape(p.GEOM_BOX, halfExtents=[3, 3, 0.05],
                                        rgbaColor=[0.55, 0.45, 0.35, 1], physicsClientId=c)
        self.floor = p.createMultiBody(0, floor, floor_vis, [0, 0, -0.05], physicsClientId=c)
        config = ArmConfig() if execution_noise is None else ArmConfig(
            execution_noise=execution_noise)
        self.arm = Arm(c, self.step, lambda: self.T_map_base, self.rng, config)
        self.robot = BenchRobot(self)
        self.state_id = p.saveState(physicsClientId=c)

    def step(self, n: int) -> None:
        for _ in range(n):
            self.device.before_step()
            p.stepSimulation(physicsClientId=self.client)
            self.time += PHYSICS_DT

    def reset(self, **state) -> None:
        """Put the device in ``state`` and park the arm at home."""
        self.arm.stop()
        p.restoreState(self.state_id, physicsClientId=self.client)
        self.device.set_state(**state)
        self.arm.on_base_moved()

    def ground_truth(self) -> dict:
        return self.device.state()

    def device_point(self, y: float, z: float, x: float = 0.0) -> np.ndarray:
        """A point given in the device frame (y lateral, z up, x out of the face), in the base
        frame (identical to the map frame here)."""
        return (self.T_map_device @ np.array([x, y, z, 1.0]))[:3]

    def render(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        w, h = self.image_size
        target = self.T_map_device[:3, 3]
        fov_h = 45.0
        fov_v = float(np.degrees(2 * np.arctan(np.tan(np.radians(fov_h / 2)) * h / w)))
        near, far = 0.05, 5.0
        view = p.computeViewMatrix(HEAD.tolist(), target.tolist(), [0, 0, 1])
        proj = p.computeProjectionMatrixFOV(fov_v, w / h, near, far)
        light = self.device.light_on()
        lt = self.lighting
        jitter = 1.0 + self.rng.uniform(-lt.drift, lt.drift)
        ambient = (lt.on_ambient if light or light is None else lt.off_ambient) * jitter
        diffuse = (lt.on_diffuse if light or light is None else lt.off_diffuse) * jitter
        _, _, rgba, depth_buf, _ = p.getCameraImage(
            w, h, view, proj, renderer=p.ER_TINY_RENDERER, shadow=0,
            lightDirection=[-1.0, 0.3, 2.0], lightAmbientCoeff=ambient,
            lightDiffuseCoeff=diffuse, lightSpecularCoeff=0.0, physicsClientId=self.client)
        rgb = np.asarray(rgba, np.uint8).reshape(h, w, 4)[:, :, :3].copy()
        d = np.asarray(depth_buf, np.float32).reshape(h, w)
        depth = far * near / (far - (far - near) * d)
        f = (w / 2) / np.tan(np.radians(fov_h / 2))
        K = np.array([[f, 0, w / 2], [0, f, h / 2], [0, 0, 1]])
        V = np.asarray(view).reshape(4, 4).T            # world → OpenGL camera
        T_cam_gl = np.diag([1.0, -1.0, -1.0, 1.0])       # OpenGL camera → optical camera
        T_base_cam = np.linalg.inv(T_cam_gl @ V)
        return rgb, depth, K, T_base_cam

    def close(self) -> None:
        p.disconnect(self.client)


class BenchRobot:
    """The Robot protocol on the bench: a fixed base, the arm, a head camera."""

    def __init__(self, world: BenchWorld):
        self.world = world
        self.arm = world.arm

    def estimated_pose(self) -> Pose2D:
        return Pose2D(0.0, 0.0, 0.0)

    def navigate_to(self, pose):                      # the bench base never moves
        raise NotImplementedError("the bench robot cannot drive")

    def look_at(self, point_base):
        return
        yield

    def capture(self) -> Frame:
        rgb, depth, K, T = self.world.render()
        return Frame(rgb=rgb, depth=depth, K=K, T_base_cam=T, stamp=self.world.time)

    def time(self) -> float:
        return self.world.time

    def __getattr__(self, name):      # reachable, move_tool, set_gripper, ... come from the arm
        return getattr(self.arm, name)


# --- helpers the tests share -----------------------------------------------------------------

START_STATE = {"light_switch.up": {"on": False}, "light_switch.down": {"on": True},
               "rocker.on": {"on": False}, "rocker.off": {"on": True},
               "drawer.open": {"open": 0.0}, "drawer.close": {"open": 0.25}}
KIND_OF = {"light_switch": "toggle", "rocker": "rocker", "drawer": "drawer"}


def run_skill(robot, skill, point):
    """Execute a skill to the end; return (Outcome, ticks)."""
    return run_to_end(skill.execute(robot, np.asarray(point, float)))


def probe(world, skill, ys, zs):
    """Run ``skill`` at every (y, z) of a grid on the device face, each from its start state.

    Returns (verified, truth): boolean arrays indexed [row (z), column (y)].
    """
    verified = np.zeros((len(zs), len(ys)), bool)
    truth = np.zeros_like(verified)
    for i, z in enumerate(zs):
        for j, y in enumerate(ys):
            world.reset(**START_STATE[skill.name])
            before = world.ground_truth()
            outcome, _ = run_skill(world.robot, skill, world.device_point(y, z))
            verified[i, j] = outcome.success
            truth[i, j] = really_changed(skill.name, before, world.ground_truth())
    return verified, truth


def format_map(verified, truth, ys, zs, title: str) -> str:
    """ASCII map, top row = highest z: '#' verified success, '.' failure, '!' disagreement."""
    lines = [title, "z\\y (cm) " + " ".join(f"{y * 100:4.1f}" for y in ys)]
    for i in reversed(range(len(zs))):
        cells = []
        for j in range(len(ys)):
            v, t = verified[i, j], truth[i, j]
            cells.append("   #" if v and t else "   ." if not v and not t else "   !")
        lines.append(f"{zs[i] * 100:+9.1f} " + " ".join(cells))
    return "\n".join(lines)
