"""Where the evaluation's joblib tasks run: local processes, a Dask cluster or a Ray runtime.

``joblib_backend(name, jobs)`` is a context manager inside which ``joblib.Parallel`` runs on the
named backend. Local backends (``loky``, the default, ``multiprocessing``, ``threading``,
``sequential``) need nothing. ``dask`` connects to the scheduler in ``$DASK_SCHEDULER_ADDRESS``
or starts a ``distributed.LocalCluster`` of ``jobs`` single-threaded worker processes; ``ray``
joins the runtime in ``$RAY_ADDRESS`` or starts a local one with ``jobs`` CPUs. Whatever this
module started it also stops. Both are optional extras: ``pip install 'homeskills[cluster]'``.
"""
from __future__ import annotations

import contextlib
import os
from typing import Iterator

from homeskills.errors import ConfigError
from homeskills.plugins import did_you_mean

__all__ = ["BACKENDS", "LOCAL_BACKENDS", "joblib_backend", "check_backend"]

LOCAL_BACKENDS = ("loky", "multiprocessing", "threading", "sequential")
BACKENDS = LOCAL_BACKENDS + ("dask", "ray")

_EXTRA = "pip install 'homeskills[cluster]'"


def check_backend(name: str | None) -> None:
    """ConfigError naming the valid backends unless ``name`` is one (None: the default)."""
    if name is not None and name not in BACKENDS:
        raise ConfigError(f"unknown --backend '{name}'{did_you_mean(name, BACKENDS)} "
                          f"(choose from {', '.join(BACKENDS)})")


@contextlib.contextmanager
def joblib_backend(name: str | None, jobs: int = 1, *,
                   say=print) -> Iterator[int]:
    """Run the ``joblib.Parallel`` calls of the block on backend ``name`` (None: loky); yields
    the ``n_jobs`` to give them. ``say`` gets one line naming the cluster used."""
    from joblib import parallel_config
    name = name or "loky"
    check_backend(name)
    if name in LOCAL_BACKENDS:
        with parallel_config(backend=name, n_jobs=jobs):
            yield jobs
        return
    starter = _dask if name == "dask" else _ray
    with starter(jobs, say) as n_jobs, parallel_config(backend=name, n_jobs=n_jobs):
        yield n_jobs


def _need(package: str, backend: str):
    import importlib
    try:
        return importlib.import_module(package)
    except ImportError as exc:
        raise ConfigError(f"--backend {backend} needs {package.split('.')[0]} ({exc}); "
                          f"install it with: {_EXTRA}") from None


@contextlib.contextmanager
def _dask(jobs: int, say) -> Iterator[int]:
    distributed = _need("distributed", "dask")
    address = os.environ.get("DASK_SCHEDULER_ADDRESS")
    cluster = None
    if address:
        try:
            client = distributed.Client(address, timeout="20s")
        except OSError as exc:
            raise ConfigError(f"--backend dask: no Dask scheduler answers at "
                              f"$DASK_SCHEDULER_ADDRESS={address} ({exc})") from None
    else:
        cluster = distributed.LocalCluster(n_workers=max(1, jobs), threads_per_worker=1,
                                           processes=True, dashboard_address=None)
        client = distributed.Client(cluster)
    try:
        workers = len(client.scheduler_info().get("workers", {})) or max(1, jobs)
        where = address or f"a local cluster ({client.scheduler.address})"
        say(f"dask: {workers} worker(s) at {where}")
        yield -1                     # one task per free worker
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


@contextlib.contextmanager
def _ray(jobs: int, say) -> Iterator[int]:
    ray = _need("ray", "ray")
    register_ray = _need("ray.util.joblib", "ray").register_ray
    started = False
    if not ray.is_initialized():
        address = os.environ.get("RAY_ADDRESS")
        kwargs = {"address": address} if address else {"num_cpus": max(1, jobs)}
        try:
            ray.init(include_dashboard=False, log_to_driver=True, **kwargs)
        except ConnectionError as exc:
            raise ConfigError(f"--backend ray: no Ray runtime answers at "
                              f"$RAY_ADDRESS={address} ({exc})") from None
        started = True
    register_ray()
    import logging                   # joblib's 'context' argument means nothing to Ray's pool
    logging.getLogger("ray.util.multiprocessing.pool").setLevel(logging.ERROR)
    try:
        cpus = int(ray.cluster_resources().get("CPU", jobs))
        say(f"ray: {cpus} CPU(s), {'a local runtime' if started else 'the running runtime'}")
        yield -1                     # one task per CPU of the runtime
    finally:
        if started:
            ray.shutdown()
