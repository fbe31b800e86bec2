"""Learners to compare with active learning, trained from the same home tour.

Each baseline gets its own store holding a copy of the active learner's tour (device record,
PCA basis, hyperparameters, tour examples) and is then trained with another selection strategy
('random', 'closest') until it holds the same number of labels per skill as the active learner.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

from learning.store import DeviceStore

__all__ = ["copy_tour", "train_to_budget", "trim_to_budget"]


class _BudgetReached(Exception):
    """Raised from the visit callback to end training once every skill has its labels."""


def copy_tour(source: DeviceStore, device: str, path: str | Path) -> DeviceStore:
    """A new store at ``path`` with only what the home tour of ``device`` left in ``source``."""
    path = Path(path)
    for suffix in ("", "-wal", "-shm"):
        Path(str(path) + suffix).unlink(missing_ok=True)
    target = DeviceStore.open(path)
    record = source.device(device)
    target.add_device(dataclasses.replace(record, converged={}), replace=True)
    for skill in record.skills:
        skill_record = source.skill_record(device, skill)
        if skill_record is not None:
            target.set_skill(device, skill, basis=skill_record.basis,
                             hyperparams=dict(skill_record.hyperparams),
                             features=dict(skill_record.features))
        for example in source.examples(device, skill, origin="tour"):
            target.append(device, skill, dataclasses.replace(example, id=None))
    return target


def train_to_budget(session, device: str, budget: dict[str, int], strategy: str, *,
                    max_visits: int, on_visit=None, stall_visits: int = 10,
                    max_faults: int = 3) -> int:
    """Practise with ``strategy`` until every skill holds at least its ``budget`` of labels
    (or ``max_visits``); then trim each skill to exactly its budget. Returns the visits made.

    These strategies never converge, so a skill that has its labels is marked converged at
    every practice pose: the round-robin then practises only the skills still short. Training
    also ends when the skills still short gained no label in ``stall_visits`` visits (a learner
    that cannot make its skill succeed cannot reset the device for the complement). A robot
    that navigation leaves stuck is put back at the parking pose, up to ``max_faults`` times."""
    from executive.api import train
    visits = 0
    progress = {"short": -1, "since": 0}

    def visit(state):
        nonlocal visits
        visits += 1
        if on_visit is not None:
            on_visit(state)
        done = [s for s, n in budget.items() if sum(state.labels.get(s, (0, 0))) >= n]
        if len(done) == len(budget):
            raise _BudgetReached
        short = sum(sum(state.labels.get(s, (0, 0))) for s in budget if s not in done)
        progress["since"] = 0 if short != progress["short"] else progress["since"] + 1
        progress["short"] = short
        if progress["since"] >= stall_visits:     # e.g. no success to reset the device with
            raise _BudgetReached
        for skill in done:                  # practise only the skills still short of labels
            if not all(state.converged.get(skill, (False,))):
                for pose in range(len(state.converged.get(skill, ()))):
                    session.store.set_pose_converged(device, skill, pose, True)

    from executive.evaluation.worldops import rescue
    from skills.errors import RobotError
    for fault in range(max_faults + 1):        # training resumes from the store
        try:
            train(session, device, max_visits=max(1, max_visits - visits), strategy=strategy,
                  on_visit=visit)
            break
        except _BudgetReached:
            break
        except RobotError:
            if fault == max_faults:
                raise
            rescue(session, device)
    trim_to_budget(session.store, device, budget)
    return visits


def trim_to_budget(store: DeviceStore, device: str, budget: dict[str, int]) -> None:
    """Delete each skill's newest examples beyond its budget."""
    for skill, n in budget.items():
        extra = store.examples(device, skill)[n:]
        if extra:
            store.delete_examples(e.id for e in extra)
