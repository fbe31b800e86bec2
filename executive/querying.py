"""Asking a query strategy what to label next, from a tree's handles and the current capture."""
from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = ["strategy_registry", "make_strategy", "build_query", "learning_strategy_names",
           "StrategyChoices", "widens"]


@functools.lru_cache(maxsize=1)
def _discovered():
    from learning.strategies import StrategyRegistry
    return StrategyRegistry.discover()


def strategy_registry(handles: dict[str, Any] | None = None):
    """The query strategies of this process (a handle ``strategies`` if the caller gave one)."""
    given = (handles or {}).get("strategies")
    return given if given is not None else _discovered()


def learning_strategy_names(handles: dict[str, Any] | None = None) -> list[str]:
    """Every registered query strategy's name."""
    return strategy_registry(handles).names()


class StrategyChoices(Sequence):
    """The values a tree's ``strategy`` parameter accepts: every registered query strategy,
    then ``extra`` (``"mode"``: act where execution would). Read from the registry when first
    asked, so a plugin's strategy is valid in a YAML tree without touching the core."""

    def __init__(self, *extra: str):
        self.extra = tuple(extra)

    def _names(self) -> tuple[str, ...]:
        return tuple(learning_strategy_names()) + self.extra

    def __getitem__(self, index):
        return self._names()[index]

    def __len__(self) -> int:
        return len(self._names())

    def __repr__(self) -> str:
        return repr(self._names())


def make_strategy(name: str, settings: Any, handles: dict[str, Any] | None = None, *,
                  borrowed: bool = False, widen: bool = True):
    """An instance of strategy ``name`` with the run's settings for the built-ins' options;
    ``borrowed``: the classifier also learns from other devices' examples (fewer own labels of
    each class are then enough before the stop rule may end learning, and the tour's explore
    looks for successes once the borrowed boundary keeps failing: ``seek_success``);
    ``widen``: ``active`` probes the success region before it stops (:func:`widens`)."""
    options: dict[str, Any] = {}
    if name == "active":
        minimum = settings.prior_min_per_class if borrowed else settings.min_per_class
        options = dict(stop=settings.stop_rule, min_per_class=minimum,
                       stable_labels=settings.stable_labels, stable_kappa=settings.stable_kappa,
                       widen_depth=settings.widen_depth if widen else 0.0,
                       widen_step=settings.widen_step)
    elif name == "explore":
        options = dict(spacing=settings.explore_spacing, seek_success=borrowed)
    options.update(getattr(settings, "strategy_options", {}).get(name, {}))
    return strategy_registry(handles).create(name, **options)


def build_query(handles: dict[str, Any], device: str, skill: str, capture, untried: np.ndarray):
    """What a strategy sees of the untried candidates ``untried`` of ``capture``."""
    from learning.strategies import Query
    store, models = handles["store"], handles["models"]
    positions = tried = labels = None
    geometry = capture.geometry
    if geometry is not None:
        positions = geometry[untried]
        tried, labels = tried_positions(store, device, skill, with_labels=True)
    return Query(np.asarray(capture.features)[untried], handles["rng"],
                 models.get(device, skill), store.counts(device, skill), positions, tried,
                 lambda k: models.earlier(device, skill, k), labels)


def widens(handles: dict[str, Any], device: str, skill: str,
           borrowed: bool | None = None) -> bool:
    """Whether learning (device, skill) probes its success region before it stops: the
    device's kind is in the settings' ``widen_kinds`` (every kind when that is empty, or when
    the store does not know the device) and the skill does not borrow other devices' examples
    (theirs were widened where they were learned, and fill its region; ``borrowed``: what
    :func:`borrows` says, when the caller already asked)."""
    if borrows(handles, device, skill) if borrowed is None else borrowed:
        return False
    kinds = handles["settings"].widen_kinds
    if not kinds:
        return True
    from learning.errors import StoreError
    try:
        return handles["store"].device(device).kind in kinds
    except StoreError:
        return True


def borrows(handles: dict[str, Any], device: str, skill: str) -> bool:
    """Whether the classifier of (device, skill) learns from other devices' examples too."""
    return len(handles["models"].borrowed(device, skill)) > 0


def tried_positions(store, device: str, skill: str, *, with_labels: bool = False):
    """Where the skill was tried on the device, relative to the located reference of each try's
    capture (examples without a located reference are left out); ``with_labels``: and whether
    it succeeded there, as a second array."""
    points, references, labels = store.example_positions(device, skill)
    geometry = points - references
    located = np.all(np.isfinite(geometry), axis=1)
    if with_labels:
        return geometry[located], np.asarray(labels)[located].astype(bool)
    return geometry[located]
