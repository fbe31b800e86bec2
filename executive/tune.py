"""``python -m executive.tune``: choose the SVM's (C, γ) as the paper did.

Builds an artificially labelled data set — several views of one device (each reached from a
random practice pose, so navigation error varies the view), every candidate labelled by really
executing the skill there in the simulator (the device reset between executions) — then grid
searches (C, γ) on a train/test split of the views, scored by balanced accuracy. This offline
tool is the one place outside practice where labels come from executing at chosen candidates.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from executive.cli import guard, image_size

__all__ = ["main", "labelled_views", "search"]

CS = (0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 50.0)
GAMMA_FACTORS = (0.1, 0.3, 1.0, 3.0, 10.0)     # × scikit-learn's 'scale' value


def _register(session, device: str) -> None:
    """Store the device's tour stop (what the home tour would), without running the tour."""
    from learning.store import DeviceRecord
    stop = session.home.tour_stop(device)
    spec = session.home.devices[device]
    pose = lambda p: (float(p.x), float(p.y), float(p.theta))   # noqa: E731
    session.store.add_device(DeviceRecord(
        name=device, home=session.home.name, kind=spec.kind, skills=tuple(stop.skills),
        parking_pose=pose(stop.parking_pose), hint=np.asarray(stop.hint, float),
        practice_poses=tuple(pose(p) for p in stop.practice_poses)), replace=True)


def labelled_views(session, device: str, skill: str, *, views: int, per_view: int, seed: int,
                   progress=print):
    """(raw features, labels, view index) of ``views`` views × ``per_view`` candidates."""
    from executive.evaluation.views import heldout_set
    stop = session.home.tour_stop(device)
    kind = session.home.devices[device].kind
    raws, labels, view_of = [], [], []
    for v in range(views):
        t = time.perf_counter()
        one = heldout_set(session, device, skill, views=1, per_view=per_view, seed=seed + v,
                          kind=kind, pair=tuple(stop.skills))
        raws.append(one.raw)
        labels.append(one.labels)
        view_of.append(np.full(len(one.labels), v))
        progress(f"view {v + 1}/{views}: {one.positives} successes of {len(one.labels)} "
                 f"({time.perf_counter() - t:.1f} s)")
    return np.concatenate(raws), np.concatenate(labels), np.concatenate(view_of)


def search(raw: np.ndarray, labels: np.ndarray, view_of: np.ndarray, *, test_views: int,
           components: int, seed: int):
    """PCA on the training views, then ``learning.grid_search`` over (C, γ) on the split."""
    from learning import PCABasis, grid_search
    from homeskills.errors import HomeskillsError
    order = np.random.default_rng(seed).permutation(np.unique(view_of))
    test = np.isin(view_of, order[:test_views])
    for name, part in (("training", ~test), ("test", test)):
        if len(np.unique(labels[part])) < 2:
            raise HomeskillsError(f"the {name} views hold only "
                                  f"{'successes' if labels[part].all() else 'failures'}: "
                                  f"use more views or candidates")
    basis = PCABasis(n_components=min(components, int((~test).sum()) - 1)).fit(raw[~test])
    Xtr, Xte = basis.transform(raw[~test]), basis.transform(raw[test])
    scale = 1.0 / (Xtr.shape[1] * Xtr.var())
    gammas = ["scale"] + [float(f"{scale * f:.3g}") for f in GAMMA_FACTORS] + [0.5]
    result = grid_search(Xtr, labels[~test].astype(int), Xte, labels[test].astype(int), CS,
                         gammas)
    return result, scale


@guard
def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m executive.tune", description=__doc__.split(
        "\n\n")[1].replace("\n", " "))
    p.add_argument("--world", default="aware_home",
                   help="home name or path to a home file (default aware_home)")
    p.add_argument("--device", default="orange_switch", help="device (default orange_switch)")
    p.add_argument("--skill", default=None, help="skill (default: the first of the pair)")
    p.add_argument("--views", type=int, default=10, help="views of the device (default 10)")
    p.add_argument("--candidates", type=int, default=60, help="labelled candidates per view")
    p.add_argument("--test-views", type=int, default=3, help="views held out for scoring")
    p.add_argument("--components", type=int, default=50, help="PCA dimensions")
    p.add_argument("--image-size", type=image_size, default=(640, 480), metavar="WxH")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default=None, metavar="FILE", help="also write the table as JSON")
    args = p.parse_args(argv)
    from executive.evaluation.config import EvalConfig
    from executive.evaluation.device import make_settings
    from executive.wiring import open_session
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        settings = make_settings(EvalConfig(image_size=tuple(args.image_size)))
        session = open_session(args.world, Path(tmp) / "tune.sqlite", seed=args.seed,
                               image_size=tuple(args.image_size), settings=settings)
        try:
            _register(session, args.device)
            skill = args.skill or session.home.tour_stop(args.device).skills[0]
            print(f"labelling {args.views} views × {args.candidates} candidates of "
                  f"{args.device} / {skill} by execution", flush=True)
            t0 = time.perf_counter()
            raw, labels, view_of = labelled_views(
                session, args.device, skill, views=args.views, per_view=args.candidates,
                seed=args.seed, progress=lambda m: print(m, flush=True))
        finally:
            session.close()
    result, scale = search(raw, labels, view_of, test_views=args.test_views,
                           components=args.components, seed=args.seed)
    print(f"\n{int(labels.sum())} successes of {len(labels)} labels; 'scale' γ = {scale:.3g}; "
          f"train {args.views - args.test_views} views, test {args.test_views} views "
          f"({time.perf_counter() - t0:.0f} s)\n")
    print(result.to_markdown())
    print(f"\nbest: C = {result.best['C']:g}, gamma = {result.best['gamma']} "
          f"(balanced accuracy {result.best_score:.3f})")
    if args.out:
        Path(args.out).write_text(json.dumps({"table": result.table, "best": result.best,
                                              "best_score": result.best_score,
                                              "scale_gamma": scale, "args": vars(args)},
                                             indent=1, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())
