"""What a skill learned across a device's face, beside where it really works.

``python -m benchmarks.bench_face_map RUN [RUN ...] --device NAME --skill NAME [--picture PNG]``
takes each evaluation folder's trained store of the device (``RUN`` is one seed's folder, e.g.
``out/E/seed-1``; the trials' examples are left out, as :mod:`benchmarks.bench_lifelong` does)
and, from one capture at the parking pose, evaluates its classifier on a grid across the face
(lateral × height around the first run's located reference, at its depth), with the labels
the tour and practice left there and the point execution picks from that capture. Once, it also
runs the skill at every grid point from the device's start state and reads the simulator's
ground truth: where the skill really works from there. Reported per run: the labels, the grid
cells predicted to succeed and how many of them really do, the deepest labelled success's
distance from every failure, and whether the skill works within 1 cm of the execution point.
Needs geometry features (``classifier_features`` ``"geometry"``, the default).
"""
from __future__ import annotations

import argparse
import json
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["FaceMap", "face_map", "true_map", "to_markdown", "main"]

CM = 0.01


@dataclass
class FaceMap:
    """One run's classifier over the face grid, its labels, its execution point."""

    run: str
    decision: np.ndarray          # (len(heights), len(laterals))
    labelled: np.ndarray          # (n, 3) relative to the located reference
    labels: np.ndarray            # (n,) bool
    chosen: np.ndarray            # (3,) the execution point, relative to the reference
    reason: str
    face: np.ndarray | None = None    # (cells, 3) the grid on the seen surface, relative to it

    def deepest_success(self) -> float:
        """The labelled success farthest from every labelled failure: its distance (m)."""
        ok, bad = self.labelled[self.labels], self.labelled[~self.labels]
        if not len(ok) or not len(bad):
            return float("nan")
        return float(max(np.linalg.norm(bad - p, axis=1).min() for p in ok))


def _settings_and_store(run: Path, device: str, folder: Path, home: str | None):
    from benchmarks.bench_lifelong import trained_copy
    from executive.evaluation.config import EvalConfig
    from executive.evaluation.device import make_settings
    results = [json.loads(f.read_text()) for f in sorted((run / "results").glob("*.json"))]
    found = [r for r in results if r["device"] == device and home in (None, r["home"])]
    if len(found) != 1:
        where = f"'{device}'" + (f" in '{home}'" if home else "")
        raise SystemExit(f"{run}: {len(found)} results for {where}"
                         + (" — name its home with --world" if found else ""))
    result = found[0]
    cfg = EvalConfig.from_dict(result["config"])
    store = trained_copy(run / "stores" / f"{result['home']}__{device}.sqlite", folder)
    return result["home"], cfg, make_settings(cfg), store


def _open_at_parking(run: Path, device: str, skill: str, folder: Path, home: str | None):
    from executive.evaluation.worldops import start_state
    from executive.wiring import open_session
    home, cfg, settings, store = _settings_and_store(run, device, folder, home)
    if settings.classifier_features != "geometry":
        raise SystemExit(f"{run}: the face map needs classifier_features=geometry")
    session = open_session(home, store, seed=cfg.seed, image_size=tuple(cfg.image_size),
                           settings=settings, persist_world=False)
    stop = session.home.tour_stop(device)
    kind, pair = session.home.devices[device].kind, tuple(stop.skills)
    session.world.place_robot(stop.parking_pose)
    session.world.set_device_state(device, **start_state(kind, pair, skill))
    return session, cfg, kind, pair


def _grid(laterals: np.ndarray, heights: np.ndarray) -> np.ndarray:
    """(len(heights) · len(laterals), 3) offsets from the reference: depth 0, lateral, up."""
    h, y = np.meshgrid(heights, laterals, indexing="ij")
    return np.column_stack([np.zeros(h.size), y.ravel(), h.ravel()])


def on_face(grid: np.ndarray, cloud_points: np.ndarray, located: np.ndarray,
            reach: float = 0.06) -> np.ndarray:
    """The grid's offsets moved in depth onto the surface the camera saw: each takes the depth
    of the cloud point nearest to it across the face (lateral, height), among the points
    within ``reach`` of the located reference in depth."""
    from scipy.spatial import cKDTree
    rel = np.asarray(cloud_points, float) - located
    rel = rel[np.all(np.isfinite(rel), axis=1) & (np.abs(rel[:, 0]) <= reach)]
    if not len(rel):
        return grid
    nearest = cKDTree(rel[:, 1:]).query(grid[:, 1:], k=1)[1]
    return np.column_stack([rel[nearest, 0], grid[:, 1:]])


def face_map(run: Path, device: str, skill: str, laterals: np.ndarray, heights: np.ndarray,
             anchor: np.ndarray | None = None, home: str | None = None
             ) -> tuple[FaceMap, np.ndarray]:
    """The run's :class:`FaceMap` and its located reference (base frame, at the parking pose).

    The grid (on the surface the capture saw, :func:`on_face`), the labels and the execution
    point are relative to ``anchor`` (base frame; the run's own located reference when None):
    every run's tour cuts its own landmark, so their references differ by millimetres or more,
    and one anchor puts all runs on the same points."""
    from executive.evaluation.views import look
    from executive.nodes.select import execution_point
    with tempfile.TemporaryDirectory() as tmp:
        session, cfg, _, _ = _open_at_parking(run, device, skill, Path(tmp), home)
        try:
            capture = look(session, device, skill, cfg.candidates_runtime,
                           np.random.default_rng(cfg.seed))
            if capture.located is None:
                raise SystemExit(f"{run}: the capture from the parking pose did not locate "
                                 f"'{device}'")
            reference = np.asarray(capture.located, float)
            anchor = reference if anchor is None else np.asarray(anchor, float)
            model = session.models.get(device, skill)
            grid = on_face(_grid(laterals, heights) + (anchor - reference),
                           capture.cloud.points, reference)
            decision = model.decision_function(
                session.settings.feature_space().transform(None, grid, None))
            i, reason = execution_point(session.settings, capture.points,
                                        model.decision_function(capture.features))
            points, references, labels = session.store.example_positions(device, skill)
            located = np.all(np.isfinite(references), axis=1)
            shift = reference - anchor
            result = FaceMap(str(run), np.asarray(decision).reshape(len(heights), -1),
                             (points - references)[located] + shift,
                             labels[located].astype(bool), capture.points[i] - anchor, reason,
                             grid + shift)
            return result, reference
        finally:
            session.close()


def true_map(run: Path, device: str, skill: str, reference: np.ndarray, face: np.ndarray,
             shape: tuple[int, int], home: str | None = None) -> np.ndarray:
    """Whether ``skill`` really works at each of the ``face`` offsets from ``reference`` (base
    frame at the parking pose), each try from the device's start state (the simulator's ground
    truth), as a ``shape`` grid."""
    from executive.evaluation.views import execute_at
    from executive.evaluation.worldops import goal_reached, start_state
    with tempfile.TemporaryDirectory() as tmp:
        session, _, kind, pair = _open_at_parking(run, device, skill, Path(tmp), home)
        parking = session.home.tour_stop(device).parking_pose
        try:
            works = []
            for offset in face:
                session.world.place_robot(parking)
                session.world.set_device_state(device, **start_state(kind, pair, skill))
                execute_at(session, device, skill, reference + offset)
                works.append(goal_reached(kind, pair, skill,
                                          session.world.ground_truth(device)))
            return np.asarray(works, bool).reshape(shape)
        finally:
            session.close()


def _near(grid_truth: np.ndarray, laterals, heights, point: np.ndarray, radius: float) -> float:
    """The share of grid points within ``radius`` (across the face) of ``point`` that work."""
    offsets = _grid(laterals, heights)
    near = np.linalg.norm(offsets[:, 1:] - point[1:], axis=1) <= radius
    return float(grid_truth.ravel()[near].mean()) if near.any() else float("nan")


def to_markdown(maps: list[FaceMap], truth: np.ndarray, laterals, heights) -> str:
    lines = ["| run | labels (successes) | grid cells predicted to succeed | of them really "
             "working | deepest success from every failure | works within 1 cm of the "
             "execution point |", "|---|---|---|---|---|---|"]
    for m in maps:
        predicted = m.decision > 0
        really = (truth & predicted).sum()
        share = f"{really}/{predicted.sum()}" if predicted.any() else "0/0"
        lines.append(f"| {m.run} | {len(m.labels)} ({m.labels.sum()}) | {predicted.sum()} of "
                     f"{predicted.size} | {share} | {m.deepest_success() * 100:.1f} cm | "
                     f"{_near(truth, laterals, heights, m.chosen, CM):.0%} |")
    lines.append("")
    lines.append(f"The skill really works at {truth.sum()} of {truth.size} grid cells "
                 f"({laterals[0] * 100:.1f}…{laterals[-1] * 100:.1f} cm across, "
                 f"{heights[0] * 100:.1f}…{heights[-1] * 100:.1f} cm up, from the parking pose).")
    return "\n".join(lines)


def picture(path: Path, maps: list[FaceMap], truth: np.ndarray, laterals, heights,
            title: str) -> None:
    """One panel per run: where the classifier predicts success (shaded by its decision), the
    true success region's outline, the labels and the execution point."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    extent = [laterals[0] * 100, laterals[-1] * 100, heights[0] * 100, heights[-1] * 100]
    fig, axes = plt.subplots(1, len(maps), figsize=(4.2 * len(maps), 4.6), squeeze=False)
    for ax, m in zip(axes[0], maps):
        limit = max(1.0, float(np.abs(m.decision).max()))
        ax.imshow(m.decision, origin="lower", extent=extent, cmap="RdYlGn", vmin=-limit,
                  vmax=limit, aspect="equal")
        ax.contour(laterals * 100, heights * 100, truth.astype(float), levels=[0.5],
                   colors="k", linewidths=1.5, linestyles="--")
        ok, bad = m.labelled[m.labels], m.labelled[~m.labels]
        ax.scatter(ok[:, 1] * 100, ok[:, 2] * 100, marker="o", s=22, facecolors="none",
                   edgecolors="darkgreen", label="labelled success")
        ax.scatter(bad[:, 1] * 100, bad[:, 2] * 100, marker="x", s=22, c="darkred",
                   label="labelled failure")
        ax.scatter([m.chosen[1] * 100], [m.chosen[2] * 100], marker="*", s=180, c="blue",
                   edgecolors="white", label="execution point")
        ax.set_xlim(extent[:2])
        ax.set_ylim(extent[2:])
        ax.set_title(m.run, fontsize=9)
        ax.set_xlabel("lateral (cm, robot's left +)")
        ax.set_ylabel("height (cm) from the located reference")
    axes[0][0].legend(loc="lower left", fontsize=7)
    fig.suptitle(f"{title} — green: predicted success; dashed: where it really works",
                 fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.bench_face_map",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="+", type=Path, help="evaluation seed folders (…/seed-N)")
    p.add_argument("--device", required=True)
    p.add_argument("--skill", required=True)
    p.add_argument("--world", default=None, help="the device's home, where two homes have a "
                                                  "device of that name")
    p.add_argument("--half-width", type=float, default=0.04, help="m either side (0.04)")
    p.add_argument("--half-height", type=float, default=0.045, help="m above and below")
    p.add_argument("--step", type=float, default=0.005, help="grid step, m (0.005)")
    p.add_argument("--names", default=None, metavar="A,B,…",
                   help="the runs' names in the table and the picture (default: their folders)")
    p.add_argument("--picture", type=Path, default=None, metavar="PNG")
    args = p.parse_args(argv)
    laterals = np.arange(-args.half_width, args.half_width + 1e-9, args.step)
    heights = np.arange(-args.half_height, args.half_height + 1e-9, args.step)
    names = args.names.split(",") if args.names else [str(run) for run in args.runs]
    if len(names) != len(args.runs):
        p.error(f"--names gives {len(names)} names for {len(args.runs)} runs")
    maps, reference = [], None
    for run, name in zip(args.runs, names):
        m, located = face_map(run, args.device, args.skill, laterals, heights, reference,
                              args.world)
        m.run = name
        maps.append(m)
        reference = located if reference is None else reference
        print(f"{run}: located reference {np.linalg.norm(located - reference) * 1000:.1f} mm "
              f"from the first run's; execution: {m.reason}", flush=True)
    truth = true_map(args.runs[0], args.device, args.skill, reference, maps[0].face,
                     maps[0].decision.shape, args.world)
    print(to_markdown(maps, truth, laterals, heights))
    if args.picture:
        picture(args.picture, maps, truth, laterals, heights, f"{args.device} {args.skill}")
        print(f"picture: {args.picture}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
