"""Running the devices' evaluations side by side with joblib.

Each device is one task with its own SimWorld (its own pybullet DIRECT client) and its own store
files, so tasks share nothing and any joblib backend can run them: the default process pool
('loky'), or a cluster through ``joblib.parallel_config(backend='ray')`` / ``'dask'``.
"""
from __future__ import annotations

from pathlib import Path

from executive.evaluation.config import EvalConfig
from executive.evaluation.device import evaluate_device

__all__ = ["device_jobs", "evaluate"]


def device_jobs(homes, device: str | None = None) -> list[tuple[str, str]]:
    """(home, device) for every tour stop of the homes (or only ``device``, in the homes that
    have it); ConfigError when no home has it."""
    from executive.wiring import load_home
    from homeskills.errors import ConfigError
    jobs = []
    for name in homes:
        home = load_home(name)
        for stop in home.tour:
            if device is None or stop.device == device:
                jobs.append((home.name, stop.device))
    if not jobs:
        raise ConfigError(f"no tour of {', '.join(homes)} has a device '{device}'")
    return jobs


def evaluate(cfg: EvalConfig, out: str | Path, homes, *, device: str | None = None,
             jobs: int = 1, backend: str | None = None) -> list[dict]:
    """Evaluate every device; results in tour order (each also saved as JSON under ``out``)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    tasks = device_jobs(homes, device)
    if jobs == 1 and backend is None:
        return [evaluate_device(h, d, cfg.to_dict(), str(out)) for h, d in tasks]
    from joblib import Parallel, delayed
    _register_cluster_backend(backend)
    return list(Parallel(n_jobs=jobs, backend=backend)(
        delayed(evaluate_device)(h, d, cfg.to_dict(), str(out)) for h, d in tasks))


def _register_cluster_backend(backend: str | None) -> None:
    """Ray's joblib backend must be registered before use; Dask's needs a client (the
    scheduler in ``$DASK_SCHEDULER_ADDRESS``, else a local cluster)."""
    import os
    from homeskills.errors import ConfigError
    try:
        if backend == "ray":
            from ray.util.joblib import register_ray
            register_ray()
        elif backend == "dask":
            from dask.distributed import Client, get_client
            try:
                get_client()
            except ValueError:
                Client(os.environ.get("DASK_SCHEDULER_ADDRESS"))
    except ImportError as exc:
        raise ConfigError(f"joblib backend '{backend}' needs its package: {exc}") from None
