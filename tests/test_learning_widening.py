"""Tests of learning.widening: the probe that asks where the success region may go on, and
Active asking it before its stop rule ends learning."""
import numpy as np
import pytest

from executive.querying import make_strategy
from executive.settings import Settings, parse_overrides
from homeskills.errors import ConfigError
from learning.strategies import Active, Query
from learning.widening import predicted_depth, widening_probe

CM = 0.01
# candidates on a device's face: a 5 mm grid, 6 cm each way (x = 0: the face's plane)
_Y, _Z = np.meshgrid(np.arange(-3, 3.01, 0.5) * CM, np.arange(-3, 3.01, 0.5) * CM)
FACE = np.column_stack([np.zeros(_Y.size), _Y.ravel(), _Z.ravel()])
# a rocker's labels as active learning leaves them: failures below the axis, successes in a
# thin band just above it, nothing labelled higher up
FAILED = np.array([[0, y * CM, -0.5 * CM] for y in (-1, 0, 1)])
SUCCEEDED = np.array([[0, y * CM, 0.3 * CM] for y in (-1, 0, 1)])
TRIED = np.vstack([FAILED, SUCCEEDED])
LABELS = np.array([False] * 3 + [True] * 3)
OPTIONS = dict(depth=2 * CM, step=1.5 * CM)


def _band(positions):
    """A classifier that learned only the labelled band: success for 0 < z < 0.6 cm."""
    z = np.asarray(positions, float)[:, 2]
    return np.minimum(z, 0.6 * CM - z) / CM


def test_the_probe_goes_next_to_a_success_away_from_every_failure():
    decision = _band(FACE)
    index, reason = widening_probe(FACE, decision, TRIED, LABELS, **OPTIONS)
    point = FACE[index]
    to_success = np.linalg.norm(SUCCEEDED - point, axis=1).min()
    to_failure = np.linalg.norm(FAILED - point, axis=1).min()
    assert 0.75 * CM <= to_success <= 1.5 * CM
    assert to_failure >= 0.8 * CM + 0.5 * CM   # farther than the deepest success (0.8 cm) + gain
    assert decision[index] <= 0 and point[2] > 0.3 * CM   # predicted to fail, above the band
    assert reason.startswith("widening") and f"{to_failure * 100:.1f} cm from every" in reason


def test_no_probe_once_the_predicted_region_is_deep_enough():
    wide = np.where(FACE[:, 2] > -1.0 * CM, 1.0, -1.0)     # success from 1 cm below up
    assert predicted_depth(FACE, wide) >= 3.5 * CM - 1e-9
    assert widening_probe(FACE, wide, TRIED, LABELS, **OPTIONS) is None
    assert predicted_depth(FACE, _band(FACE)) == pytest.approx(0.5 * CM)
    assert widening_probe(FACE, _band(FACE), TRIED, LABELS, **OPTIONS) is not None


def test_probes_end_whether_they_fail_or_succeed():
    """Failed probes remove the places near them; successful ones must each cover new ground
    (half a step from every success), so neither can go on for ever."""
    for outcome in (False, True):
        tried, labels = TRIED.copy(), LABELS.copy()
        for probes in range(1, 200):
            found = widening_probe(FACE, _band(FACE), tried, labels, **OPTIONS)
            if found is None:
                break
            tried = np.vstack([tried, FACE[found[0]]])
            labels = np.append(labels, outcome)
        assert found is None and probes < (10 if not outcome else 40), (outcome, probes)


def test_no_probe_without_both_classes_or_when_off():
    decision = _band(FACE)
    assert widening_probe(FACE, decision, SUCCEEDED, np.ones(3, bool), **OPTIONS) is None
    assert widening_probe(FACE, decision, FAILED, np.zeros(3, bool), **OPTIONS) is None
    assert widening_probe(FACE, decision, TRIED, LABELS, **dict(OPTIONS, depth=0.0)) is None
    with pytest.raises(ValueError, match="one label per tried point"):
        widening_probe(FACE, decision, TRIED, LABELS[:2], **OPTIONS)


class _Height:
    """A stand-in classifier over FACE (features = positions): the labelled band only."""

    def decision_function(self, X):
        return _band(X)


def _converging_query(**kw):
    return Query(FACE, np.random.default_rng(0), _Height(), (6, 6),
                 earlier=lambda k: _Height(), positions=FACE, **kw)


def test_active_probes_instead_of_converging_and_the_paper_stops():
    widened = Active(stop="stable", widen_depth=2 * CM).select(
        _converging_query(tried=TRIED, tried_labels=LABELS))
    assert widened.index is not None and not widened.converged
    assert widened.reason.startswith("widening") and "converged" in widened.reason
    assert np.array_equal(FACE[widened.index],
                          FACE[widening_probe(FACE, _band(FACE), TRIED, LABELS, **OPTIONS)[0]])
    paper = Active(stop="stable").select(_converging_query(tried=TRIED, tried_labels=LABELS))
    assert paper.converged and paper.index is None
    unknown = Active(stop="stable", widen_depth=2 * CM).select(_converging_query(tried=TRIED))
    assert unknown.converged     # without the labels of the tried points it cannot probe


def test_the_settings_reach_active_and_are_checked():
    settings = Settings(widen_depth=0.03, widen_step=0.01)
    active = make_strategy("active", settings)
    assert (active.widen_depth, active.widen_step) == (0.03, 0.01)
    assert make_strategy("active", Settings(widen_depth=0.0)).widen_depth == 0.0
    with pytest.raises(ConfigError, match="widen_step must be greater than 0"):
        parse_overrides(["widen_step=0"])
    with pytest.raises(ConfigError, match="widen_depth must not be negative"):
        parse_overrides(["widen_depth=-0.01"])


def test_the_executive_query_carries_where_each_try_succeeded(tmp_path):
    """build_query gives a strategy the tried points relative to each try's located reference,
    and whether each succeeded (examples without a located reference are left out)."""
    from types import SimpleNamespace

    from executive.querying import build_query
    from learning import DeviceStore, Example
    from learning.models import FeatureSpace, SkillModels
    ref = np.array([0.6, 0.0, 1.0])
    with DeviceStore.open(tmp_path / "s.db") as store:
        for where, label in ((TRIED[0], 0), (TRIED[3], 1), (TRIED[4], 1)):
            store.append("sw", "up", Example(np.zeros(4), label, ref + where, origin="practice",
                                             reference=ref))
        store.append("sw", "up", Example(np.zeros(4), 0, ref, origin="practice"))
        handles = {"store": store, "rng": np.random.default_rng(0),
                   "models": SkillModels(store, FeatureSpace("geometry", 0.006))}
        capture = SimpleNamespace(features=FACE / 0.006, geometry=FACE)
        query = build_query(handles, "sw", "up", capture, np.arange(5))
    assert np.allclose(query.tried, TRIED[[0, 3, 4]])
    assert query.tried_labels.tolist() == [False, True, True]
    assert np.allclose(query.positions, FACE[:5])


def test_only_the_widened_kinds_probe(tmp_path):
    """widens() reads the device's kind from the store: the default widens rockers and toggles,
    not drawers; an empty widen_kinds widens every kind; a skill that borrows never widens;
    make_strategy(widen=False) gives an Active that stops where the stop rule says."""
    from types import SimpleNamespace

    from executive.querying import widens
    from learning import DeviceRecord, DeviceStore
    with DeviceStore.open(tmp_path / "s.db") as store:
        for name, kind in (("sw", "toggle"), ("dr", "drawer")):
            store.add_device(DeviceRecord(name, "home", kind, ("a", "b"), (0, 0, 0),
                                          np.zeros(3), ((0.0, 0.0, 0.0),)))
        lends = {"sw": 0, "dr": 0}
        models = SimpleNamespace(borrowed=lambda device, skill: [None] * lends[device])
        handles = {"store": store, "settings": Settings(), "models": models}
        assert widens(handles, "sw", "up") and not widens(handles, "dr", "open")
        handles["settings"] = Settings(widen_kinds=())
        assert widens(handles, "dr", "open")
        lends["dr"] = 3                  # borrowing: the lenders' examples fill the region
        assert not widens(handles, "dr", "open")
    assert make_strategy("active", Settings(), widen=False).widen_depth == 0.0
    assert parse_overrides(["widen_kinds=rocker,drawer"]) == {"widen_kinds": ("rocker", "drawer")}
