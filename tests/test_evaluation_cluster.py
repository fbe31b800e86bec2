"""The evaluation on a Dask LocalCluster and a local Ray runtime reports exactly what the local
process pool (loky) does with the same seed. Skipped without the cluster extra
(``pip install -e '.[cluster]'``); ``make cluster-check`` runs a larger version."""
from __future__ import annotations

import builtins

import pytest

from benchmarks.cluster_check import TINY, run_backend
from executive.evaluation.cluster import joblib_backend
from executive.evaluation.reproduce import differences
from homeskills.errors import ConfigError


@pytest.fixture(scope="module")
def loky_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cluster") / "loky"
    run_backend("loky", out, TINY)
    return out


@pytest.mark.parametrize("backend,package", [("dask", "distributed"), ("ray", "ray")])
def test_a_cluster_backend_reports_what_loky_does(backend, package, loky_run, tmp_path):
    """Two devices on 2 workers: every table, trial and label count equals the loky run's."""
    pytest.importorskip(package)
    run_backend(backend, tmp_path / backend, TINY)
    assert differences(loky_run, tmp_path / backend) == []


def test_a_missing_cluster_package_says_how_to_install_it(monkeypatch):
    """--backend dask without distributed installed: one line naming the extra."""
    real_import = builtins.__import__

    def no_distributed(name, *args, **kwargs):
        if name.split(".")[0] == "distributed":
            raise ImportError("No module named 'distributed'")
        return real_import(name, *args, **kwargs)
    monkeypatch.setattr(builtins, "__import__", no_distributed)
    import sys
    monkeypatch.delitem(sys.modules, "distributed", raising=False)
    with pytest.raises(ConfigError, match=r"--backend dask needs distributed .*install it "
                                          r"with: pip install 'homeskills\[cluster\]'"):
        with joblib_backend("dask", 2):
            pass
