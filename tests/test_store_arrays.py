"""Tests of the store's schema v3 extras: named array groups and each example's reference."""
import sqlite3

import numpy as np
import pytest

from learning import DeviceStore, Example, PCABasis, store_schema
from learning.errors import StoreError
from learning.store_records import npy_bytes


def _landmark_arrays(seed=0):
    rng = np.random.default_rng(seed)
    return {"template": rng.integers(0, 256, (9, 9, 2)).astype(np.uint8),
            "points": rng.normal(size=(5, 5, 3)).astype(np.float32),
            "reference": rng.normal(size=3),
            "ids": np.arange(4, dtype=np.int64),
            "focal": np.array([123.5])}


def test_skill_arrays_round_trip_with_their_dtypes(tmp_path):
    """Arrays stored under a group read back equal, with the same dtype and shape."""
    arrays = _landmark_arrays()
    arrays["points"][0, 0] = np.nan                       # NaN where the sensor saw nothing
    with DeviceStore.open(tmp_path / "s.db") as store:
        store.set_skill_arrays("sw", "up", "landmark", arrays)
    with DeviceStore.open(tmp_path / "s.db", read_only=True) as store:
        back = store.skill_arrays("sw", "up", "landmark")
    assert set(back) == set(arrays)
    for name, a in arrays.items():
        assert back[name].dtype == a.dtype and back[name].shape == a.shape, name
        assert np.array_equal(back[name], a, equal_nan=True), name


def test_a_group_replaces_its_previous_arrays_only(tmp_path):
    """Storing a group again drops its old names; other groups, skills and the basis stay."""
    rng = np.random.default_rng(1)
    basis = PCABasis(2).fit(rng.normal(size=(20, 5)))
    with DeviceStore.open(tmp_path / "s.db") as store:
        store.set_skill("sw", "up", basis=basis)
        store.set_skill_arrays("sw", "up", "landmark", _landmark_arrays())
        store.set_skill_arrays("sw", "up", "landmarks", {"x": np.ones(2)})   # a prefix clash
        store.set_skill_arrays("sw", "down", "landmark", {"y": np.zeros(3)})
        store.set_skill_arrays("sw", "up", "landmark", {"anchor": np.array([0.0, 0.01, 0.0])})
        assert list(store.skill_arrays("sw", "up", "landmark")) == ["anchor"]
        assert np.array_equal(store.skill_arrays("sw", "up", "landmarks")["x"], np.ones(2))
        assert list(store.skill_arrays("sw", "down", "landmark")) == ["y"]
        assert store.skill_arrays("sw", "up", "nothing") == {}
        # the basis is not disturbed by the groups, nor the groups by a new basis
        record = store.skill_record("sw", "up")
        assert np.allclose(record.basis.transform(np.ones((1, 5))),
                           basis.transform(np.ones((1, 5))))
        store.set_skill("sw", "up", basis=PCABasis(1).fit(rng.normal(size=(20, 5))))
        assert list(store.skill_arrays("sw", "up", "landmark")) == ["anchor"]
        # a group alone is no basis
        assert store.skill_record("sw", "down").basis is None


def test_storing_a_group_bumps_the_skill_version(tmp_path):
    """A new landmark changes the skill's state key (cached classifiers are refitted)."""
    with DeviceStore.open(tmp_path / "s.db") as store:
        before = store.state_key("sw", "up")
        store.set_skill_arrays("sw", "up", "landmark", {"a": np.ones(1)})
        middle = store.state_key("sw", "up")
        store.set_skill_arrays("sw", "up", "landmark", {"a": np.zeros(1)})
        assert before[3] < middle[3] < store.state_key("sw", "up")[3]


def test_a_group_stored_without_refit_keeps_the_skill_version(tmp_path):
    """Arrays no classifier learns from (the sightings written at every capture) are stored
    without changing the state key, so nothing is refitted for them."""
    with DeviceStore.open(tmp_path / "s.db") as store:
        store.set_skill_arrays("sw", "up", "landmark", {"a": np.ones(1)})
        before = store.state_key("sw", "up")
        store.set_skill_arrays("sw", "up", "sightings", {"count": np.asarray(3)}, refit=False)
        assert store.state_key("sw", "up") == before
        assert int(store.skill_arrays("sw", "up", "sightings")["count"]) == 3


def test_a_group_name_must_be_plain(tmp_path):
    """An empty group name or one with a dot is a StoreError."""
    with DeviceStore.open(tmp_path / "s.db") as store:
        for bad in ("", "land.mark"):
            with pytest.raises(StoreError, match="array group is a non-empty name without dots"):
                store.set_skill_arrays("sw", "up", bad, {"a": np.ones(1)})


def test_object_arrays_are_refused(tmp_path):
    """Arrays that would need pickle cannot be stored (the store keeps no pickles)."""
    with DeviceStore.open(tmp_path / "s.db") as store:
        with pytest.raises(ValueError):
            store.set_skill_arrays("sw", "up", "g", {"a": np.array([{"x": 1}], dtype=object)})
        assert store.skill_arrays("sw", "up", "g") == {}


def _examples_with_and_without_reference():
    return [Example(np.arange(3.0), 1, np.array([0.6, 0.0, 1.2]), origin="tour",
                    reference=np.array([0.61, 0.01, 1.19])),
            Example(np.arange(3.0) + 1, 0, np.array([0.6, 0.05, 1.2]), origin="practice"),
            Example(np.arange(3.0) + 2, 1, np.array([0.6, 0.0, 1.25]), origin="runtime",
                    reference=np.array([0.62, 0.0, 1.2]))]


def test_an_examples_reference_comes_back(tmp_path):
    """examples() returns each reference (None where there was none); example_arrays and
    example_places give NaN there, and example_places gives each origin."""
    stored = _examples_with_and_without_reference()
    with DeviceStore.open(tmp_path / "s.db") as store:
        for e in stored:
            store.append("sw", "up", e)
        back = store.examples("sw", "up")
        assert np.array_equal(back[0].reference, stored[0].reference)
        assert back[1].reference is None
        assert np.array_equal(back[2].reference, stored[2].reference)
        arrays = store.example_arrays("sw", "up")
        refs = arrays["references"]
        assert refs.shape == (3, 3) and refs.dtype == np.float64
        assert np.array_equal(refs[[0, 2]], np.stack([stored[0].reference,
                                                      stored[2].reference]))
        assert np.all(np.isnan(refs[1]))
        assert arrays["origins"].tolist() == ["tour", "practice", "runtime"]
        points, references, labels, origins = store.example_places("sw", "up")
        assert np.array_equal(points, np.stack([e.point for e in stored]))
        assert np.array_equal(references, refs, equal_nan=True)
        assert labels.tolist() == [1, 0, 1] and labels.dtype == np.int64
        assert origins.tolist() == ["tour", "practice", "runtime"]
        p2, r2, l2 = store.example_positions("sw", "up")
        assert np.array_equal(p2, points) and np.array_equal(r2, references, equal_nan=True)


def test_example_places_leave_out_wrong_state_failures(tmp_path):
    """Only usable examples are places; an empty skill gives empty arrays of the right shape."""
    with DeviceStore.open(tmp_path / "s.db") as store:
        for e in _examples_with_and_without_reference():
            store.append("sw", "up", e)
        store.mark_wrong_state("sw", "up", after_id=0)
        points, references, labels, origins = store.example_places("sw", "up")
        assert labels.tolist() == [1, 1] and origins.tolist() == ["tour", "runtime"]
        assert len(store.example_arrays("sw", "up", usable_only=False)["references"]) == 3
        empty = store.example_places("sw", "nothing")
        assert [a.shape for a in empty] == [(0, 3), (0, 3), (0,), (0,)]
        assert store.example_arrays("sw", "nothing")["references"].shape == (0, 3)


def test_a_reference_must_be_finite(tmp_path):
    """A reference with NaN is refused and nothing is stored."""
    with DeviceStore.open(tmp_path / "s.db") as store:
        with pytest.raises(StoreError, match="reference must be finite"):
            store.append("sw", "up", Example(np.zeros(3), 1, np.zeros(3),
                                             reference=np.array([0.0, np.nan, 1.0])))
        assert store.examples("sw", "up") == []


def test_a_v2_store_migrates_with_no_references(tmp_path):
    """An example written by schema v2 opens migrated to v3 with no reference (NaN arrays)."""
    path = tmp_path / "v2.db"
    conn = sqlite3.connect(path, isolation_level=None)
    conn.execute("PRAGMA journal_mode = WAL")
    conn.execute("BEGIN")
    conn.execute(f"PRAGMA application_id = {store_schema.APPLICATION_ID}")
    store_schema.MIGRATIONS[1](conn)
    store_schema.MIGRATIONS[2](conn)
    conn.execute("PRAGMA user_version = 2")
    conn.execute("INSERT INTO examples (device, skill, features, label, x, y, z, origin, stamp) "
                 "VALUES ('sw', 'up', ?, 1, 0.6, 0, 1.2, 'practice', 0)",
                 (npy_bytes(np.arange(4.0, dtype=np.float32)),))
    conn.execute("COMMIT")
    conn.close()
    with DeviceStore.open(path) as store:
        (example,) = store.examples("sw", "up")
        assert example.reference is None and example.label
        assert np.all(np.isnan(store.example_arrays("sw", "up")["references"]))
        store.append("sw", "up", Example(np.zeros(4), 0, np.zeros(3), reference=np.ones(3)))
        assert np.array_equal(store.examples("sw", "up")[1].reference, np.ones(3))
    conn = sqlite3.connect(path)
    assert conn.execute("PRAGMA user_version").fetchone()[0] == store_schema.schema_version()
    conn.close()
