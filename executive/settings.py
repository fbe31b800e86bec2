"""Run-wide settings of the executive (the method's numbers), shared by every node."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

__all__ = ["Settings", "PAPER_PATCH_SIZES", "patch_sizes_for", "parse_overrides",
           "out_of_range"]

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
    """The method's numbers and switches; tests and quick runs shrink the counts.

    The defaults are ours (BENCHMARKS.md, run E5); each change to the paper's method is one
    setting, and the paper's value is given in brackets. Counts: ``candidates_practice`` /
    ``candidates_runtime``: candidates sampled per capture (the authors' code: 3,000 / 1,500);
    ``pca_components`` (50); ``tour_sigma``: σ of the spherical prior around the pointer hint
    during the tour (4 cm); ``labels_per_visit`` (6); ``max_reference_offset``: a capture whose
    nearest cloud point is further than this from the reference does not show the device;
    ``converged_without_failure``: a skill that has succeeded this many times and never failed
    (an open drawer closes wherever it is pushed) counts as converged.

    Where the device is: ``localize`` (paper: False) finds the skill's landmark, cut from its
    first capture, in every capture (``localize_search`` / ``localize_refine``: coarse and fine
    search radii, m) instead of trusting the base's pose belief; ``tour_on_device`` (False)
    samples the tour's tries on the device's own region (open3d plane + clusters) rather than
    around the hint — with ``tour_near_handoff`` (False), when the region found around the
    located reference lies outside the device's safe zone (an open drawer's landmark is often the
    cabinet above it), the region found around the point the other skill of the pair handed
    over (where the drawer's front now is) — and also when no region is found there, or none of
    its points lies within ``handoff_reach`` (0: only the zone decides; ours 0.05 m) of the
    handed-over point (a cabinet's rail above an open drawer lies inside the zone);
    ``centre_on_successes`` (False) centres later captures on where the skill succeeded before;
    ``handoff_sigmas`` (0: the paper, always the handed-over point; ours 2): in practice, when
    the point a success handed over lies, across the device's face, farther than this many σ
    of the complement's search prior from where the complement succeeded before, the
    complement's capture centres there instead, at the handed-over depth (a drawer pushed shut
    far from its handle);
    ``runtime_sigma_scale`` (1) shrinks the search prior at execution (the full prior around the
    same centre is tried before the located reference when the shrunk one sees no point there);
    ``repark_when_stopped`` (False) drives to the device again and captures afresh after an
    execution try that the safe zone or the arm's reach refused or cut (both are placed by the
    pose belief; another stop places them differently); ``look_again_when_moved`` (False), after
    an execution try that failed but moved the device (a push that stayed in contact over
    centimetres), tries the complement once from a fresh capture to learn which state the device
    is in, and captures afresh for the next try — from a new stop with ``repark_when_moved``
    (False); ``repark_when_unlocated`` (False) drives to the device again and captures afresh
    after an execution try that failed from a capture in which the device's landmark was not
    found (its candidates lay where the pose belief alone put the device);
    ``repark_shift`` (0, the paper: off; ours 0.04 m) drives to the device again, before an
    execution try and up to three times, while the capture located the device farther than
    that (along the floor) from where the skill's captures placed it on average through the
    pose belief (the stop's error, by which the zone and the reach are off too), or did not
    locate it at all;
    ``zone_follows_device`` (False) moves the device's safe zone with the base's localization
    error as the device shows it: where this capture's located reference lies (through the pose
    belief, in the map) minus where all captures of the skill put it on average (the errors of
    many drives average out), ignored
    beyond ``max_reference_offset`` — off by default: it helps a base that localizes badly and
    costs the drawers' labels with a good one (an open drawer's reference moves with the
    opening; docs/method.md);
    ``candidates_in_zone`` (off by default: measured worse, BENCHMARKS.md) samples the tour's
    and practice's candidates only inside the device's safe zone as the pose belief places it
    (the skill refuses a target outside it: no label, no motion); execution samples as before.

    What the classifier sees: ``classifier_features`` — ``"appearance"`` (the paper: PCA of the
    multi-scale patch features), ``"geometry"`` (where the candidate lies relative to the
    located reference, RBF length ``geometry_length`` m) or ``"both"``.

    What to label next: ``stop_rule`` — ``"support_margin"`` (the paper: nothing closer to the
    boundary than the support vectors) or ``"stable"`` (the last ``stable_labels`` labels did not
    change the predictions for this view's candidates: Cohen's κ ≥ ``stable_kappa``), either only
    once each class has ``min_per_class`` labels; ``tour_strategy`` — ``"random"`` (the paper)
    or ``"explore"`` (prior draws never within ``explore_spacing`` m of an earlier try);
    ``strategy_options``: extra keyword arguments per registered strategy name;
    ``widen_depth`` (0: the paper, off; ours 0.02 m): where the stop rule would end learning,
    one more label first while the predicted success region holds no point that far from every
    predicted failure: a candidate predicted to fail, ½–1 ``widen_step`` from a labelled
    success and farther from every labelled failure than any success so far (or
    ``widen_depth`` from them), the farthest such (``learning.widening``: active learning
    labels the edge of the success region, and the classifier predicts failure wherever it has
    no label near); not for a skill that borrows (the lenders' examples were widened where they
    were learned), and only on devices of the kinds in ``widen_kinds`` (empty: every kind) — the
    default leaves drawers out: their handles are small regions, bounded all round, where the
    probes cost labels and bought no first tries (BENCHMARKS.md, session 17).

    Where to act: ``execution_choice`` — ``"kde"`` (the paper: the density mode of the
    positively classified candidates, weighted as ``mode_weighting`` says: ``"decision"`` or
    ``"none"``, the paper) or ``"deepest"`` (among the candidates whose decision exceeds
    ``deepest_margin``, the one farthest from every predicted failure — ``deepest_depth_from``
    ``"boundary"``: from the candidates with decision <= 0; ``"margin"`` (before session 15):
    from every candidate under the margin, the uncertain rim counting as failure too;
    measured and left off:
    ``rate_tolerance`` < 1 — only among the predicted successes whose nearby examples succeeded,
    kernel-weighted, within that much as often as the best's; ``deepest_without_boundary`` —
    ``"mode"``: with every candidate predicted to succeed, their density mode instead of the
    largest decision value, the default ``"largest"``);
    ``retry_choice`` — ``"first"`` (a retry chooses as the first try did) or, measured and
    left off, ``"agreed"`` (a retry after a miss at execution keeps to the predicted successes
    whose nearby examples succeeded within ``retry_rate_tolerance`` (0: the most often) as
    often as the best's, and with no boundary in view takes the mode; practice's resets keep
    the first choice);
    ``explore_retry_every`` (0):
    after two misses every such retry tries the boundary away from the misses;
    ``follow_working`` (24; 0: off, the paper): once the skill's newest that many runtime labels
    hold a failure, execution takes the deepest point among the predicted successes within
    ``working_radius`` m of a runtime success that no later failure that close contradicted
    (where it has worked since the world changed), when any is in view.

    Other devices: ``prior`` — ``"auto"`` borrows the examples of the other devices of the
    device's kind (in the store and in ``prior_stores``) with weight ``prior_weight`` ×
    ``prior_half`` / (``prior_half`` + own labels), and then needs only
    ``prior_min_per_class`` own labels of each class; ``"none"`` (the paper) learns each device
    alone (priors need geometry features). Only the kinds in ``prior_kinds`` borrow (empty:
    every kind); the default leaves drawers out: they come in every size, and where one
    drawer's handle lies says little about another's (BENCHMARKS.md, the priors table).

    Lifelong: a runtime label down-weights older labels it contradicts within
    ``supersede_radius`` m by ``supersede_factor`` (0.05; 0.2 before session 12; paper:
    radius 0, off); ``forget_radius``
    (> ``supersede_radius``) down-weights every older label within it, of either class; the
    centre of the next search weighs the successes the same way; ``drift_radius`` (paper: 0,
    off; ours 0.03 m) looks for one vector, up to that long, by which the older examples moved
    to the places where the newest runtime labels agree with them (an arm whose calibration
    drifted) and fits on the older examples moved by it (``learning.drift``);
    ``training_window`` (0: all)
    fits on the newest ``training_window // 2`` successes and as many failures only.
    ``arm_check`` (paper: off; ours on): after every failed execution try the tool is held in
    free space ``arm_check_standoff`` m in front of the device and the head camera finds it
    (``perception.toolsight``); when it is at least ``arm_check_min`` m from where the arm says,
    the arm's calibration is corrected by that much for every later command
    (``executive.armcheck``) and the failed try is kept out of training.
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
    deepest_depth_from: str = "boundary"
    rate_tolerance: float = 1.0
    deepest_without_boundary: str = "largest"
    retry_choice: str = "first"
    retry_rate_tolerance: float = 0.0
    explore_retry_every: int = 2
    follow_working: int = 24
    working_radius: float = 0.01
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
    widen_depth: float = 0.02
    widen_step: float = 0.015
    widen_kinds: tuple = ("rocker", "toggle")
    tour_strategy: str = "explore"
    tour_on_device: bool = True
    tour_near_handoff: bool = True
    handoff_reach: float = 0.05
    zone_follows_device: bool = False
    repark_shift: float = 0.04
    repark_when_stopped: bool = True
    look_again_when_moved: bool = True
    repark_when_moved: bool = True
    repark_when_unlocated: bool = True
    candidates_in_zone: bool = False
    centre_on_successes: bool = True
    handoff_sigmas: float = 2.0
    explore_spacing: float = 0.015
    strategy_options: dict = field(default_factory=dict)
    prior: str = "auto"
    prior_weight: float = 1.0
    prior_half: float = 20.0
    prior_min_per_class: int = 1
    prior_stores: tuple = ()
    prior_kinds: tuple = ("rocker", "toggle")
    supersede_radius: float = 0.015
    supersede_factor: float = 0.05
    forget_radius: float = 0.0
    drift_radius: float = 0.03
    training_window: int = 400
    arm_check: bool = True
    arm_check_min: float = 0.006
    arm_check_standoff: float = 0.10

    def __post_init__(self):
        for name, value in vars(self).items():
            problem = out_of_range(name, value)
            if problem:
                raise ValueError(f"The '{name}' parameter of Settings {problem}. "
                                 f"Got {value!r} instead.")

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
                           forget_radius=self.forget_radius, window=self.training_window,
                           prior_kinds=self.prior_kinds, drift_radius=self.drift_radius)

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
    is not a setting, a value of the wrong type, outside its choices or out of its range
    (:func:`out_of_range`), is a ConfigError naming it."""
    import dataclasses
    from homeskills.errors import ConfigError
    from homeskills.plugins import did_you_mean
    fields = {f.name: f for f in dataclasses.fields(Settings)
              if f.default is not dataclasses.MISSING}
    out: dict[str, Any] = {}
    for item in items:
        name, sep, text = str(item).partition("=")
        name = name.strip()
        if not sep:
            raise ConfigError(f"--set {item}: expected NAME=VALUE")
        if name not in fields:
            raise ConfigError(f"--set {item}: no setting named '{name}'"
                              f"{did_you_mean(name, fields) or ' (docs/method.md lists them)'}")
        default = fields[name].default
        try:
            if isinstance(default, bool):
                if text.lower() not in ("true", "false", "1", "0", "yes", "no"):
                    raise ValueError(text)
                value: Any = text.lower() in ("true", "1", "yes")
            elif isinstance(default, tuple):          # e.g. prior_stores=a.sqlite,b.sqlite
                value = tuple(part.strip() for part in text.split(",") if part.strip())
            else:
                value = type(default)(text)
        except ValueError:
            wanted = {bool: "true or false", int: "an integer", float: "a number"}.get(
                type(default), type(default).__name__)
            raise ConfigError(f"--set {item}: {name} takes {wanted}, got {text!r}") from None
        choices = _choices(name)
        if choices is not None and value not in choices:
            raise ConfigError(f"--set {item}: {name} must be one of {', '.join(choices)}"
                              f"{did_you_mean(str(value), choices)}")
        problem = out_of_range(name, value)
        if problem:
            raise ConfigError(f"--set {item}: {name} {problem}")
        out[name] = value
    return out


_AT_LEAST = {"candidates_practice": 2, "candidates_runtime": 2, "pca_components": 1,
             "labels_per_visit": 1, "stable_labels": 1, "min_per_class": 1}
_POSITIVE = {"tour_sigma", "max_reference_offset", "localize_search", "localize_refine",
             "geometry_length", "runtime_sigma_scale", "prior_half", "arm_check_standoff",
             "widen_step"}
_BETWEEN = {"stable_kappa": (-1.0, 1.0), "supersede_factor": (0.0, 1.0)}
_ANY_NUMBER = {"deepest_margin", "rate_tolerance", "retry_rate_tolerance"}


def out_of_range(name: str, value: Any) -> str | None:
    """What a numeric setting's ``value`` must be, when it is not (None when it is fine):
    counts and lengths are never negative, sizes and radii the method divides by are
    positive, fractions lie in their interval; a decision margin or a rate tolerance may be
    any number."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or name in _ANY_NUMBER:
        return None
    if value != value:                  # NaN
        return "must be a number"
    if name in _AT_LEAST and value < _AT_LEAST[name]:
        return f"must be at least {_AT_LEAST[name]}"
    if name in _POSITIVE and not value > 0:
        return "must be greater than 0"
    if name in _BETWEEN:
        low, high = _BETWEEN[name]
        return None if low <= value <= high else f"must lie between {low:g} and {high:g}"
    return "must not be negative" if value < 0 else None


def _choices(name: str) -> list[str] | None:
    """The values a text setting takes (checked before anything is opened or stored)."""
    if name == "tour_strategy":
        from executive.querying import learning_strategy_names
        return learning_strategy_names()
    if name == "classifier_features":
        from learning.models import FEATURE_MODES
        return list(FEATURE_MODES)
    if name == "stop_rule":
        from learning.strategies import STOP_RULES
        return list(STOP_RULES)
    if name == "deepest_depth_from":
        from learning.choice import DEPTH_FROM
        return list(DEPTH_FROM)
    return {"execution_choice": ["deepest", "kde"], "mode_weighting": ["decision", "none"],
            "deepest_without_boundary": ["mode", "largest"],
            "retry_choice": ["first", "agreed"],
            "prior": ["auto", "none"]}.get(name)
