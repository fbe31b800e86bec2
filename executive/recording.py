"""Recordings the Rerun viewer opens (``--record FILE.rrd``; needs the ``viz`` extra).

For every try: the camera image, the registered point cloud, the candidates coloured by their
SVM decision value (red: predicted failure, green: predicted success), the chosen point and the
outcome — what the paper's Fig. 9 shows — and the tree's status over time, on two timelines:
``tick`` (tree ticks over the whole command) and ``robot_time``. Open it with ``rerun FILE.rrd``.

Entities: ``world`` (the robot's base frame, z up), ``world/cloud``, ``world/candidates``,
``world/chosen``, ``world/camera`` (its pose) with ``world/camera/image`` (pinhole + RGB) and
``world/camera/image/candidates``; ``outcome`` (text log) and ``outcome/success`` (1/0);
``decision/chosen`` (the chosen candidate's decision value); ``tree/events`` (every status
change), ``tree/status`` (the whole tree, py_trees' display) and ``tree/root`` (1 success,
0 running, -1 failure).
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np
import py_trees

from executive.decisions import state_of
from homeskills.errors import ConfigError

__all__ = ["Recorder", "rerun_available", "decision_colors", "contents"]

_ANSI = re.compile(r"\x1b\[[0-9;]*m")
_ROOT_VALUE = {"SUCCESS": 1.0, "RUNNING": 0.0, "FAILURE": -1.0, "INVALID": 0.0}


def rerun_available() -> bool:
    try:
        import rerun  # noqa: F401
    except ImportError:
        return False
    return True


def decision_colors(decision: np.ndarray | None, n: int) -> np.ndarray:
    """(n, 3) uint8 colours: the decision value through a red-yellow-green map (±1 saturates);
    grey when there is no classifier yet."""
    if decision is None:
        return np.full((n, 3), 160, np.uint8)
    from matplotlib import colormaps
    t = (np.clip(np.asarray(decision, float), -1.0, 1.0) + 1.0) / 2.0
    return (colormaps["RdYlGn"](t)[:, :3] * 255).astype(np.uint8)


class Recorder:
    """A trace sink writing a Rerun ``.rrd`` file."""

    def __init__(self, path: str | Path, *, application: str = "homeskills",
                 recording_id: str | None = None):
        try:
            import rerun as rr
        except ImportError:
            raise ConfigError("--record needs the Rerun SDK: pip install 'homeskills[viz]'") \
                from None
        self.rr = rr
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.rec = rr.RecordingStream(application, recording_id=recording_id or self.path.stem)
        self.rec.save(str(self.path))
        self.rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        self._offset = 0            # ticks of the trees run before this one
        self._last_tick = 0
        self._frames: set[str] = set()

    # --- sink protocol ------------------------------------------------------------------------
    def on_tree(self, root: py_trees.behaviour.Behaviour, record: dict) -> None:
        self._offset += self._last_tick
        self._last_tick = 0
        self.rec.set_time("tick", sequence=self._offset)
        self.rec.log("tree/definition", self.rr.TextDocument(_tree_text(root)), static=False)

    def on_tick(self, root, tick: int, events: list[dict], nodes: dict[int, Any]) -> None:
        if not events:
            return
        self._last_tick = tick
        rr = self.rr
        self.rec.set_time("tick", sequence=self._offset + tick)
        t = events[0].get("time")
        if isinstance(t, (int, float)):
            self.rec.set_time("robot_time", duration=float(t))
        for event in events:
            if event["type"] == "status":
                level = {"FAILURE": "WARN", "SUCCESS": "INFO"}.get(event["status"], "DEBUG")
                self.rec.log("tree/events", rr.TextLog(
                    f"{event['status']:<8} {event['node']}"
                    f"{' — ' + event['message'] if event.get('message') else ''}", level=level))
            else:
                self._decision(event, nodes.get(event["id"]))
        if any(e["type"] == "status" and e["status"] != "RUNNING" for e in events):
            self.rec.log("tree/status", rr.TextDocument(_tree_text(root)))
        self.rec.log("tree/root", rr.Scalars([_ROOT_VALUE.get(root.status.value, 0.0)]))

    def close(self) -> None:
        self.rec.flush()
        self.rec.disconnect()

    # --- decisions ----------------------------------------------------------------------------
    def _decision(self, event: dict, node: Any) -> None:
        state = state_of(node) if node is not None else None
        if state is None:
            return
        if event["step"] == "perceive" and state.capture is not None:
            self._capture(state.capture)
        elif event["step"] == "select" and state.capture is not None:
            self._selection(state, event)
        elif event["step"] == "act":
            rr = self.rr
            text = (f"{event['skill']} on {event['device']}: "
                    f"{'success' if event['success'] else 'failure'}"
                    f"{' — ' + event['reason'] if event.get('reason') else ''}")
            self.rec.log("outcome", rr.TextLog(text, level="INFO" if event["success"] else "WARN"))
            self.rec.log("outcome/success", rr.Scalars([1.0 if event["success"] else 0.0]))
            if event.get("point") is not None:
                color = [40, 200, 60] if event["success"] else [220, 40, 40]
                self.rec.log("world/chosen", rr.Points3D([event["point"]], colors=[color],
                                                         radii=[0.012]))

    def _capture(self, capture: Any) -> None:
        rr, frame, cloud = self.rr, capture.frame, capture.cloud
        rgb = np.asarray(frame.rgb)
        h, w = rgb.shape[:2]
        T = np.asarray(frame.T_base_cam, float)
        self.rec.log("world/camera", rr.Transform3D(translation=T[:3, 3], mat3x3=T[:3, :3]))
        self.rec.log("world/camera/image", rr.Pinhole(image_from_camera=np.asarray(frame.K),
                                                      resolution=[w, h],
                                                      camera_xyz=rr.ViewCoordinates.RDF))
        self.rec.log("world/camera/image", rr.Image(rgb))
        u, v = cloud.pixels[:, 0], cloud.pixels[:, 1]
        self.rec.log("world/cloud", rr.Points3D(cloud.points, colors=rgb[v, u], radii=0.002))
        self._candidates(capture, None)

    def _selection(self, state: Any, event: dict) -> None:
        self._candidates(state.capture, state.decision)
        self.rec.log("world/chosen", self.rr.Points3D([event["point"]], colors=[[255, 220, 0]],
                                                      radii=[0.012]))
        if event.get("value") is not None:
            self.rec.log("decision/chosen", self.rr.Scalars([float(event["value"])]))

    def _candidates(self, capture: Any, decision: np.ndarray | None) -> None:
        colors = decision_colors(decision, len(capture.indices))
        self.rec.log("world/candidates", self.rr.Points3D(capture.points, colors=colors,
                                                          radii=0.004))
        self.rec.log("world/camera/image/candidates", self.rr.Points2D(
            capture.cloud.pixels[capture.indices], colors=colors, radii=2.0))


def _tree_text(root: py_trees.behaviour.Behaviour) -> str:
    return _ANSI.sub("", py_trees.display.unicode_tree(root, show_status=True))


def contents(path: str | Path) -> dict[str, dict]:
    """What a recording holds, read back with the Rerun SDK: per entity path, its rows, its
    components and its timelines (``python -m executive.recording FILE.rrd`` prints it)."""
    import rerun as rr
    out: dict[str, dict] = {}
    for chunk in rr.chunk.RrdReader(str(path)).stream():
        entry = out.setdefault(chunk.entity_path, {"rows": 0, "components": set(),
                                                   "timelines": set()})
        entry["rows"] += chunk.num_rows
        entry["timelines"] |= set(chunk.timeline_names)
        names = chunk.to_record_batch().schema.names
        entry["components"] |= {n for n in names if ":" in n}
    return out


def main(argv: list[str] | None = None) -> int:
    import argparse
    import sys
    p = argparse.ArgumentParser(prog="python -m executive.recording",
                                description="List what a Rerun recording written with --record "
                                            "holds (entity, rows, components, timelines).")
    p.add_argument("file", help="a .rrd file")
    args = p.parse_args(argv)
    if not rerun_available():
        print("error: reading a recording needs the Rerun SDK: pip install 'homeskills[viz]'",
              file=sys.stderr)
        return 2
    if not Path(args.file).is_file():
        print(f"error: {args.file}: no such file", file=sys.stderr)
        return 2
    for entity, entry in sorted(contents(args.file).items()):
        comps = ", ".join(sorted(c.split(":", 1)[1] if ":" in c else c
                                 for c in entry["components"]))
        print(f"{entity:<34} {entry['rows']:>5} rows  [{', '.join(sorted(entry['timelines']))}]"
              f"  {comps}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
