"""Learning layer: PCA, balanced SVM, active learning, KDE point choice, the per-device store.

Pure numpy / scipy / scikit-learn / sqlite3; knows nothing of robots or simulators.
"""
from learning.active import STRATEGIES, Pick, UnknownStrategyError, select
from learning.choice import choose_point
from learning.hyperparams import GridResult, grid_search
from learning.pca import PCABasis
from learning.store import (ORIGINS, DeviceRecord, DeviceStore, Example, RunRecord,
                            SkillRecord)
from learning.svm import BalancedSVM, OneClassError

__all__ = ["PCABasis", "BalancedSVM", "OneClassError", "select", "Pick", "STRATEGIES",
           "UnknownStrategyError", "choose_point", "grid_search", "GridResult", "DeviceStore",
           "DeviceRecord", "SkillRecord", "Example", "RunRecord", "ORIGINS"]
