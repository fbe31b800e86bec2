"""The named stages of a device's evaluation — tour, train, pictures, trials, baselines,
curves, adaptation — each a function of what it needs that returns its typed result
(:mod:`executive.evaluation.results`). :func:`executive.evaluation.device.evaluate_device`
runs them in that order (the held-out sets of the curves are built before the baselines train,
as they always were, so that every stage meets the world in the same state).

The stages run the executive's own functions: the home tour and practice
(:func:`executive.api.tour` / :func:`~executive.api.train`), the trials (``operate``),
perception (:func:`executive.looking.look`), the execution choice
(:func:`executive.nodes.select.execution_point`) and the Act node's execute path.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from executive.evaluation.config import EvalConfig, derive_seed
from executive.evaluation.results import (AdaptationResult, AdaptationRun, BaselineResult,
                                          CurvesResult, HeldoutSize, LabelCounts, LabelRatio,
                                          Picture, PicturesResult, TourResult, TrainResult,
                                          TrialsResult)
from executive.evaluation.worldops import rescue
from skills.errors import RobotError

__all__ = ["Target", "tour_stage", "train_stage", "pictures_stage", "trials_stage",
           "heldout_stage", "baselines_stage", "curves_stage", "adaptation_stage"]

Log = Callable[[str], None]


@dataclass(frozen=True)
class Target:
    """The device under evaluation: its home's name, its kind, its skill pair, and how many
    practice poses its tour stop has."""

    home: str
    device: str
    kind: str
    pair: tuple[str, ...]
    n_poses: int


def tour_stage(session, target: Target, cfg: EvalConfig, *, log: Log,
               trace: Path | None = None) -> TourResult:
    """The home tour; a RobotError is the device's error (it is not evaluated further)."""
    from executive.api import tour
    t = time.perf_counter()
    log("home tour")
    try:
        tour(session, target.device, max_attempts=cfg.tour_attempts, trace=trace)
    except RobotError as exc:        # reported, and the other devices go on
        log(f"NOT EVALUATED: {exc}")
        return TourResult(error=str(exc))
    return TourResult(seconds=time.perf_counter() - t)


def train_stage(session, target: Target, cfg: EvalConfig, *, log: Log,
                trace: Callable[[int], Path | None] = lambda fault: None
                ) -> TrainResult | str:
    """Practice until converged (at most ``cfg.max_visits`` visits), resuming from the store
    after a fault up to three times; Table 1 from the store. A string: why practice stopped."""
    from executive.api import train
    t = time.perf_counter()
    visits = []

    def on_visit(state):
        visits.append(state.poses_done)
        labels = "  ".join(f"{s} {p}+/{n}-" for s, (n, p) in state.labels.items())
        log(f"practice visit {len(visits)}: {labels}  poses converged "
            f"{state.poses_done}/{state.poses_total}")

    states = None
    for fault in range(4):                  # training resumes from the store
        try:
            states = train(session, target.device,
                           max_visits=max(1, cfg.max_visits - len(visits)),
                           trace=trace(fault), on_visit=on_visit)
            break
        except RobotError as exc:
            log(f"practice fault ({exc}); the robot is put back at the parking pose")
            if fault == 3:
                return f"practice stopped: {exc}"
            rescue(session, target.device)
    seconds = time.perf_counter() - t
    state = states[0]
    return TrainResult(len(visits), state.poses_done, state.poses_total,
                       state.poses_done == state.poses_total,
                       {s: LabelCounts.of_store(session.store, target.device, s)
                        for s in target.pair}, seconds)


def pictures_stage(session, target: Target, cfg: EvalConfig, out: Path, seed: int, *,
                   log: Log) -> PicturesResult:
    """Fig. 9 overlays per skill: from the parking pose right after training, and a new view;
    the point marked is where execution would act, and acting there says whether it works."""
    from executive.evaluation.overlay import choice_margin, classify_view, draw_overlay
    from executive.evaluation.views import label_by_execution, look, new_view
    from executive.evaluation.worldops import drive, start_state
    t = time.perf_counter()
    log("overlay pictures")
    device, kind, pair = target.device, target.kind, target.pair
    info = session.store.device(device)
    pictures = []
    for skill in pair:
        model = session.models.get(device, skill)
        for which in ("converged", "new_view"):
            s = derive_seed(seed, "picture", device, skill, which)
            rng = np.random.default_rng(s)
            try:
                if which == "new_view":
                    new_view(session, device, int(rng.integers(len(info.practice_poses))), s)
                else:
                    drive(session.robot, info.parking_pose)
            except RobotError:         # no picture from a view the robot cannot reach
                rescue(session, device)
                continue
            session.world.set_device_state(device, **start_state(kind, pair, skill))
            view = look(session, device, skill, cfg.overlay_candidates, rng)
            decision, chosen, _ = classify_view(view, model, session.settings)
            verdict = ""
            if chosen is not None:
                ok = bool(label_by_execution(session, device, skill, view.points[[chosen]],
                                             kind=kind, pair=pair)[0])
                verdict = f" — acting there {'succeeded' if ok else 'FAILED'}"
            name = f"overlay_{target.home}_{device}_{skill.replace('.', '_')}_{which}.png"
            seen = "view at convergence (parking pose)" if which == "converged" else "a new view"
            title = f"{target.home} / {device} / {skill} — {seen}{verdict}"
            path = draw_overlay(out / "pictures" / name, view, decision, chosen, title=title,
                                margin=choice_margin(session.settings))
            pictures.append(Picture(skill, which, f"pictures/{path.name}",
                                    None if decision is None else float((decision > 0).mean()),
                                    verdict.endswith("succeeded")))
    return PicturesResult(tuple(pictures), time.perf_counter() - t)


def _run_trials(session, plan, *, target: Target, tries: int, method: str, log: Log,
                traces: Path | None = None) -> tuple:
    from executive.evaluation.trials import run_trial
    out = []
    for spec in plan:
        trace = None if traces is None else \
            traces / f"{method}__{spec.skill.replace('.', '_')}__{spec.index}.jsonl"
        r = run_trial(session, spec, kind=target.kind, pair=target.pair, tries=tries,
                      method=method, trace=trace)
        out.append(r)
        log(f"{method}: {spec.skill} trial {spec.index + 1} "
            f"{'succeeded' if r.success else 'FAILED'} after {r.tries} tr"
            f"{'y' if r.tries == 1 else 'ies'} ({len(out)}/{len(plan)})")
    return tuple(out)


def trials_stage(session, target: Target, plan, cfg: EvalConfig, *, log: Log,
                 traces: Path | None = None) -> TrialsResult:
    """The planned test trials with the learned classifier, then (with the 'open_loop'
    baseline) the same trials open loop from the pointer hint and from the tour."""
    from executive.evaluation.trials import run_open_loop
    t = time.perf_counter()
    runs = {"active": _run_trials(session, plan, target=target, tries=cfg.max_tries,
                                  method="active", log=log, traces=traces)}
    seconds = time.perf_counter() - t
    if "open_loop" in cfg.baselines:
        for source in ("hint", "tour"):
            runs[f"open loop ({source})"] = tuple(
                run_open_loop(session, s, kind=target.kind, pair=target.pair, source=source)
                for s in plan)
            done = runs[f"open loop ({source})"]
            log(f"open loop ({source}): {sum(r.success for r in done)}/{len(done)}")
    return TrialsResult(runs, seconds)


def heldout_stage(session, target: Target, cfg: EvalConfig, seed: int, *, log: Log
                  ) -> tuple[dict, float | None]:
    """Each skill's held-out set (fresh views, candidates labelled by execution) for the
    learning curves; ({}, None) when the configuration asks for none."""
    from executive.evaluation.views import heldout_set
    if not (cfg.heldout_views and cfg.heldout_candidates):
        return {}, None
    t = time.perf_counter()
    heldout = {}
    for skill in target.pair:
        heldout[skill] = heldout_set(session, target.device, skill, views=cfg.heldout_views,
                                     per_view=cfg.heldout_candidates, seed=seed,
                                     kind=target.kind, pair=target.pair,
                                     sigma_scale=cfg.heldout_sigma_scale)
        log(f"held-out set {skill}: {heldout[skill].positives} successes of "
            f"{len(heldout[skill].labels)}")
    return heldout, time.perf_counter() - t


def baselines_stage(session, target: Target, plan, cfg: EvalConfig, training: TrainResult,
                    stores: Path, seed: int, *, log: Log) -> dict[str, BaselineResult]:
    """Every learning baseline of ``cfg.baselines``: a store with the active learner's tour,
    trained with the baseline's strategy to the active learner's labels, then the same
    trials. A baseline that cannot be trained is reported and the others go on."""
    from executive.evaluation import baselines
    from executive.wiring import Session
    budget = training.budget
    found = {}
    for strategy in [b for b in cfg.baselines if b != "open_loop"]:
        t = time.perf_counter()
        log(f"baseline '{strategy}': training to the active learner's label counts {budget}")
        path = stores / f"{target.home}__{target.device}__{strategy}.sqlite"
        bstore = baselines.copy_tour(session.store, target.device, path)
        bsession = Session(home=session.home, store=bstore, registry=session.registry,
                           rng=np.random.default_rng(derive_seed(seed, strategy)),
                           settings=session.settings, world=session.world,
                           robot=session.robot)
        try:
            try:
                bvisits = baselines.train_to_budget(
                    bsession, target.device, budget, strategy,
                    max_visits=max(30, 6 * training.visits),
                    on_visit=lambda st, s=strategy: log(
                        f"{s} practice: " + "  ".join(f"{k} {p}+/{n}-" for k, (n, p)
                                                       in st.labels.items())))
            except RobotError as exc:     # reported; the other baselines go on
                log(f"baseline '{strategy}' NOT TRAINED: {exc}")
                found[strategy] = BaselineResult(strategy, error=str(exc))
                continue
            counts = {s: LabelCounts.of_store(bstore, target.device, s) for s in target.pair}
            runs = _run_trials(bsession, plan, target=target, tries=cfg.max_tries,
                               method=strategy, log=log)
            found[strategy] = BaselineResult(strategy, bvisits, counts, time.perf_counter() - t,
                                             runs, store=str(path))
        finally:
            bstore.close()
    return found


def curves_stage(session, target: Target, heldout: dict, baselines: dict[str, BaselineResult],
                 training: TrainResult, cfg: EvalConfig, out: Path,
                 heldout_seconds: float | None = None) -> CurvesResult:
    """Learning curves on the held-out sets: the active learner's and every trained
    baseline's (from its store); the active-vs-random label ratio; the curve pictures."""
    from learning.store import DeviceStore
    from executive.evaluation import curves
    space = session.models.space
    lines = {s: {"active": curves.learning_curve(session.store, target.device, s, h,
                                                 space=space)}
             for s, h in heldout.items()}
    for strategy, b in baselines.items():
        if not b.ok or not heldout:
            continue
        with DeviceStore.open(b.store) as bstore:
            for s, h in heldout.items():
                lines[s][strategy] = curves.learning_curve(bstore, target.device, s, h,
                                                           space=space)
    ratio = {s: LabelRatio.from_dict(curves.label_ratio(c["active"], c["random"],
                                                        shared=training.table1[s].tour))
             for s, c in lines.items() if "random" in c}
    pictures = {}
    if cfg.pictures and lines:
        from executive.evaluation.plots import plot_curves
        for s, c in lines.items():
            drawn = {k: v for k, v in c.items() if v}
            name = f"curve_{target.home}_{target.device}_{s.replace('.', '_')}.png"
            plot_curves(out / "pictures" / name, f"{target.home} / {target.device} / {s}",
                        drawn)
            pictures[s] = f"pictures/{name}"
    sizes = {s: HeldoutSize(int(len(h.labels)), h.positives) for s, h in heldout.items()}
    return CurvesResult(sizes, lines, ratio, pictures, heldout_seconds)


def adaptation_stage(session, target: Target, cfg: EvalConfig, *, log: Log
                     ) -> AdaptationResult:
    """Lifelong adaptation: the arm's calibration shifted, the device operated again without
    and with runtime learning; trials until first-try success is back."""
    from executive.evaluation import lifelong
    from executive.evaluation.trials import TrialResult
    t = time.perf_counter()
    plan = lifelong.adaptation_plan(cfg.seed, target.home, target.device, target.pair,
                                    cfg.adapt_trials, target.n_poses)
    found = {}
    for learn in (False, True):
        runs = lifelong.run_adaptation(session, plan, kind=target.kind, pair=target.pair,
                                       tries=cfg.max_tries, offset=cfg.calibration_offset,
                                       learn=learn, progress=log)
        first = [r["success"] and r["tries"] == 1 for r in runs]
        found[learn] = AdaptationRun(tuple(TrialResult.from_dict(r) for r in runs),
                                     tuple(first), lifelong.trials_to_recover(
                                         first, min(cfg.adapt_window, len(first))))
    return AdaptationResult(tuple(cfg.calibration_offset), cfg.adapt_window, found[False],
                            found[True], time.perf_counter() - t)
