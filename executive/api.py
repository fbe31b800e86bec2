"""The executive's operations as Python functions (the CLIs and the evaluation call these).

Each takes a :class:`executive.wiring.Session` and runs a tree built from the subtrees::

    session = open_session("hrl_lab", "/tmp/store.sqlite", image_size=(160, 120))
    tour(session, "rocker_switch")
    train(session, "rocker_switch", max_visits=4)
    result = operate(session, "rocker_switch", "rocker.on", tries=3, tag="trial-1")
    result.tries                      # executions it took
    session.store.discard("trial-1")  # forget what the trial learned
"""
from __future__ import annotations

import contextlib

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from executive.context import Context
from executive.loader import load_tree
from executive.nodes.runlog import name_tree
from executive.runner import RunResult, run_tree
from executive.subtrees import BuildEnv, operate as operate_tree, tour as tour_tree
from executive.subtrees import training as training_tree
from executive.tracing import Tracer
from homeskills.errors import ConfigError
from skills.errors import RobotError
from skills.params import did_you_mean

__all__ = ["OperateResult", "DeviceProgress", "tour", "train", "check_strategy", "operate",
           "run_file", "progress", "tour_devices"]


@dataclass
class OperateResult:
    """One operation of a device with retry."""

    device: str
    skill: str
    success: bool
    tries: int                        # skill executions (1 = first-try success)
    reason: str
    run: RunResult


@dataclass
class DeviceProgress:
    """Labels and convergence of one device, as the store holds them."""

    device: str
    labels: dict[str, tuple[int, int]] = field(default_factory=dict)  # skill -> (neg, pos)
    converged: dict[str, tuple[bool, ...]] = field(default_factory=dict)
    visits: int = 0                   # practice visits so far, over every training run
    wrong_state: dict[str, int] = field(default_factory=dict)  # skill -> failures kept out

    @property
    def poses_done(self) -> int:
        return sum(sum(flags) for flags in self.converged.values())

    @property
    def poses_total(self) -> int:
        return sum(len(flags) for flags in self.converged.values())


def _run(session, root, context: Context, trace: str | Path | Tracer | None) -> RunResult:
    with _tracing(session, trace) as tracer:
        return run_tree(root, context=context, tracer=tracer, **session.handles())


@contextlib.contextmanager
def _tracing(session, trace: str | Path | Tracer | None):
    """One tracer for a whole operation: a path is opened once, a Tracer is used as it is."""
    if isinstance(trace, Tracer):
        yield trace
        return
    tracer = Tracer(trace, clock=_clock(session))
    try:
        yield tracer
    finally:
        tracer.close()


def _clock(session):
    robot = session.robot
    return robot.time if robot is not None and hasattr(robot, "time") else None


def _check(result: RunResult, what: str) -> None:
    if result.interrupted:
        raise KeyboardInterrupt
    if result.fault:
        raise RobotError(f"{what} stopped: {result.fault}")


def tour_devices(session, device: str | None = None) -> list[str]:
    """The devices of the home's tour (or just ``device``, checked)."""
    names = [stop.device for stop in session.home.tour]
    if device is None:
        return names
    if device not in names:
        raise ConfigError(f"device '{device}' is not on the tour of home '{session.home.name}'"
                          f"{did_you_mean(device, names)} (tour: {', '.join(names)})")
    return [device]


def progress(session, device: str) -> DeviceProgress:
    """What the store holds for ``device`` now."""
    store = session.store
    info = store.device(device)
    balance = {s: store.label_balance(device, s) for s in info.skills}
    return DeviceProgress(device, {s: (b["negative"], b["positive"]) for s, b in balance.items()},
                          dict(info.converged), sum(store.visit_counts(device).values()),
                          {s: b["wrong_state"] for s, b in balance.items()})


def tour(session, device: str | None = None, *, max_attempts: int = 100,
         trace: str | Path | Tracer | None = None) -> list[DeviceProgress]:
    """Home-tour initialization of every tour device (or one); returns what it stored."""
    env = BuildEnv(session.home, session.registry)
    with _tracing(session, trace) as tracer:
        return [_tour_one(session, env, name, max_attempts, tracer)
                for name in tour_devices(session, device)]


def _tour_one(session, env: BuildEnv, name: str, max_attempts: int,
              tracer: Tracer) -> DeviceProgress:
    context = Context(origin="tour")
    result = _run(session, tour_tree(env, name, max_attempts=max_attempts,
                                     sigma=session.settings.tour_sigma,
                                     strategy=session.settings.tour_strategy),
                  context, tracer)
    _check(result, f"tour of '{name}'")
    if not result.ok:
        counts = progress(session, name).labels
        refused, reason = context.refusals.get(name, (0, ""))
        why = (f"; {refused} target(s) refused before any motion (the last: "
               f"{reason.removeprefix('refused: ')})") if refused else ""
        raise RobotError(f"tour of '{name}' did not get a success and a failure of its first "
                         f"skill and a success of its complement in {max_attempts} attempts: " +
                         ", ".join(f"{s} {p}+/{n}-" for s, (n, p) in counts.items()) + why)
    return progress(session, name)


def check_strategy(strategy: str | None) -> None:
    """ConfigError unless ``strategy`` is None or a registered query strategy."""
    from executive.querying import learning_strategy_names
    names = learning_strategy_names()
    if strategy is not None and strategy not in names:
        raise ConfigError(f"unknown strategy '{strategy}' (registered: {', '.join(names)})"
                          f"{did_you_mean(strategy, names)}")


def train(session, device: str | None = None, *, max_visits: int = 100,
          labels: int | None = None, strategy: str | None = None,
          trace: str | Path | Tracer | None = None,
          on_visit: Callable[[DeviceProgress], None] | None = None) -> list[DeviceProgress]:
    """Practise each device (or one) until its poses converge or ``max_visits`` visits.

    Resumable: convergence and examples live in the store. ``strategy`` (any registered query
    strategy: ``homeskills plugins strategies``) replaces active learning, e.g. for baselines.
    ``on_visit`` is called after each visit.
    """
    check_strategy(strategy)
    env = BuildEnv(session.home, session.registry)
    labels = labels or session.settings.labels_per_visit
    with _tracing(session, trace) as tracer:
        return [_train_one(session, env, name, max_visits, labels, strategy, tracer, on_visit)
                for name in tour_devices(session, device)]


def _train_one(session, env: BuildEnv, name: str, max_visits: int, labels: int,
               strategy: str | None, tracer: Tracer,
               on_visit: Callable[[DeviceProgress], None] | None) -> DeviceProgress:
    session.store.device(name)            # a clear error when the tour has not stored it
    visits = 0
    context = Context(origin="practice", strategy=strategy)   # keeps the round-robin
    while visits < max_visits:
        root = training_tree(env, name, max_visits=1, labels=labels)
        result = _run(session, root, context, tracer)
        _check(result, f"training of '{name}'")
        visits += 1
        state = progress(session, name)
        if on_visit is not None:
            on_visit(state)
        if state.poses_done == state.poses_total:
            break
    return progress(session, name)


def operate(session, device: str, skill: str, *, tries: int = 3, strategy: str = "mode",
            tag: str = "", skip_if_done: bool = False,
            trace: str | Path | Tracer | None = None) -> OperateResult:
    """Drive to ``device`` and run ``skill`` with retry; every outcome goes into the store
    (origin 'runtime', tagged ``tag`` so an evaluation can discard a trial's data).

    ``skip_if_done`` (the YAML ``operate`` node's default) does nothing when the robot believes
    the device is already in the skill's end state; off here, because an evaluation trial sets
    the device's state itself. ``tries`` (the skill's executions) is 0 for a skipped operation.
    The operation is logged in the store's runs table (``session.store.runs()``)."""
    if skill not in session.registry:
        session.registry.get(skill)           # raises PluginError naming what exists
    context = Context(origin="runtime", tag=tag)
    root = name_tree(operate_tree(BuildEnv(session.home, session.registry), device, skill,
                                  tries=tries, strategy=strategy, skip_if_done=skip_if_done),
                     "executive.api.operate")
    result = _run(session, root, context, trace)
    _check(result, f"operating '{device}'")
    state = context.state(device, skill)
    # the last try's reason, also when a fresh capture came after it (a drive again, a check)
    last = state.last_outcome
    reason = last.reason if last is not None and last.reason else result.message
    tries_made = sum(1 for e in context.log if (e["device"], e["skill"]) == (device, skill))
    return OperateResult(device, skill, result.ok, tries_made, reason, result)


def run_file(session, path: str | Path, *, tag: str = "",
             trace: str | Path | Tracer | None = None) -> tuple[RunResult, Context]:
    """Validate and run a YAML task tree; outcomes are stored with origin 'runtime', and each
    ``operate`` in it writes a run record naming the file."""
    root = name_tree(load_tree(path, home=session.home, registry=session.registry), str(path))
    context = Context(origin="runtime", tag=tag)
    result = _run(session, root, context, trace)
    return result, context
