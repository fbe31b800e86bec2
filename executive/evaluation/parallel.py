"""Running the devices' evaluations side by side with joblib.

Each device is one task with its own SimWorld (its own pybullet DIRECT client) and its own store
files, so tasks share nothing and any joblib backend can run them: the default process pool
('loky'), a Dask cluster or a Ray runtime (:mod:`executive.evaluation.cluster`).
"""
from __future__ import annotations

from pathlib import Path

from executive.evaluation.config import EvalConfig
from executive.evaluation.device import evaluate_device

__all__ = ["device_jobs", "evaluate"]


def device_jobs(homes, device=None) -> list[tuple[str, str]]:
    """(home file, device) for every tour stop of the homes (or only ``device`` — a name or
    several — in the homes that have it). ``homes`` are home names or paths to home files; each job carries the
    home file's absolute path, so a worker process (or a cluster node that shares the
    filesystem) loads the very file that was named. ConfigError when no home has ``device`` or
    two different files share a home name (their stores and results would overwrite each
    other's)."""
    from executive.wiring import load_home
    from homeskills.errors import ConfigError
    wanted = None if device is None else ({device} if isinstance(device, str) else set(device))
    jobs, files = [], {}
    for ref in homes:
        home = load_home(ref)
        path = str(Path(home.path).resolve())
        if files.setdefault(home.name, path) != path:
            raise ConfigError(f"--world {ref}: home '{home.name}' is also the name of "
                              f"{files[home.name]}; give each home file its own 'name'")
        for stop in home.tour:
            if (wanted is None or stop.device in wanted) and (path, stop.device) not in jobs:
                jobs.append((path, stop.device))
    if not jobs:
        raise ConfigError(f"no tour of {', '.join(homes)} has a device "
                          f"{', '.join(repr(d) for d in sorted(wanted or ()))}")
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
    from executive.evaluation.cluster import joblib_backend
    with joblib_backend(backend, jobs) as n_jobs:
        return list(Parallel(n_jobs=n_jobs)(
            delayed(evaluate_device)(h, d, cfg.to_dict(), str(out)) for h, d in tasks))
