"""Typed results of a device's evaluation: one frozen dataclass per stage, and
:class:`DeviceResult`, the whole per-device result that ``DIR/results/*.json`` holds.

Each stage's ``to_dict()`` gives exactly the JSON the evaluation writes for that part, so
``DeviceResult.from_dict(d).to_dict() == d`` for every result file; ``from_dict`` is tolerant of
the optional parts (no pictures, no curves, no adaptation, a device that was not evaluated).
:mod:`executive.evaluation.tables` and :mod:`executive.evaluation.report` read these fields.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

from executive.evaluation.trials import TrialResult

__all__ = ["LabelCounts", "TourResult", "TrainResult", "Picture", "PicturesResult",
           "TrialsResult", "BaselineResult", "HeldoutSize", "LabelRatio", "CurvesResult",
           "AdaptationRun", "AdaptationResult", "DeviceResult", "device_results"]


def _runs(runs) -> tuple[TrialResult, ...]:
    return tuple(r if isinstance(r, TrialResult) else TrialResult.from_dict(r) for r in runs)


def _run_dicts(runs) -> list[dict]:
    return [r.to_dict() for r in runs]


@dataclass(frozen=True)
class LabelCounts:
    """A skill's labels (tour + practice; runtime outcomes are not counted): one Table 1 row."""

    positive: int
    negative: int
    total: int
    tour: int
    practice: int

    @classmethod
    def of_store(cls, store, device: str, skill: str) -> "LabelCounts":
        examples = [e for e in store.examples(device, skill) if e.origin != "runtime"]
        pos = int(sum(e.label for e in examples))
        return cls(pos, len(examples) - pos, len(examples),
                   sum(e.origin == "tour" for e in examples),
                   sum(e.origin == "practice" for e in examples))

    def to_dict(self) -> dict:
        return {"positive": self.positive, "negative": self.negative, "total": self.total,
                "tour": self.tour, "practice": self.practice}

    @classmethod
    def from_dict(cls, d: Mapping) -> "LabelCounts":
        return cls(*(d.get(k, 0) for k in ("positive", "negative", "total", "tour",
                                           "practice")))


def _table(table: Mapping | None) -> dict[str, LabelCounts]:
    return {s: LabelCounts.from_dict(c) for s, c in (table or {}).items()}


@dataclass(frozen=True)
class TourResult:
    """The home tour: how long it took, or why it failed (then the device is not evaluated)."""

    seconds: float | None = None
    error: str | None = None

    @property
    def ok(self) -> bool:
        return self.error is None

    def to_dict(self) -> dict:
        """The tour writes only its time (``timing.tour_s``) and, when it failed, ``error``."""
        return {} if self.ok else {"error": self.error}


@dataclass(frozen=True)
class TrainResult:
    """Practice until converged: visits, converged poses and Table 1 (labels per skill)."""

    visits: int
    poses_done: int
    poses_total: int
    converged: bool
    table1: dict[str, LabelCounts] = field(default_factory=dict)
    seconds: float | None = None

    @property
    def budget(self) -> dict[str, int]:
        """Labels per skill: what each baseline learner is trained to."""
        return {skill: c.total for skill, c in self.table1.items()}

    def to_dict(self) -> dict:
        """``training`` and ``table1`` of the device's result."""
        return {"training": {"visits": self.visits, "poses_done": self.poses_done,
                             "poses_total": self.poses_total, "converged": self.converged},
                "table1": {s: c.to_dict() for s, c in self.table1.items()}}

    @classmethod
    def from_dict(cls, d: Mapping) -> "TrainResult":
        t = d.get("training") or {}
        return cls(t.get("visits", 0), t.get("poses_done", 0), t.get("poses_total", 0),
                   bool(t.get("converged", False)), _table(d.get("table1")),
                   (d.get("timing") or {}).get("train_s"))


@dataclass(frozen=True)
class Picture:
    """One Fig. 9 overlay: its file and what the classifier and the chosen point did."""

    skill: str
    which: str
    path: str
    positive_fraction: float | None
    chosen_succeeded: bool

    def to_dict(self) -> dict:
        return {"skill": self.skill, "which": self.which, "path": self.path,
                "positive_fraction": self.positive_fraction,
                "chosen_succeeded": self.chosen_succeeded}

    @classmethod
    def from_dict(cls, d: Mapping) -> "Picture":
        return cls(d.get("skill", ""), d.get("which", ""), d.get("path", ""),
                   d.get("positive_fraction"), bool(d.get("chosen_succeeded", False)))


@dataclass(frozen=True)
class PicturesResult:
    """The overlays of every skill (the ``pictures`` list of the result)."""

    pictures: tuple[Picture, ...] = ()
    seconds: float | None = None

    def to_dict(self) -> dict:
        return {"pictures": [p.to_dict() for p in self.pictures]}


@dataclass(frozen=True)
class TrialsResult:
    """The test trials of the active learner and the open-loop baselines, by method."""

    runs: dict[str, tuple[TrialResult, ...]] = field(default_factory=dict)
    seconds: float | None = None          # the active learner's trials only

    def to_dict(self) -> dict:
        """These methods' entries of the result's ``trials``."""
        return {"trials": {m: _run_dicts(r) for m, r in self.runs.items()}}


@dataclass(frozen=True)
class BaselineResult:
    """A learner trained with another strategy to the active learner's labels, and its
    trials; ``error`` when it could not be trained (then it has no trials and no curve)."""

    strategy: str
    visits: int | None = None
    table1: dict[str, LabelCounts] = field(default_factory=dict)
    seconds: float | None = None
    runs: tuple[TrialResult, ...] = ()
    error: str | None = None
    store: str | None = None              # its store file (not in the JSON)

    @property
    def ok(self) -> bool:
        return self.error is None

    def to_dict(self) -> dict:
        """Its entry of the result's ``baselines`` (its trials go under ``trials``)."""
        if not self.ok:
            return {"error": self.error}
        return {"visits": self.visits, "table1": {s: c.to_dict() for s, c in self.table1.items()},
                "seconds": self.seconds}

    @classmethod
    def from_dict(cls, strategy: str, d: Mapping, runs=()) -> "BaselineResult":
        if d.get("error"):
            return cls(strategy, error=d["error"])
        return cls(strategy, d.get("visits"), _table(d.get("table1")), d.get("seconds"),
                   _runs(runs))


@dataclass(frozen=True)
class HeldoutSize:
    """A skill's held-out set: candidates labelled by execution, and how many succeeded."""

    size: int
    positives: int

    def to_dict(self) -> dict:
        return {"size": self.size, "positives": self.positives}


@dataclass(frozen=True)
class LabelRatio:
    """Practice labels random needs for the active learner's accuracy / those active needs."""

    target: float | None = None
    active: int | None = None
    random: int | None = None
    ratio: float | None = None

    def to_dict(self) -> dict:
        return {"target": self.target, "active": self.active, "random": self.random,
                "ratio": self.ratio}

    @classmethod
    def from_dict(cls, d: Mapping) -> "LabelRatio":
        return cls(d.get("target"), d.get("active"), d.get("random"), d.get("ratio"))


@dataclass(frozen=True)
class CurvesResult:
    """Held-out sets and learning curves: per skill, per learner, (labels, balanced accuracy);
    the label ratio where a random learner ran; the curve pictures."""

    heldout: dict[str, HeldoutSize] = field(default_factory=dict)
    curves: dict[str, dict[str, list]] = field(default_factory=dict)
    ratio: dict[str, LabelRatio] = field(default_factory=dict)
    pictures: dict[str, str] = field(default_factory=dict)
    seconds: float | None = None          # building the held-out sets

    def to_dict(self) -> dict:
        """``heldout`` and ``curves`` of the result (``curve_pictures`` is written last)."""
        curves = {}
        for skill, lines in self.curves.items():
            curves[skill] = {k: [list(p) for p in c] for k, c in lines.items()}
            if skill in self.ratio:
                curves[skill]["ratio"] = self.ratio[skill].to_dict()
        return {"heldout": {s: h.to_dict() for s, h in self.heldout.items()}, "curves": curves}

    @classmethod
    def from_dict(cls, d: Mapping) -> "CurvesResult":
        heldout = {s: HeldoutSize(h.get("size", 0), h.get("positives", 0))
                   for s, h in (d.get("heldout") or {}).items()}
        curves, ratio = {}, {}
        for skill, lines in (d.get("curves") or {}).items():
            curves[skill] = {k: [list(p) for p in c] for k, c in lines.items() if k != "ratio"}
            if lines.get("ratio") is not None:
                ratio[skill] = LabelRatio.from_dict(lines["ratio"])
        return cls(heldout, curves, ratio, dict(d.get("curve_pictures") or {}),
                   (d.get("timing") or {}).get("heldout_s"))


@dataclass(frozen=True)
class AdaptationRun:
    """One condition of the adaptation run: its trials, first-try successes, recovery."""

    runs: tuple[TrialResult, ...] = ()
    first_try: tuple[bool, ...] = ()
    recovered_after: int | None = None

    def to_dict(self) -> dict:
        return {"runs": _run_dicts(self.runs), "first_try": list(self.first_try),
                "recovered_after": self.recovered_after}

    @classmethod
    def from_dict(cls, d: Mapping | None) -> "AdaptationRun":
        d = d or {}
        return cls(_runs(d.get("runs", ())), tuple(d.get("first_try", ())),
                   d.get("recovered_after"))


@dataclass(frozen=True)
class AdaptationResult:
    """Lifelong adaptation to a miscalibrated arm, without and with runtime learning."""

    offset_m: tuple[float, ...]
    window: int
    no_learning: AdaptationRun
    learning: AdaptationRun
    seconds: float | None = None

    def to_dict(self) -> dict:
        """The result's ``adaptation``."""
        return {"offset_m": list(self.offset_m), "window": self.window,
                "no_learning": self.no_learning.to_dict(), "learning": self.learning.to_dict()}

    @classmethod
    def from_dict(cls, d: Mapping, seconds: float | None = None) -> "AdaptationResult":
        return cls(tuple(d.get("offset_m", ())), d.get("window", 0),
                   AdaptationRun.from_dict(d.get("no_learning")),
                   AdaptationRun.from_dict(d.get("learning")), seconds)


_KNOWN = ("home", "device", "config", "timing", "kind", "pair", "store", "error", "training",
          "table1", "pictures", "trials", "heldout", "curves", "baselines", "adaptation",
          "curve_pictures")


@dataclass(frozen=True)
class DeviceResult:
    """Everything the evaluation of one device found (``DIR/results/HOME__DEVICE.json``).

    A stage that did not run is None (``pictures``, ``curves``, ``adaptation``; all of them
    for a device whose tour or practice failed: ``error`` says why)."""

    home: str
    device: str
    config: dict = field(default_factory=dict)
    timing: dict = field(default_factory=dict)
    kind: str | None = None
    pair: tuple[str, ...] | None = None
    store: str | None = None
    error: str | None = None
    training: TrainResult | None = None
    pictures: PicturesResult | None = None
    trials: TrialsResult | None = None
    curves: CurvesResult | None = None
    baselines: dict[str, BaselineResult] | None = None
    adaptation: AdaptationResult | None = None
    extra: dict = field(default_factory=dict)     # keys this version does not know

    @property
    def evaluated(self) -> bool:
        """Whether the device could be evaluated (its tour and practice ran)."""
        return not self.error

    @property
    def converged(self) -> bool:
        return bool(self.training and self.training.converged)

    @property
    def table1(self) -> dict[str, LabelCounts]:
        return self.training.table1 if self.training else {}

    @property
    def max_tries(self) -> int | None:
        return self.config.get("max_tries")

    def all_trials(self) -> dict[str, tuple[TrialResult, ...]]:
        """Every method's trials: the active learner's, the open loops', each baseline's."""
        runs = dict(self.trials.runs) if self.trials else {}
        for name, b in (self.baselines or {}).items():
            if b.ok:
                runs[name] = b.runs
        return runs

    def to_dict(self) -> dict:
        """The result's JSON, key for key as the evaluation writes it."""
        d: dict[str, Any] = {"home": self.home, "device": self.device, "config": self.config,
                             "timing": self.timing}
        for key in ("kind", "pair", "store"):
            value = getattr(self, key)
            if value is not None:
                d[key] = list(value) if key == "pair" else value
        if self.error:
            d["error"] = self.error
        if self.training is not None:
            d.update(self.training.to_dict())
        if self.pictures is not None:
            d.update(self.pictures.to_dict())
        if self.trials is not None or self.baselines:
            d["trials"] = {m: _run_dicts(r) for m, r in self.all_trials().items()}
        if self.curves is not None:
            d.update(self.curves.to_dict())
        if self.baselines is not None:
            d["baselines"] = {name: b.to_dict() for name, b in self.baselines.items()}
        if self.adaptation is not None:
            d["adaptation"] = self.adaptation.to_dict()
        if self.curves is not None and self.curves.pictures:
            d["curve_pictures"] = dict(self.curves.pictures)
        d.update(self.extra)
        return d

    @classmethod
    def from_dict(cls, d: Mapping) -> "DeviceResult":
        """A result read back from its JSON (any part but ``home`` and ``device`` may be
        missing)."""
        timing = dict(d.get("timing") or {})
        trials = dict(d.get("trials") or {})
        baselines = None
        if "baselines" in d:
            baselines = {}
            for name, b in (d["baselines"] or {}).items():
                runs = trials.pop(name, ()) if not b.get("error") else ()
                baselines[name] = BaselineResult.from_dict(name, b, runs)
        pictures = None if "pictures" not in d else PicturesResult(
            tuple(Picture.from_dict(p) for p in d["pictures"] or ()), timing.get("pictures_s"))
        return cls(
            home=d.get("home", ""), device=d.get("device", ""), config=dict(d.get("config") or {}),
            timing=timing, kind=d.get("kind"),
            pair=tuple(d["pair"]) if d.get("pair") is not None else None,
            store=d.get("store"), error=d.get("error"),
            training=TrainResult.from_dict(d) if "training" in d or "table1" in d else None,
            pictures=pictures,
            trials=None if "trials" not in d else TrialsResult(
                {m: _runs(r) for m, r in trials.items()}, timing.get("trials_s")),
            curves=CurvesResult.from_dict(d) if "curves" in d or "heldout" in d else None,
            baselines=baselines,
            adaptation=None if not d.get("adaptation") else AdaptationResult.from_dict(
                d["adaptation"], timing.get("adaptation_s")),
            extra={k: v for k, v in d.items() if k not in _KNOWN})


def device_results(results) -> list[DeviceResult]:
    """``results`` (result dicts as saved, or DeviceResults) as DeviceResults."""
    return [r if isinstance(r, DeviceResult) else DeviceResult.from_dict(r) for r in results]
