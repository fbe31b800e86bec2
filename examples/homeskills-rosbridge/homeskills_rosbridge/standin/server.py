"""A stand-in for ``rosbridge_server``: the rosbridge v2 JSON protocol over a real websocket.

It answers the operations roslibpy sends — ``advertise``, ``unadvertise``, ``publish``,
``subscribe``, ``unsubscribe``, ``call_service``, ``send_action_goal``, ``cancel_action_goal``
(ROS 2 actions) — and publishes what a robot would: ``/tf`` (map → base_link → tool_link),
``/tf_static`` (base_link → camera_optical_frame, sent to each new subscriber, as a latched
topic is), the wrist wrench, joint states, a colour image, a registered depth image (32FC1) and
the camera info. Action servers: Nav2 ``NavigateToPose``, ``GripperCommand``, ``PointHead``.

It is a test fixture and a way to try the adapter without a robot; it is not ROS. Run it with
``python -m homeskills_rosbridge.standin --port 9090``.
"""
from __future__ import annotations

import asyncio
import base64
import json
import threading
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from homeskills_rosbridge.standin.model import CAMERA_IN_BASE, R_BASE_OPTICAL, StandInRobot

__all__ = ["StandInServer", "TOPICS"]

TOPICS = {"servo": "/servo_node/delta_twist_cmds", "wrench": "/wrist_wrench",
          "joints": "/joint_states", "rgb": "/camera/color/image_raw",
          "depth": "/camera/aligned_depth_to_color/image_raw",
          "info": "/camera/color/camera_info"}
PHYSICS_HZ, TF_EVERY, CAMERA_EVERY = 100, 2, 10


def _quaternion(R: np.ndarray) -> dict:
    """Unit quaternion of a rotation matrix (for the camera's static transform)."""
    w = np.sqrt(max(0.0, 1 + R[0, 0] + R[1, 1] + R[2, 2])) / 2
    x = np.copysign(np.sqrt(max(0.0, 1 + R[0, 0] - R[1, 1] - R[2, 2])) / 2, R[2, 1] - R[1, 2])
    y = np.copysign(np.sqrt(max(0.0, 1 - R[0, 0] + R[1, 1] - R[2, 2])) / 2, R[0, 2] - R[2, 0])
    z = np.copysign(np.sqrt(max(0.0, 1 - R[0, 0] - R[1, 1] + R[2, 2])) / 2, R[1, 0] - R[0, 1])
    return {"x": float(x), "y": float(y), "z": float(z), "w": float(w)}


def _header(frame: str, now: float) -> dict:
    sec = int(now)
    return {"frame_id": frame, "stamp": {"sec": sec, "nanosec": int((now - sec) * 1e9)}}


def _transform(parent: str, child: str, xyz, quat: dict, now: float) -> dict:
    return {"header": _header(parent, now), "child_frame_id": child,
            "transform": {"translation": dict(zip("xyz", map(float, xyz))), "rotation": quat}}


@dataclass(eq=False)
class _Client:
    ws: Any
    topics: set = field(default_factory=set)


class StandInServer:
    """The stand-in on ``ws://127.0.0.1:port`` (port 0: a free one), in a background thread.

    ``received`` logs every operation a client sent, for tests; ``muted`` holds topics it
    stops publishing; ``model`` is the simulated robot. Use as a context manager or ``start()`` / ``stop()``.
    """

    def __init__(self, port: int = 0, *, host: str = "127.0.0.1",
                 model: StandInRobot | None = None):
        self.host, self.port = host, port
        self.model = model or StandInRobot()
        self.received: list[dict] = []
        self.muted: set[str] = set()          # topics it stops publishing (a dead driver)
        self._clients: set[_Client] = set()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._thread: threading.Thread | None = None
        self._ready = threading.Event()
        self._stopping: asyncio.Event | None = None

    # --- lifetime ---------------------------------------------------------------------------
    def start(self) -> "StandInServer":
        self._thread = threading.Thread(target=self._run, name="rosbridge-standin", daemon=True)
        self._thread.start()
        if not self._ready.wait(10):
            raise RuntimeError("the rosbridge stand-in did not start")
        return self

    def stop(self) -> None:
        if self._loop is not None and self._stopping is not None:
            self._loop.call_soon_threadsafe(self._stopping.set)
        if self._thread is not None:
            self._thread.join(10)

    def __enter__(self) -> "StandInServer":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

    def ops(self, op: str) -> list[dict]:
        """The operations of one kind received so far."""
        return [m for m in list(self.received) if m.get("op") == op]

    def _run(self) -> None:
        asyncio.run(self._main())

    async def _main(self) -> None:
        from websockets.asyncio.server import serve
        self._loop = asyncio.get_running_loop()
        self._stopping = asyncio.Event()
        async with serve(self._serve, self.host, self.port, max_size=None) as server:
            self.port = server.sockets[0].getsockname()[1]
            physics = asyncio.create_task(self._physics())
            self._ready.set()
            await self._stopping.wait()
            physics.cancel()

    # --- protocol ---------------------------------------------------------------------------
    async def _serve(self, ws) -> None:
        client = _Client(ws)
        self._clients.add(client)
        try:
            async for raw in ws:
                msg = json.loads(raw)
                self.received.append(msg)
                await self._dispatch(client, msg)
        except Exception:                 # a client that went away mid-message
            pass
        finally:
            self._clients.discard(client)

    async def _dispatch(self, client: _Client, msg: dict) -> None:
        op, now = msg.get("op"), time.time()
        if op == "subscribe":
            client.topics.add(msg["topic"])
            if msg["topic"] == "/tf_static":
                await self._send(client, {"op": "publish", "topic": "/tf_static",
                                          "msg": self._static_tf(now)})
        elif op == "unsubscribe":
            client.topics.discard(msg["topic"])
        elif op == "publish":
            if msg["topic"] == TOPICS["servo"]:
                self.model.command_twist(msg["msg"], now)
            await self._publish(msg["topic"], msg["msg"], skip=client)
        elif op == "send_action_goal":
            goal = self.model.start_goal(msg["id"], msg["action"], msg.get("args", {}), now)
            goal.client = client
        elif op == "cancel_action_goal":
            self.model.cancel(msg["id"])
        elif op == "call_service":
            await self._send(client, {"op": "service_response", "id": msg.get("id"),
                                      "service": msg.get("service"), "result": False,
                                      "values": "the stand-in offers no services"})
        # advertise / unadvertise: nothing to do; the topic's type is in the message

    async def _send(self, client: _Client, msg: dict) -> None:
        try:
            await client.ws.send(json.dumps(msg))
        except Exception:
            self._clients.discard(client)

    async def _publish(self, topic: str, msg: dict, skip: _Client | None = None) -> None:
        if topic in self.muted:
            return
        for client in list(self._clients):
            if client is not skip and topic in client.topics:
                await self._send(client, {"op": "publish", "topic": topic, "msg": msg})

    # --- the robot's side -------------------------------------------------------------------
    async def _physics(self) -> None:
        dt, k = 1.0 / PHYSICS_HZ, 0
        while True:
            now = time.time()
            self.model.step(dt, now)
            ending = any(goal.status != 2 for goal in self.model.goals.values())
            if k % TF_EVERY == 0 or ending:
                # TF goes out before a goal's result, as on a robot whose localisation is current
                # when Nav2 reports success: a client reading TF on the result sees the pose
                # that ended the goal, not one 20 ms stale.
                await self._publish("/tf", self._tf(now))
            await self._goal_messages()
            await self._publish(TOPICS["wrench"], self._wrench(now))
            if k % TF_EVERY == 0:
                await self._publish(TOPICS["joints"], {
                    "header": _header("", now), "name": ["gripper_finger_joint"],
                    "position": [self.model.finger], "velocity": [], "effort": []})
            if k % CAMERA_EVERY == 0:
                await self._camera(now)
            k += 1
            await asyncio.sleep(max(0.0, dt - (time.time() - now)))

    async def _goal_messages(self) -> None:
        for goal_id, goal in list(self.model.goals.items()):
            client = goal.client
            if client is None:
                continue
            if goal.feedback is not None and goal.status == 2:
                await self._send(client, {"op": "action_feedback", "id": goal_id,
                                          "action": goal.action, "values": goal.feedback})
                goal.feedback = None
            if goal.status != 2:
                await self._send(client, {"op": "action_result", "id": goal_id,
                                          "action": goal.action, "values": goal.result,
                                          "status": goal.status, "result": goal.status == 4})
                del self.model.goals[goal_id]

    def _tf(self, now: float) -> dict:
        x, y, th = self.model.base
        yaw = {"x": 0.0, "y": 0.0, "z": float(np.sin(th / 2)), "w": float(np.cos(th / 2))}
        ident = {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}
        return {"transforms": [_transform("map", "base_link", (x, y, 0.0), yaw, now),
                               _transform("base_link", "tool_link", self.model.tool, ident, now)]}

    def _static_tf(self, now: float) -> dict:
        return {"transforms": [_transform("base_link", "camera_optical_frame", CAMERA_IN_BASE,
                                          _quaternion(R_BASE_OPTICAL), now)]}

    def _wrench(self, now: float) -> dict:
        f = self.model.force()
        return {"header": _header("tool_link", now),
                "wrench": {"force": dict(zip("xyz", map(float, f))),
                           "torque": {"x": 0.0, "y": 0.0, "z": 0.0}}}

    async def _camera(self, now: float) -> None:
        rgb, depth = self.model.images()
        h, w = depth.shape
        header = _header("camera_optical_frame", now)
        await self._publish(TOPICS["rgb"], {
            "header": header, "height": h, "width": w, "encoding": "rgb8", "is_bigendian": 0,
            "step": w * 3, "data": base64.b64encode(rgb.tobytes()).decode()})
        await self._publish(TOPICS["depth"], {
            "header": header, "height": h, "width": w, "encoding": "32FC1", "is_bigendian": 0,
            "step": w * 4, "data": base64.b64encode(depth.astype("<f4").tobytes()).decode()})
        await self._publish(TOPICS["info"], {
            "header": header, "height": h, "width": w, "distortion_model": "plumb_bob",
            "d": [0.0] * 5, "k": self.model.camera_matrix().ravel().tolist(),
            "r": [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0], "p": [0.0] * 12})
