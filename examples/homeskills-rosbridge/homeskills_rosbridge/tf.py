"""A small TF buffer: the latest transform of every frame, from ``/tf`` and ``/tf_static``.

Enough for a robot whose frames form a tree (map → odom → base_link → … → tool / camera):
:meth:`TFBuffer.lookup` chains the latest transforms between two frames. It keeps no history,
so it answers "where is it now", not "where was it at time t" — the adapter only asks the former.
"""
from __future__ import annotations

import threading
import time

import numpy as np

from homeskills_rosbridge.messages import stamp_seconds, transform_matrix

__all__ = ["TFBuffer", "TFLookupError"]


class TFLookupError(LookupError):
    """Two frames are not connected in the TF tree (yet)."""


class TFBuffer:
    """Latest ``parent ← child`` transform per child frame; thread-safe."""

    def __init__(self, clock=time.time):
        self._edges: dict[str, tuple[str, np.ndarray, float, float]] = {}
        self._lock = threading.Lock()
        self._clock = clock

    def on_message(self, msg: dict, static: bool = False) -> None:
        """Take a ``tf2_msgs/TFMessage`` (as rosbridge delivers it); a static transform
        (``/tf_static``) never grows old."""
        received = float("inf") if static else self._clock()
        with self._lock:
            for t in msg.get("transforms", []):
                child = t["child_frame_id"].lstrip("/")
                parent = t["header"]["frame_id"].lstrip("/")
                self._edges[child] = (parent, transform_matrix(t["transform"]),
                                      stamp_seconds(t["header"]), received)

    def _chain(self, frame: str) -> list[str]:
        """``frame`` and its ancestors up to the root."""
        chain = [frame]
        while frame in self._edges:
            frame = self._edges[frame][0]
            if frame in chain:
                raise TFLookupError(f"TF has a loop through '{frame}'")
            chain.append(frame)
        return chain

    def _up_to(self, frame: str, ancestor: str) -> tuple[np.ndarray, float]:
        """T_ancestor_frame and the oldest receipt time of the edges it used."""
        T, oldest = np.eye(4), float("inf")
        while frame != ancestor:
            parent, T_parent_child, _, received = self._edges[frame]
            T, oldest, frame = T_parent_child @ T, min(oldest, received), parent
        return T, oldest

    def lookup(self, target: str, source: str) -> tuple[np.ndarray, float]:
        """``T_target_source`` (maps points in ``source`` into ``target``) and the age in
        seconds of the oldest non-static transform between them (0 for a static chain)."""
        target, source = target.lstrip("/"), source.lstrip("/")
        with self._lock:
            up_s, up_t = self._chain(source), self._chain(target)
            common = next((f for f in up_s if f in up_t), None)
            if common is None:
                raise TFLookupError(f"no TF path from '{source}' to '{target}' (their roots "
                                    f"are '{up_s[-1]}' and '{up_t[-1]}')")
            T_c_s, old_s = self._up_to(source, common)
            T_c_t, old_t = self._up_to(target, common)
        oldest = min(old_s, old_t)
        age = 0.0 if oldest == float("inf") else max(0.0, self._clock() - oldest)
        return np.linalg.inv(T_c_t) @ T_c_s, age

    def frames(self) -> list[str]:
        with self._lock:
            return sorted(set(self._edges) | {e[0] for e in self._edges.values()})
