"""The training window: a store that grows for life fits on its newest successes and failures."""
import numpy as np

from learning.models import FeatureSpace, SkillModels, newest_per_class
from learning.store import DeviceStore, Example


def _append(store, label, x, located=True):
    ref = np.zeros(3)
    store.append("d", "s", Example(np.zeros(4, np.float32), label, np.array([x, 0.0, 0.0]),
                                   reference=ref if located else None))


def test_newest_per_class_keeps_order_and_both_classes():
    """The last k of each class, in their original order; a rare class keeps all it has."""
    labels = np.array([1, 0, 0, 1, 1, 1, 0, 1])
    assert newest_per_class(labels, 2).tolist() == [2, 5, 6, 7]
    assert newest_per_class(np.array([1, 1, 1, 0]), 5).tolist() == [0, 1, 2, 3]


def test_store_reads_only_the_newest_of_each_class(tmp_path):
    """example_places(newest_per_class=k) reads k per class from the end, located only."""
    with DeviceStore.open(tmp_path / "s.db") as store:
        for i in range(10):
            _append(store, i % 3 == 0, float(i))          # successes at 0, 3, 6, 9
        _append(store, False, 99.0, located=False)        # no reference: left out
        points, refs, labels, _ = store.example_places("d", "s", newest_per_class=2,
                                                       located_only=True)
        assert points[:, 0].tolist() == [6.0, 7.0, 8.0, 9.0]
        assert labels.tolist() == [1, 0, 0, 1]
        assert len(store.example_places("d", "s")[2]) == 11


def test_a_window_changes_what_the_classifier_learned(tmp_path):
    """Old failures where the skill now succeeds are outvoted only once the window drops them."""
    with DeviceStore.open(tmp_path / "s.db") as store:
        for _ in range(30):                               # years ago: failing at x = 0
            _append(store, False, 0.0)
            _append(store, True, 0.02)
        for _ in range(6):                                # lately: succeeding at x = 0
            _append(store, True, 0.0)
            _append(store, False, -0.02)
        at_zero = FeatureSpace("geometry").transform(None, np.zeros((1, 3)), None)
        everything = SkillModels(store, FeatureSpace("geometry")).get("d", "s")
        windowed = SkillModels(store, FeatureSpace("geometry"), window=12).get("d", "s")
        assert everything.decision_function(at_zero)[0] < 0
        assert windowed.decision_function(at_zero)[0] > 0
