"""Tests of the device store's contents: devices, skills, examples, model cache, runs."""
import numpy as np
import pytest

from learning import (BalancedSVM, DeviceRecord, DeviceStore, Example, PCABasis, RunRecord)
from learning.errors import StoreError


def _device(name="orange_switch"):
    return DeviceRecord(name=name, home="aware_home", kind="toggle",
                        skills=("light_switch.up", "light_switch.down"),
                        parking_pose=(1.0, 2.0, 0.5), hint=np.array([0.6, 0.1, 1.2]),
                        practice_poses=tuple((float(i), 0.0, 0.0) for i in range(8)))


def _examples(n, dim=20, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(n, dim)).astype(np.float32)
    y = X[:, 0] > 0.8
    return [Example(X[i], bool(y[i]), rng.normal(size=3), frame_id=f"f{i // 5}", pose_id=i % 8,
                    origin="practice" if i % 3 else "tour", stamp=float(i)) for i in range(n)]


def test_device_round_trip_and_pose_convergence(tmp_path):
    """A stored device reads back equal; per-pose convergence is per skill; replace is explicit."""
    with DeviceStore.open(tmp_path / "s.db") as store:
        store.add_device(_device())
        store.set_pose_converged("orange_switch", "light_switch.up", 2)
        store.set_pose_converged("orange_switch", "light_switch.up", 5)
        store.set_pose_converged("orange_switch", "light_switch.up", 5, converged=False)
        d = store.device("orange_switch")
        assert d.skills == ("light_switch.up", "light_switch.down")
        assert d.parking_pose == (1.0, 2.0, 0.5) and np.allclose(d.hint, [0.6, 0.1, 1.2])
        assert len(d.practice_poses) == 8 and d.practice_poses[3] == (3.0, 0.0, 0.0)
        assert d.converged["light_switch.up"] == (False, False, True) + (False,) * 5
        assert not any(d.converged["light_switch.down"])
        with pytest.raises(StoreError, match="already stored"):
            store.add_device(_device())
        store.add_device(_device(), replace=True)
        with pytest.raises(StoreError, match="stored devices: orange_switch"):
            store.device("nope")
        assert [x.name for x in store.devices()] == ["orange_switch"]


def test_examples_round_trip_filter_and_discard(tmp_path):
    """Examples read back bit-exact in order; origin/tag filters; delete and discard remove."""
    examples = _examples(12)
    with DeviceStore.open(tmp_path / "s.db") as store:
        ids = [store.append("sw", "up", e) for e in examples]
        store.append("sw", "up", Example(np.zeros(20), 1, np.zeros(3), origin="runtime",
                                         tag="trial-7"))
        back = store.examples("sw", "up")
        assert [e.id for e in back[:12]] == ids
        assert all(np.array_equal(a.features, b.features) and a.label == b.label
                   and np.allclose(a.point, b.point) and a.pose_id == b.pose_id
                   for a, b in zip(examples, back))
        assert len(store.examples("sw", "up", origin="tour")) == 4
        assert len(store.examples("sw", "up", tag="trial-7")) == 1
        assert store.discard("trial-7") == 1 and len(store.examples("sw", "up")) == 12
        assert store.delete_examples(ids[:2]) == 2 and len(store.examples("sw", "up")) == 10
        assert store.examples("sw", "down") == []
        with pytest.raises(StoreError, match="origin 'bogus'"):
            store.append("sw", "up", Example(np.zeros(20), 1, np.zeros(3), origin="bogus"))


def test_runs_and_read_only(tmp_path):
    """Runs read back with their JSON reason; a read-only store reads but refuses writes."""
    path = tmp_path / "s.db"
    with DeviceStore.open(path) as store:
        store.add_run(RunRecord("sw", "up", 10.0, "failure", 1, {"why": "no light change"}))
        store.add_run(RunRecord("sw", "up", 11.0, "success", 2, ["retry", 1], tag="eval"))
        store.add_run(RunRecord("dr", "open", 12.0, "success"))
    with DeviceStore.open(path, read_only=True) as store:
        runs = store.runs(device="sw")
        assert [r.outcome for r in runs] == ["failure", "success"]
        assert runs[0].reason == {"why": "no light change"} and runs[1].tries == 2
        assert len(store.runs(tag="eval")) == 1 and len(store.runs()) == 3
        with pytest.raises(StoreError, match="read-only"):
            store.add_run(RunRecord("sw", "up", 13.0, "success"))
    with pytest.raises(StoreError, match="no device store there"):
        DeviceStore.open(tmp_path / "missing.db", read_only=True)


def test_last_success_is_the_skill_with_the_newest_positive(tmp_path):
    """last_success reads the newest successful example among the given skills."""
    import numpy as np
    from learning import DeviceStore, Example
    with DeviceStore.open(tmp_path / "s.sqlite") as store:
        assert store.last_success("d", ("on", "off")) is None
        for skill, label in (("on", True), ("off", False), ("off", True), ("on", False)):
            store.append("d", skill, Example(features=np.zeros(4, np.float32), label=label,
                                              point=np.zeros(3)))
        assert store.last_success("d", ("on", "off")) == "off"
        assert store.last_success("d", ("on",)) == "on"
        assert store.last_success("other", ("on", "off")) is None
