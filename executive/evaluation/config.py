"""What an evaluation run does: every count, size and seed in one dataclass."""
from __future__ import annotations

import zlib
from dataclasses import asdict, dataclass, field

import numpy as np

__all__ = ["EvalConfig", "derive_seed", "PAPER"]

PAPER = {"median_examples": 77, "max_examples": 145, "trials": 110, "first_try": 100,
         "within_two": 110}
"""The paper's Table 1 / Table 2 summary (Nguyen & Kemp)."""


def derive_seed(seed: int, *names: object) -> int:
    """A seed for one named part of the run (a device, a trial) that depends only on ``seed``
    and the names — never on the order the parts run in, so workers stay deterministic."""
    words = [zlib.crc32(str(n).encode()) for n in names]
    return int(np.random.SeedSequence([int(seed), *words]).generate_state(1)[0])


@dataclass
class EvalConfig:
    """The settings of one evaluation.

    ``trials``: test trials per skill (None: the paper's 10, and 5 for the HRL rocker);
    ``max_tries``: executions per trial at most; ``max_visits``: practice visits at most per
    device; ``tour_attempts``: home-tour attempts before giving up (the executive's default 30
    is too few for drawer.close, which rarely fails near the handed-over point); ``heldout_views`` × ``heldout_candidates``: the labelled held-out set of each skill
    (labelled by executing the skill), its candidates drawn
    from the skill's search prior with σ × ``heldout_sigma_scale``; ``adapt_trials``: trials of the lifelong-adaptation run
    per condition (0 skips it); ``calibration_offset``: the arm's calibration error it applies
    (base frame, metres); ``baselines``: which of 'open_loop', 'random', 'closest' to run;
    ``pictures``: draw overlays and plots.
    """

    seed: int = 0
    image_size: tuple[int, int] = (640, 480)
    candidates_practice: int = 3000
    candidates_runtime: int = 1500
    trials: int | None = None
    max_tries: int = 5
    max_visits: int = 100
    tour_attempts: int = 200
    labels_per_visit: int = 6
    heldout_views: int = 3
    heldout_candidates: int = 40
    heldout_sigma_scale: float = 0.5
    adapt_trials: int = 20
    adapt_window: int = 10
    calibration_offset: tuple[float, float, float] = (0.0, 0.0, -0.02)
    baselines: tuple[str, ...] = ("open_loop", "random", "closest")
    overlay_candidates: int = 1500
    pictures: bool = True
    method: dict = field(default_factory=dict)     # executive Settings overrides (the method)
    prior_from: str = ""          # a previous evaluation's folder: borrow from its stores
    nav_error_scale: float = 1.0  # the simulated base's navigation error × this
    traces: bool = False          # write the tour's and the training's traces (DIR/traces)
    extra: dict = field(default_factory=dict)

    def trials_for(self, home: str, device: str) -> int:
        """Test trials per skill of this device (the paper: 10, the HRL rocker 5)."""
        if self.trials is not None:
            return self.trials
        return 5 if home == "hrl_lab" else 10

    def to_dict(self) -> dict:
        d = asdict(self)
        d["image_size"] = list(self.image_size)
        d["calibration_offset"] = list(self.calibration_offset)
        d["baselines"] = list(self.baselines)
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "EvalConfig":
        d = dict(d)
        d["image_size"] = tuple(d["image_size"])
        d["calibration_offset"] = tuple(d["calibration_offset"])
        d["baselines"] = tuple(d["baselines"])
        return cls(**d)
