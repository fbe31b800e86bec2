"""Grid search of the SVM's (C, γ) on a labelled train/test split, scored by balanced accuracy."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
from sklearn.metrics import balanced_accuracy_score, recall_score

from learning.svm import BalancedSVM

__all__ = ["GridResult", "grid_search"]


@dataclass(frozen=True)
class GridResult:
    """Every grid cell's scores and the best cell (highest balanced accuracy; first on ties)."""

    table: list[dict]            # rows: C, gamma, balanced_accuracy, recall, n_support
    best: dict                   # {'C': ..., 'gamma': ...}
    best_score: float

    def to_markdown(self) -> str:
        """The table as markdown, best row marked."""
        lines = ["| C | gamma | balanced accuracy | recall | support vectors |",
                 "|---|---|---|---|---|"]
        for row in self.table:
            mark = " **best**" if (row["C"], row["gamma"]) == (self.best["C"], self.best["gamma"]) \
                else ""
            lines.append(f"| {row['C']:g} | {row['gamma']} | {row['balanced_accuracy']:.3f}{mark} "
                         f"| {row['recall']:.3f} | {row['n_support']} |")
        return "\n".join(lines)


def grid_search(X_train: np.ndarray, y_train: np.ndarray, X_test: np.ndarray,
                y_test: np.ndarray, Cs: Sequence[float], gammas: Sequence) -> GridResult:
    """Fit a :class:`BalancedSVM` per (C, γ) on the training set and score it on the test set."""
    y_test = np.asarray(y_test).astype(np.int64)
    table = []
    for C in Cs:
        for gamma in gammas:
            svm = BalancedSVM(C=C, gamma=gamma).fit(X_train, y_train)
            predicted = svm.predict(X_test)
            table.append({"C": float(C), "gamma": gamma,
                          "balanced_accuracy": float(balanced_accuracy_score(y_test, predicted)),
                          "recall": float(recall_score(y_test, predicted, zero_division=0.0)),
                          "n_support": int(len(svm.support_))})
    if not table:
        raise ValueError("grid_search needs at least one C and one gamma")
    top = max(range(len(table)), key=lambda i: (table[i]["balanced_accuracy"], -i))
    return GridResult(table, {"C": table[top]["C"], "gamma": table[top]["gamma"]},
                      table[top]["balanced_accuracy"])
