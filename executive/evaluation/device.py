"""The evaluation of one device, as one joblib task: its own SimWorld (pybullet client) and its
own store files; runs the named stages (:mod:`executive.evaluation.stages`), writes the
result's JSON (:class:`~executive.evaluation.results.DeviceResult`) and its pictures."""
from __future__ import annotations

import json
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from executive.evaluation.config import EvalConfig, derive_seed
from executive.evaluation.results import DeviceResult

__all__ = ["evaluate_device", "make_settings", "result_path"]

def make_settings(cfg: EvalConfig):
    """The executive's settings for this evaluation; patch windows scale with the image width,
    so a small image sees the same neighbourhood of the device as the paper's 640×480."""
    from executive.settings import Settings
    method = dict(cfg.method)
    if cfg.prior_from:
        method["prior_stores"] = tuple(prior_stores(Path(cfg.prior_from)))
    return Settings.for_image(cfg.image_size[0], candidates_practice=cfg.candidates_practice,
                              candidates_runtime=cfg.candidates_runtime,
                              labels_per_visit=cfg.labels_per_visit, **method)


def prior_stores(folder: Path) -> list[str]:
    """The active learners' stores of a previous evaluation (not its baselines')."""
    return sorted(str(p) for p in (folder / "stores").glob("*.sqlite") if p.stem.count("__") == 1)


def _trace_path(cfg: EvalConfig, out: Path, home: str, device: str, part: str) -> Path | None:
    """Where the trace of one part of a device's evaluation goes (None: no traces)."""
    if not cfg.traces:
        return None
    path = Path(out) / "traces" / f"{home}__{device}__{part}.jsonl"
    path.parent.mkdir(parents=True, exist_ok=True)
    return path


def _trace_dir(cfg: EvalConfig, out: Path, home: str, device: str) -> Path | None:
    """The folder of a device's trial traces (None: no traces)."""
    if not cfg.traces:
        return None
    path = Path(out) / "traces" / f"{home}__{device}__trials"
    path.mkdir(parents=True, exist_ok=True)
    return path


def result_path(out: Path, home: str, device: str) -> Path:
    return Path(out) / "results" / f"{home}__{device}.json"


class _Log:
    """Plain progress lines, one per step, prefixed by the device and the elapsed time."""

    def __init__(self, name: str):
        self.name, self.t0 = name, time.perf_counter()

    def __call__(self, message: str) -> None:
        print(f"[{time.perf_counter() - self.t0:7.1f}s] {self.name}: {message}", flush=True)

    def elapsed(self) -> float:
        return time.perf_counter() - self.t0


def evaluate_device(home: str, device: str, cfg_dict: dict, out: str) -> dict:
    """Tour → train → pictures → test trials → baselines → learning curves → adaptation for
    one device (the stages of :mod:`executive.evaluation.stages`); the result's JSON.

    ``home`` is a home name or a home file's path. Seeds, store and result files are named by
    the home's own name, so a home gives the same numbers whichever way it is named.

    BLAS runs single-threaded, as in joblib's worker processes, so that a device's numbers do
    not depend on ``--jobs`` (threaded reductions round differently)."""
    from threadpoolctl import threadpool_limits
    with threadpool_limits(limits=1):
        return _evaluate_device(home, device, cfg_dict, out)


def _evaluate_device(home: str, device: str, cfg_dict: dict, out: str) -> dict:
    from executive.evaluation import stages
    from executive.evaluation.trials import plan_trials
    from executive.evaluation.worldops import scale_navigation_error
    from executive.wiring import load_home, open_session
    cfg, out = EvalConfig.from_dict(cfg_dict), Path(out)
    loaded = load_home(home)
    home_name = loaded.name
    log = _Log(f"{home_name}/{device}")
    seed = derive_seed(cfg.seed, "device", home_name, device)
    stores = out / "stores"
    stores.mkdir(parents=True, exist_ok=True)
    active_path = stores / f"{home_name}__{device}.sqlite"
    for suffix in ("", "-wal", "-shm"):
        Path(str(active_path) + suffix).unlink(missing_ok=True)
    session = open_session(loaded, active_path, seed=seed, image_size=cfg.image_size,
                           settings=make_settings(cfg), persist_world=False)
    scale_navigation_error(session, cfg.nav_error_scale)
    timing: dict = {}
    result = DeviceResult(home_name, device, cfg.to_dict(), timing)
    try:
        stop = session.home.tour_stop(device)
        target = stages.Target(home_name, device, session.home.devices[device].kind,
                               tuple(stop.skills), len(stop.practice_poses))
        result = replace(result, kind=target.kind, pair=target.pair, store=str(active_path))
        tour = stages.tour_stage(session, target, cfg, log=log,
                                 trace=_trace_path(cfg, out, home_name, device, "tour"))
        if not tour.ok:
            return _save(replace(result, error=tour.error), out, log)
        timing["tour_s"] = tour.seconds
        training = stages.train_stage(
            session, target, cfg, log=log,
            trace=lambda fault: _trace_path(cfg, out, home_name, device, f"train{fault}"))
        if isinstance(training, str):
            return _save(replace(result, error=training), out, log)
        timing["train_s"] = training.seconds
        result = replace(result, training=training)
        if cfg.pictures:
            pictures = stages.pictures_stage(session, target, cfg, out, seed, log=log)
            timing["pictures_s"] = pictures.seconds
            result = replace(result, pictures=pictures)
        plan = plan_trials(cfg.seed, home_name, device, target.pair,
                           cfg.trials_for(home_name, device), target.n_poses)
        trials = stages.trials_stage(session, target, plan, cfg, log=log,
                                     traces=_trace_dir(cfg, out, home_name, device))
        timing["trials_s"] = trials.seconds
        heldout, heldout_s = stages.heldout_stage(session, target, cfg, seed, log=log)
        if heldout_s is not None:
            timing["heldout_s"] = heldout_s
        baselines = stages.baselines_stage(session, target, plan, cfg, training, stores, seed,
                                           log=log)
        curves = stages.curves_stage(session, target, heldout, baselines, training, cfg, out,
                                     heldout_s)
        result = replace(result, trials=trials, curves=curves, baselines=baselines)
        if cfg.adapt_trials:
            adaptation = stages.adaptation_stage(session, target, cfg, log=log)
            timing["adaptation_s"] = adaptation.seconds
            result = replace(result, adaptation=adaptation)
    finally:
        session.close()
    return _save(result, out, log)


def _save(result: DeviceResult, out: Path, log: _Log) -> dict:
    """Write the result's JSON to ``DIR/results/HOME__DEVICE.json``; returns the JSON."""
    result.timing["total_s"] = log.elapsed()
    data = result.to_dict()
    path = result_path(out, result.home, result.device)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=1, default=_jsonable))
    log(f"done in {log.elapsed():.0f} s")
    return data


def _jsonable(value):
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return float(value)
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.bool_,)):
        return bool(value)
    raise TypeError(f"not JSON-serialisable: {type(value).__name__}")
