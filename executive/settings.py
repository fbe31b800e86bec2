"""Run-wide settings of the executive (the method's numbers), shared by every node."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

__all__ = ["Settings", "PAPER_PATCH_SIZES", "patch_sizes_for", "parse_overrides"]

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
    execution_choice: str = "deepest"
    deepest_margin: float = 0.5
    explore_retry_every: int = 2
    runtime_sigma_scale: float = 0.5
    converged_without_failure: int = 12
    features: Any = field(default_factory=_default_features)
    localize: bool = True
    localize_search: float = 0.18
    localize_refine: float = 0.06
    classifier_features: str = "geometry"
    geometry_length: float = 0.006
    stop_rule: str = "stable"
    stable_labels: int = 3
    stable_kappa: float = 0.9
    min_per_class: int = 5
    tour_strategy: str = "explore"
    tour_on_device: bool = True
    centre_on_successes: bool = True
    explore_spacing: float = 0.015
    strategy_options: dict = field(default_factory=dict)
    prior: str = "auto"
    prior_weight: float = 1.0
    prior_half: float = 20.0
    prior_min_per_class: int = 1
    prior_stores: tuple = ()
    supersede_radius: float = 0.015
    supersede_factor: float = 0.2
    forget_radius: float = 0.0
    training_window: int = 1000

    def models(self, store: Any) -> Any:
        """The classifiers of ``store`` as these settings describe them
        (``learning.models.SkillModels``): the feature space, examples borrowed from the other
        devices of each device's kind (``prior='auto'``: in ``store`` and ``prior_stores``),
        newer labels superseding the older ones they contradict, the training window."""
        from learning.models import SkillModels
        from learning.priors import PriorSource
        priors = None
        if self.prior == "auto":
            priors = PriorSource.from_paths(self.prior_stores, stores=[store])
        return SkillModels(store, self.feature_space(), priors=priors,
                           prior_weight=self.prior_weight, prior_half=self.prior_half,
                           supersede_radius=self.supersede_radius,
                           supersede_factor=self.supersede_factor,
                           forget_radius=self.forget_radius, window=self.training_window)

    def feature_space(self) -> Any:
        """What the classifiers see of a candidate (``learning.models.FeatureSpace``)."""
        from learning.models import FeatureSpace
        return FeatureSpace(self.classifier_features, self.geometry_length)

    @classmethod
    def for_image(cls, image_width: int, **overrides: Any) -> "Settings":
        """The defaults with patch windows scaled to the camera's image width."""
        from perception.features import PatchFeatures
        overrides.setdefault("features", PatchFeatures(sizes=patch_sizes_for(image_width)))
        return cls(**overrides)


def parse_overrides(items) -> dict[str, Any]:
    """``["localize=false", "geometry_length=0.005"]`` → typed Settings overrides; a name that
    is not a setting, or a value of the wrong type, is a ConfigError naming it."""
    import dataclasses
    from homeskills.errors import ConfigError
    from homeskills.plugins import did_you_mean
    fields = {f.name: f for f in dataclasses.fields(Settings)
              if f.default is not dataclasses.MISSING}
    out: dict[str, Any] = {}
    for item in items:
        name, sep, text = str(item).partition("=")
        name = name.strip()
        if not sep or name not in fields:
            raise ConfigError(f"--set {item}: expected NAME=VALUE with NAME one of "
                              f"{', '.join(sorted(fields))}{did_you_mean(name, fields)}")
        default = fields[name].default
        try:
            if isinstance(default, bool):
                if text.lower() not in ("true", "false", "1", "0", "yes", "no"):
                    raise ValueError(text)
                value: Any = text.lower() in ("true", "1", "yes")
            else:
                value = type(default)(text)
        except ValueError:
            raise ConfigError(f"--set {item}: {name} takes a {type(default).__name__}, "
                              f"got {text!r}") from None
        out[name] = value
    return out
