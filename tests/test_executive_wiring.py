"""The wiring: sessions keep the simulated home's state and refuse a store of another home."""
import numpy as np
import pytest

from executive.wiring import open_session
from learning import DeviceRecord, DeviceStore
from learning.errors import StoreError


def test_simulated_devices_keep_their_state_between_sessions(tmp_path):
    """A light left on by one command is still on for the next, as in a real home."""
    store = tmp_path / "store.sqlite"
    s = open_session("hrl_lab", store, image_size=(80, 60))
    before = s.world.ground_truth("rocker_switch")["on"]
    s.world.set_device_state("rocker_switch", on=not before)
    s.close()
    s = open_session("hrl_lab", store, image_size=(80, 60))
    try:
        assert s.world.ground_truth("rocker_switch")["on"] is (not before)
    finally:
        s.close()


def test_a_store_toured_in_another_home_is_refused(tmp_path):
    """The same device name toured in hrl_lab cannot be used in aware_home: a clear error."""
    path = tmp_path / "store.sqlite"
    with DeviceStore.open(path) as store:
        store.add_device(DeviceRecord(name="rocker_switch", home="hrl_lab", kind="rocker",
                                      skills=("rocker.on", "rocker.off"),
                                      parking_pose=(0.0, 0.0, 0.0), hint=np.zeros(3),
                                      practice_poses=((1.0, 1.0, 0.0),)))
    with pytest.raises(StoreError, match="toured in home 'hrl_lab', not 'aware_home'"):
        open_session("aware_home", path, simulate=False)
    with DeviceStore.open(path) as store:
        assert [d.name for d in store.devices()] == ["rocker_switch"]


def _tour_examples(tmp_path, name, seed):
    from executive.api import tour
    from executive.settings import Settings
    settings = Settings.for_image(160, candidates_practice=120, candidates_runtime=120)
    s = open_session("hrl_lab", tmp_path / f"{name}.sqlite", seed=seed, image_size=(160, 120),
                     settings=settings)
    try:
        tour(s, "rocker_switch")
        return [(e.label, tuple(np.round(e.point, 6))) for skill in ("rocker.on", "rocker.off")
                for e in s.store.examples("rocker_switch", skill)]
    finally:
        s.close()


def test_the_same_seed_gives_the_same_tour(tmp_path):
    """Two home tours with one seed try the same points with the same outcomes; another seed
    does not."""
    first = _tour_examples(tmp_path, "a", seed=5)
    assert first == _tour_examples(tmp_path, "b", seed=5)
    assert first != _tour_examples(tmp_path, "c", seed=6)
