"""One rosbridge connection (roslibpy): the latest message of each topic, publishers, actions.

roslibpy delivers messages on its own thread; everything here only stores them, so a robot
motion can *poll* the bridge once per control tick without blocking. Actions are ROS 2 actions
through rosbridge's ``send_action_goal`` / ``cancel_action_goal`` operations.
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field
from typing import Any, Callable

from skills.errors import RobotError

__all__ = ["Bridge", "Goal", "SUCCEEDED", "CANCELED", "ABORTED"]

SUCCEEDED, CANCELED, ABORTED = 4, 5, 6          # action_msgs/GoalStatus
_STATUS_NAMES = {0: "unknown", 1: "accepted", 2: "executing", 3: "canceling", 4: "succeeded",
                 5: "canceled", 6: "aborted"}


@dataclass
class Goal:
    """One action goal in flight: its feedback and, once done, its status and result."""

    action: str
    goal_id: str = ""
    feedback: dict = field(default_factory=dict)
    status: int | None = None          # set when the result (or an error) arrived
    result: dict = field(default_factory=dict)
    error: str = ""
    _client: Any = None

    @property
    def done(self) -> bool:
        return self.status is not None

    @property
    def succeeded(self) -> bool:
        return self.status == SUCCEEDED

    @property
    def status_name(self) -> str:
        return _STATUS_NAMES.get(self.status, str(self.status))

    def cancel(self) -> None:
        """Ask the action server to cancel (no-op when already done)."""
        if not self.done and self._client is not None and self.goal_id:
            self._client.cancel_goal(self.goal_id)


class Bridge:
    """A connected rosbridge client. ``RobotError`` when no server answers in ``timeout`` s."""

    def __init__(self, host: str, port: int, *, timeout: float = 5.0):
        import roslibpy
        self._roslibpy = roslibpy
        self.url = f"ws://{host}:{port}"
        self.ros = roslibpy.Ros(host=host, port=int(port))
        try:
            self.ros.run(timeout=timeout)
        except Exception as exc:          # roslibpy raises RosTimeoutError, or a socket error
            self.ros.factory.stopTrying()
            raise RobotError(f"no rosbridge server answers at {self.url} within {timeout:g} s "
                             f"({type(exc).__name__}); is rosbridge_server running there?"
                             ) from None
        self._lock = threading.Lock()
        self._latest: dict[str, tuple[dict, float]] = {}
        self._topics: list[Any] = []
        self._publishers: dict[str, Any] = {}
        self._actions: dict[str, Any] = {}

    # --- topics -----------------------------------------------------------------------------
    def subscribe(self, topic: str, msg_type: str,
                  callback: Callable[[dict], None] | None = None) -> None:
        """Keep the latest message of ``topic`` (and pass each to ``callback``)."""
        sub = self._roslibpy.Topic(self.ros, topic, msg_type, queue_length=1)

        def on_message(msg: dict) -> None:
            with self._lock:
                self._latest[topic] = (msg, time.time())
            if callback is not None:
                callback(msg)
        sub.subscribe(on_message)
        self._topics.append(sub)

    def latest(self, topic: str) -> tuple[dict, float] | None:
        """The latest message of a subscribed topic and when it arrived (wall time), or None."""
        with self._lock:
            return self._latest.get(topic)

    def publish(self, topic: str, msg_type: str, msg: dict) -> None:
        pub = self._publishers.get(topic)
        if pub is None:
            pub = self._publishers[topic] = self._roslibpy.Topic(self.ros, topic, msg_type)
            pub.advertise()
        pub.publish(self._roslibpy.Message(msg))

    # --- actions ----------------------------------------------------------------------------
    def send_goal(self, action: str, action_type: str, goal: dict) -> Goal:
        """Send a ROS 2 action goal; the returned :class:`Goal` fills in as the server answers."""
        client = self._actions.get(action)
        if client is None:
            client = self._actions[action] = self._roslibpy.ActionClient(self.ros, action,
                                                                        action_type)
        handle = Goal(action, _client=client)

        def on_result(result) -> None:
            handle.result = dict(result.get("values") or {})
            status = result.get("status")
            handle.status = int(getattr(status, "value", status if status is not None else 0))

        def on_feedback(feedback) -> None:
            handle.feedback = dict(feedback)

        def on_error(error) -> None:
            status = error.get("status") if isinstance(error, dict) else None
            handle.error = str(error.get("values", error) if isinstance(error, dict) else error)
            handle.status = int(getattr(status, "value", ABORTED) if status is not None
                                else ABORTED)
        handle.goal_id = client.send_goal(self._roslibpy.Goal(goal), on_result, on_feedback,
                                          on_error)
        return handle

    # --- lifetime ---------------------------------------------------------------------------
    @property
    def connected(self) -> bool:
        return bool(self.ros.is_connected)

    def close(self) -> None:
        for sub in self._topics:
            try:
                sub.unsubscribe()
            except Exception:
                pass
        for pub in self._publishers.values():
            try:
                pub.unadvertise()
            except Exception:
                pass
        self.ros.factory.stopTrying()     # a closed bridge must not reconnect by itself
        try:
            self.ros.close()
        except Exception:
            pass
