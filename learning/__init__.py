"""Learning layer: PCA, balanced SVM, active learning, KDE point choice, the per-device store.

Pure numpy / scipy / scikit-learn / sqlite3; knows nothing of robots or simulators. The public
names below are imported on first use, so that ``import learning.errors`` does not pay for
loading scikit-learn and scipy.
"""
from __future__ import annotations

import importlib

_EXPORTS = {
    "PCABasis": "learning.pca",
    "BalancedSVM": "learning.svm", "OneClassError": "learning.svm",
    "select": "learning.active", "Pick": "learning.active", "STRATEGIES": "learning.active",
    "UnknownStrategyError": "learning.active",
    "choose_point": "learning.choice",
    "grid_search": "learning.hyperparams", "GridResult": "learning.hyperparams",
    "SkillModels": "learning.models",
    "DeviceStore": "learning.store", "DeviceRecord": "learning.store",
    "SkillRecord": "learning.store", "Example": "learning.store", "RunRecord": "learning.store",
    "ORIGINS": "learning.store",
}

__all__ = list(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'learning' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
