"""Matplotlib (Agg) plots of the report: learning curves and the tries histogram."""
from __future__ import annotations

from pathlib import Path

__all__ = ["plot_curves", "plot_tries"]


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_curves(path: str | Path, title: str, curves: dict[str, list]) -> Path:
    """One line per learner: held-out balanced accuracy vs labels."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5, 3.4))
    for (name, curve), style in zip(curves.items(), ("o-", "s--", "^:")):
        if curve:
            n, acc = zip(*curve)
            ax.plot(n, acc, style, label=name, ms=4)
    ax.axhline(0.5, color="grey", lw=0.8, ls=":")
    ax.set_ylim(0.3, 1.02)
    ax.set_xlabel("labels (tour + practice examples)")
    ax.set_ylabel("held-out balanced accuracy")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def plot_tries(path: str | Path, histograms: dict[str, dict[str, int]], max_tries: int) -> Path:
    """Grouped bars: trials that succeeded on the 1st, 2nd, … try, or failed, per method."""
    import numpy as np
    plt = _pyplot()
    columns = [str(k) for k in range(1, max_tries + 1)] + ["later", "failed"]
    fig, ax = plt.subplots(figsize=(6.4, 3.4))
    width = 0.8 / max(1, len(histograms))
    x = np.arange(len(columns))
    for k, (name, hist) in enumerate(histograms.items()):
        heights = [hist.get(c, 0) for c in columns]
        bars = ax.bar(x + (k - (len(histograms) - 1) / 2) * width, heights, width, label=name)
        ax.bar_label(bars, fontsize=7, padding=1)
    ax.set_xticks(x, [c if c in ("later", "failed") else f"try {c}" for c in columns])
    ax.set_ylabel("trials")
    ax.set_title("test trials by the try that succeeded", fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
