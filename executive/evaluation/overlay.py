"""Pictures like the paper's Fig. 9: the camera image, candidates green where the SVM predicts
success (pale below the margin the deepest-point choice asks for) and red where it predicts
failure, and the point the executive would act at."""
from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["classify_view", "choice_margin", "draw_overlay"]


def classify_view(view, model, settings) -> tuple[np.ndarray, int | None, str]:
    """Decision values of the view's candidates (a Capture) and the candidate execution would
    act at (the executive's own choice); ``model`` None gives no decisions and no choice."""
    from executive.nodes.select import execution_point, execution_rate
    if model is None:
        return None, None, "no classifier"
    decision = np.asarray(model.decision_function(view.features), float)
    rate = execution_rate(settings, model, view.features)
    index, reason = execution_point(settings, view.points, decision, rate)
    return decision, int(index), reason


def choice_margin(settings) -> float:
    """The decision value below which the execution choice counts a candidate as a failure."""
    return float(settings.deepest_margin) if settings.execution_choice == "deepest" else 0.0


def _crop(pixels: np.ndarray, shape, margin: int = 12) -> tuple[int, int, int, int]:
    h, w = shape[:2]
    u0, v0 = np.percentile(pixels, 10, axis=0) - margin    # the dense middle of the prior
    u1, v1 = np.percentile(pixels, 90, axis=0) + margin
    side = int(max(u1 - u0, v1 - v0, 24))
    cu, cv = (u0 + u1) / 2, (v0 + v1) / 2
    u0, v0 = int(max(0, cu - side / 2)), int(max(0, cv - side / 2))
    return u0, v0, int(min(w, u0 + side)), int(min(h, v0 + side))


def draw_overlay(path: str | Path, view, decision: np.ndarray | None, chosen: int | None, *,
                 title: str, margin: float = 0.0) -> Path:
    """Write a two-panel PNG: the whole image with the zoom box, and the zoomed device with
    each candidate as a dot (green: predicted success, pale green: success below ``margin``,
    red: failure) and the chosen point."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle
    rgb, pixels = view.frame.rgb, np.asarray(view.pixels)
    u0, v0, u1, v1 = _crop(pixels, rgb.shape)
    fig, (full, zoom) = plt.subplots(1, 2, figsize=(10, 4.6),
                                     gridspec_kw={"width_ratios": [4 / 3, 1]})
    full.imshow(rgb)
    full.add_patch(Rectangle((u0, v0), u1 - u0, v1 - v0, fill=False, ec="yellow", lw=1.5))
    full.set_title("camera image (zoom box in yellow)", fontsize=9)
    zoom.imshow(rgb[v0:v1, u0:u1], extent=(u0 - 0.5, u1 - 0.5, v1 - 0.5, v0 - 0.5))
    size = max(4.0, 900.0 / max(1, u1 - u0))
    if decision is None:            # one class of examples only: nothing to predict with
        zoom.scatter(pixels[:, 0], pixels[:, 1], s=size, c="silver", alpha=0.7, lw=0,
                     label=f"candidates ({len(pixels)}): no classifier, the skill has "
                           f"examples of one class only")
    else:
        positive = decision > 0
        sure = decision > max(margin, 0.0)
        zoom.scatter(pixels[~positive, 0], pixels[~positive, 1], s=size, c="red", alpha=0.55,
                     lw=0, label=f"predicted failure ({int((~positive).sum())})")
        if margin > 0:
            weak = positive & ~sure
            zoom.scatter(pixels[weak, 0], pixels[weak, 1], s=size, c="palegreen", alpha=0.8,
                         lw=0, label=f"predicted success, below the margin {margin:g} "
                                     f"({int(weak.sum())})")
        zoom.scatter(pixels[sure, 0], pixels[sure, 1], s=size, c="lime", alpha=0.8,
                     lw=0, label=f"predicted success ({int(sure.sum())})")
    if chosen is not None:
        u, v = pixels[chosen]
        for ax in (full, zoom):
            ax.scatter([u], [v], s=180, facecolors="none", edgecolors="yellow", lw=2.2)
            ax.scatter([u], [v], s=60, marker="+", c="blue", lw=1.5)
    zoom.set_xlim(u0 - 0.5, u1 - 0.5)
    zoom.set_ylim(v1 - 0.5, v0 - 0.5)

    zoom.set_title("candidates by the SVM (circle: chosen point)", fontsize=9)
    for ax in (full, zoom):
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    handles, labels = zoom.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, markerscale=2.5,
               frameon=False)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
