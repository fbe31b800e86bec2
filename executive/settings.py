"""Run-wide settings of the executive (the method's numbers), shared by every node."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

__all__ = ["Settings", "PAPER_PATCH_SIZES", "patch_sizes_for"]

PAPER_PATCH_SIZES = (41, 81, 161, 321)
"""The paper's patch windows, in pixels of a 640-pixel-wide image."""


def patch_sizes_for(image_width: int) -> tuple[int, ...]:
    """The paper's windows scaled to ``image_width`` (odd sizes), so that a smaller image sees
    the same neighbourhood of the device as the paper's 640×480."""
    if image_width == 640:
        return PAPER_PATCH_SIZES
    return tuple(max(3, int(round(s * image_width / 640)) | 1) for s in PAPER_PATCH_SIZES)


def _default_features() -> Any:
    from perception.features import PatchFeatures
    return PatchFeatures()


@dataclass
class Settings:
    """The paper's defaults; tests and quick runs shrink the counts.

    ``candidates_practice`` / ``candidates_runtime``: candidates sampled per capture (the authors'
    code: 3,000 / 1,500); ``pca_components``: PCA dimensions (50); ``tour_sigma``: σ of the
    spherical prior around the pointer hint during the tour (4 cm); ``labels_per_visit``: at most
    this many labels per practice visit (6); ``max_reference_offset``: a capture whose nearest
    cloud point is further than this from the reference does not show the device;
    ``mode_weighting``: how execution picks the mode of the positive candidates — ``"decision"``
    (ours: the KDE weighted by each candidate's SVM decision value, which keeps the mode off the
    edge of the success region) or ``"none"`` (the paper: an unweighted KDE);
    ``converged_without_failure``: a skill that has succeeded this many times and never failed
    (an open drawer closes wherever it is pushed) has no boundary to learn and counts as
    converged; its execution acts nearest the reference.
    """

    candidates_practice: int = 3000
    candidates_runtime: int = 1500
    pca_components: int = 50
    tour_sigma: float = 0.04
    labels_per_visit: int = 6
    max_reference_offset: float = 0.15
    mode_weighting: str = "decision"
    converged_without_failure: int = 12
    features: Any = field(default_factory=_default_features)

    @classmethod
    def for_image(cls, image_width: int, **overrides: Any) -> "Settings":
        """The defaults with patch windows scaled to the camera's image width."""
        from perception.features import PatchFeatures
        overrides.setdefault("features", PatchFeatures(sizes=patch_sizes_for(image_width)))
        return cls(**overrides)
