"""The evaluation of one device, as one joblib task: its own SimWorld (pybullet client) and its
own store files; returns a JSON-able result and writes its pictures."""
from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from executive.evaluation.config import EvalConfig, derive_seed
from executive.evaluation.worldops import rescue
from skills.errors import RobotError

__all__ = ["evaluate_device", "make_settings", "result_path"]

def make_settings(cfg: EvalConfig):
    """The executive's settings for this evaluation; patch windows scale with the image width,
    so a small image sees the same neighbourhood of the device as the paper's 640×480."""
    from executive.settings import Settings
    method = dict(cfg.method)
    if cfg.prior_from:
        method["prior_stores"] = tuple(prior_stores(Path(cfg.prior_from)))
    return Settings.for_image(cfg.image_size[0], candidates_practice=cfg.candidates_practice,
                              candidates_runtime=cfg.candidates_runtime,
                              labels_per_visit=cfg.labels_per_visit, **method)


def prior_stores(folder: Path) -> list[str]:
    """The active learners' stores of a previous evaluation (not its baselines')."""
    return sorted(str(p) for p in (folder / "stores").glob("*.sqlite") if p.stem.count("__") == 1)


def _trace_path(cfg: EvalConfig, out: Path, home: str, device: str, part: str) -> Path | None:
    """Where the trace of one part of a device's evaluation goes (None: no traces)."""
    if not cfg.traces:
        return None
    path = Path(out) / "traces" / f"{home}__{device}__{part}.jsonl"
    path.parent.mkdir(parents=True, exist_ok=True)
    return path


def _trace_dir(cfg: EvalConfig, out: Path, home: str, device: str) -> Path | None:
    """The folder of a device's trial traces (None: no traces)."""
    if not cfg.traces:
        return None
    path = Path(out) / "traces" / f"{home}__{device}__trials"
    path.mkdir(parents=True, exist_ok=True)
    return path


def result_path(out: Path, home: str, device: str) -> Path:
    return Path(out) / "results" / f"{home}__{device}.json"


class _Log:
    """Plain progress lines, one per step, prefixed by the device and the elapsed time."""

    def __init__(self, name: str):
        self.name, self.t0 = name, time.perf_counter()

    def __call__(self, message: str) -> None:
        print(f"[{time.perf_counter() - self.t0:7.1f}s] {self.name}: {message}", flush=True)

    def elapsed(self) -> float:
        return time.perf_counter() - self.t0


def _label_counts(store, device: str, skill: str) -> dict:
    examples = [e for e in store.examples(device, skill) if e.origin != "runtime"]
    pos = sum(e.label for e in examples)
    return {"positive": int(pos), "negative": len(examples) - int(pos), "total": len(examples),
            "tour": sum(e.origin == "tour" for e in examples),
            "practice": sum(e.origin == "practice" for e in examples)}


def _sibling(session, store):
    from executive.wiring import Session
    return Session(home=session.home, store=store, registry=session.registry, rng=session.rng,
                   settings=session.settings, world=session.world, robot=session.robot)


def _trials(session, plan, *, kind, pair, tries, method, log, traces: Path | None = None
            ) -> list[dict]:
    from executive.evaluation.trials import run_trial
    out = []
    for spec in plan:
        trace = None if traces is None else \
            traces / f"{method}__{spec.skill.replace('.', '_')}__{spec.index}.jsonl"
        r = run_trial(session, spec, kind=kind, pair=pair, tries=tries, method=method,
                      trace=trace)
        out.append(r.to_dict())
        log(f"{method}: {spec.skill} trial {spec.index + 1} "
            f"{'succeeded' if r.success else 'FAILED'} after {r.tries} tr"
            f"{'y' if r.tries == 1 else 'ies'} ({len(out)}/{len(plan)})")
    return out


def _pictures(session, device, pair, kind, cfg, out: Path, seed: int) -> list[dict]:
    """Fig. 9 overlays per skill: from the parking pose right after training, and a new view."""
    from executive.evaluation.overlay import classify_view, draw_overlay
    from executive.evaluation.views import label_by_execution, look, new_view
    from executive.evaluation.worldops import drive, start_state
    info = session.store.device(device)
    pictures = []
    for skill in pair:
        record = session.store.skill_record(device, skill)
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
            name = f"overlay_{session.home.name}_{device}_{skill.replace('.', '_')}_{which}.png"
            title = (f"{session.home.name} / {device} / {skill} — "
                     f"{'view at convergence (parking pose)' if which == 'converged' else 'a new view'}"
                     f"{verdict}")
            path = draw_overlay(out / "pictures" / name, view, decision, chosen, title=title)
            pictures.append({"skill": skill, "which": which, "path": f"pictures/{path.name}",
                             "positive_fraction": (None if decision is None
                                                   else float((decision > 0).mean())),
                             "chosen_succeeded": verdict.endswith("succeeded")})
    return pictures


def evaluate_device(home: str, device: str, cfg_dict: dict, out: str) -> dict:
    """Tour → train → test trials → baselines → learning curves → adaptation for one device.

    ``home`` is a home name or a home file's path. Seeds, store and result files are named by
    the home's own name, so a home gives the same numbers whichever way it is named.

    BLAS runs single-threaded, as in joblib's worker processes, so that a device's numbers do
    not depend on ``--jobs`` (threaded reductions round differently)."""
    from threadpoolctl import threadpool_limits
    with threadpool_limits(limits=1):
        return _evaluate_device(home, device, cfg_dict, out)


def _evaluate_device(home: str, device: str, cfg_dict: dict, out: str) -> dict:
    from executive.api import tour, train
    from executive.evaluation import baselines, curves, lifelong
    from executive.evaluation.trials import plan_trials, run_open_loop
    from executive.evaluation.views import heldout_set
    from executive.wiring import load_home, open_session
    cfg, out = EvalConfig.from_dict(cfg_dict), Path(out)
    loaded = load_home(home)
    home_name = loaded.name
    log = _Log(f"{home_name}/{device}")
    seed = derive_seed(cfg.seed, "device", home_name, device)
    stores = out / "stores"
    stores.mkdir(parents=True, exist_ok=True)
    active_path = stores / f"{home_name}__{device}.sqlite"
    for suffix in ("", "-wal", "-shm"):
        Path(str(active_path) + suffix).unlink(missing_ok=True)
    session = open_session(loaded, active_path, seed=seed, image_size=cfg.image_size,
                           settings=make_settings(cfg), persist_world=False)
    from executive.evaluation.worldops import scale_navigation_error
    scale_navigation_error(session, cfg.nav_error_scale)
    result: dict = {"home": home_name, "device": device, "config": cfg.to_dict(), "timing": {}}
    try:
        spec = session.home.devices[device]
        kind = spec.kind
        stop = session.home.tour_stop(device)
        pair = tuple(stop.skills)
        result.update(kind=kind, pair=list(pair), store=str(active_path))
        t = time.perf_counter()
        log("home tour")
        try:
            tour(session, device, max_attempts=cfg.tour_attempts,
                 trace=_trace_path(cfg, out, home_name, device, "tour"))
        except RobotError as exc:        # reported, and the other devices go on
            log(f"NOT EVALUATED: {exc}")
            result["error"] = str(exc)
            return _save(result, out, home_name, device, log)
        result["timing"]["tour_s"] = time.perf_counter() - t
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
                states = train(session, device, max_visits=max(1, cfg.max_visits - len(visits)),
                               trace=_trace_path(cfg, out, home_name, device, f"train{fault}"),
                               on_visit=on_visit)
                break
            except RobotError as exc:
                log(f"practice fault ({exc}); the robot is put back at the parking pose")
                if fault == 3:
                    result["error"] = f"practice stopped: {exc}"
                    return _save(result, out, home_name, device, log)
                rescue(session, device)
        result["timing"]["train_s"] = time.perf_counter() - t
        state = states[0]
        result["training"] = {"visits": len(visits), "poses_done": state.poses_done,
                              "poses_total": state.poses_total,
                              "converged": state.poses_done == state.poses_total}
        result["table1"] = {skill: _label_counts(session.store, device, skill) for skill in pair}
        budget = {skill: result["table1"][skill]["total"] for skill in pair}
        n_poses = len(stop.practice_poses)

        if cfg.pictures:
            t = time.perf_counter()
            log("overlay pictures")
            result["pictures"] = _pictures(session, device, pair, kind, cfg, out, seed)
            result["timing"]["pictures_s"] = time.perf_counter() - t

        plan = plan_trials(cfg.seed, home_name, device, pair, cfg.trials_for(home_name, device),
                           n_poses)
        t = time.perf_counter()
        result["trials"] = {"active": _trials(session, plan, kind=kind, pair=pair,
                                              tries=cfg.max_tries, method="active", log=log,
                                              traces=_trace_dir(cfg, out, home_name, device))}
        result["timing"]["trials_s"] = time.perf_counter() - t

        if "open_loop" in cfg.baselines:
            for source in ("hint", "tour"):
                runs = [run_open_loop(session, s, kind=kind, pair=pair, source=source).to_dict()
                        for s in plan]
                result["trials"][f"open loop ({source})"] = runs
                log(f"open loop ({source}): {sum(r['success'] for r in runs)}/{len(runs)}")

        heldout = {}
        if cfg.heldout_views and cfg.heldout_candidates:
            t = time.perf_counter()
            for skill in pair:
                heldout[skill] = heldout_set(session, device, skill, views=cfg.heldout_views,
                                             per_view=cfg.heldout_candidates, seed=seed,
                                             kind=kind, pair=pair,
                                             sigma_scale=cfg.heldout_sigma_scale)
                log(f"held-out set {skill}: {heldout[skill].positives} successes of "
                    f"{len(heldout[skill].labels)}")
            result["timing"]["heldout_s"] = time.perf_counter() - t
        result["heldout"] = {s: {"size": int(len(h.labels)), "positives": h.positives}
                             for s, h in heldout.items()}
        result["curves"] = {s: {"active": curves.learning_curve(session.store, device, s, h, space=session.models.space)}
                            for s, h in heldout.items()}

        result["baselines"] = {}
        for strategy in ("random", "closest"):
            if strategy not in cfg.baselines:
                continue
            t = time.perf_counter()
            log(f"baseline '{strategy}': training to the active learner's label counts "
                f"{budget}")
            bstore = baselines.copy_tour(session.store, device,
                                         stores / f"{home_name}__{device}__{strategy}.sqlite")
            bsession = _sibling(session, bstore)
            bsession.rng = np.random.default_rng(derive_seed(seed, strategy))
            try:
                try:
                    bvisits = baselines.train_to_budget(
                        bsession, device, budget, strategy,
                        max_visits=max(30, 6 * len(visits)),
                        on_visit=lambda st, s=strategy: log(
                            f"{s} practice: " + "  ".join(f"{k} {p}+/{n}-" for k, (n, p)
                                                           in st.labels.items())))
                except RobotError as exc:     # reported; the other baselines go on
                    log(f"baseline '{strategy}' NOT TRAINED: {exc}")
                    result["baselines"][strategy] = {"error": str(exc)}
                    continue
                counts = {s: _label_counts(bstore, device, s) for s in pair}
                runs = _trials(bsession, plan, kind=kind, pair=pair, tries=cfg.max_tries,
                               method=strategy, log=log)
                result["trials"][strategy] = runs
                result["baselines"][strategy] = {"visits": bvisits, "table1": counts,
                                                 "seconds": time.perf_counter() - t}
                for s, h in heldout.items():
                    result["curves"][s][strategy] = curves.learning_curve(bstore, device, s, h, space=session.models.space)
            finally:
                bstore.close()
        for s in result["curves"]:
            if "random" in result["curves"][s]:
                result["curves"][s]["ratio"] = curves.label_ratio(
                    result["curves"][s]["active"], result["curves"][s]["random"],
                    shared=result["table1"][s]["tour"])

        if cfg.adapt_trials:
            t = time.perf_counter()
            adapt_plan = lifelong.adaptation_plan(cfg.seed, home_name, device, pair,
                                                  cfg.adapt_trials, n_poses)
            adaptation = {"offset_m": list(cfg.calibration_offset), "window": cfg.adapt_window}
            for learn in (False, True):
                runs = lifelong.run_adaptation(session, adapt_plan, kind=kind, pair=pair,
                                               tries=cfg.max_tries,
                                               offset=cfg.calibration_offset, learn=learn,
                                               progress=log)
                first = [r["success"] and r["tries"] == 1 for r in runs]
                key = "learning" if learn else "no_learning"
                adaptation[key] = {"runs": runs, "first_try": first,
                                   "recovered_after": lifelong.trials_to_recover(
                                       first, min(cfg.adapt_window, len(first)))}
            result["adaptation"] = adaptation
            result["timing"]["adaptation_s"] = time.perf_counter() - t

        if cfg.pictures and result["curves"]:
            from executive.evaluation.plots import plot_curves
            for s, c in result["curves"].items():
                lines = {k: v for k, v in c.items() if k in ("active", "random", "closest")}
                name = f"curve_{home_name}_{device}_{s.replace('.', '_')}.png"
                plot_curves(out / "pictures" / name, f"{home_name} / {device} / {s}", lines)
                result.setdefault("curve_pictures", {})[s] = f"pictures/{name}"
    finally:
        session.close()
    return _save(result, out, home_name, device, log)


def _save(result: dict, out: Path, home_name: str, device: str, log: _Log) -> dict:
    result["timing"]["total_s"] = log.elapsed()
    path = result_path(out, home_name, device)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(result, indent=1, default=_jsonable))
    log(f"done in {log.elapsed():.0f} s")
    return result


def _jsonable(value):
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return float(value)
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.bool_,)):
        return bool(value)
    raise TypeError(f"not JSON-serialisable: {type(value).__name__}")
