"""Device mechanics on their own: bistable switches, drawer friction, build errors, determinism."""
from __future__ import annotations

import types

import numpy as np
import pybullet as p
import pytest

from homeskills.errors import ConfigError
from worlds.devices import build_device
from worlds.kinds import device_kind
from worlds.engine import new_client


def _spec(kind, **kw):
    size = (0.46, 0.2) if kind == "drawer" else (0.07, 0.11)
    return types.SimpleNamespace(name=f"test-{kind}", kind=kind, size=size,
                                 mechanics=kw.get("mechanics"), appearance=kw.get("appearance"))


@pytest.fixture
def client():
    c = new_client(0)
    yield c
    p.disconnect(c)


def _settle(client, device, seconds=0.5):
    for _ in range(int(seconds * 240)):
        device.before_step()
        p.stepSimulation(physicsClientId=client)


@pytest.mark.parametrize("kind", ["toggle", "rocker"])
def test_switch_rests_in_either_state(client, kind):
    """A switch set on or off stays there, and its room light follows it."""
    device = build_device(client, _spec(kind), np.eye(4))
    for on in (True, False, True):
        device.set_state(on=on)
        _settle(client, device)
        assert device.state()["on"] is on
        assert device.light_on() is on
        assert abs(abs(device.state()["angle"]) - device.mechanics.throw) < 0.01


@pytest.mark.parametrize("kind", ["toggle", "rocker"])
def test_switch_snaps_to_the_nearer_end(client, kind):
    """Released just past the middle, the detent carries the switch to that side's end stop."""
    device = build_device(client, _spec(kind), np.eye(4))
    joint = 0 if kind == "toggle" else 1
    for start, expected in ((0.2, True), (-0.2, False)):
        p.resetJointState(device.body, joint, start * device.mechanics.throw, 0.0,
                          physicsClientId=client)
        _settle(client, device)
        assert device.state()["on"] is expected
        assert abs(device.state()["angle"]) > 0.9 * device.mechanics.throw


def test_drawer_friction_stops_it_and_limits_hold(client):
    """A moving drawer comes to rest by friction; it never leaves [0, travel]."""
    device = build_device(client, _spec("drawer"), np.eye(4))
    device.set_state(open=0.15)
    p.resetJointState(device.body, 0, 0.15, 0.3, physicsClientId=client)
    _settle(client, device, 0.5)
    opening = device.state()["open"]
    assert 0.15 < opening < 0.20
    _settle(client, device, 0.5)
    assert device.state()["open"] == pytest.approx(opening, abs=1e-4)
    device.set_state(open=0.29)
    p.resetJointState(device.body, 0, 0.29, 2.0, physicsClientId=client)
    _settle(client, device, 0.5)
    assert device.state()["open"] <= device.mechanics.travel + 0.005


def test_drawer_handle_is_invisible_to_depth(client):
    """The drawer's metal handle link is listed for the depth sensor to miss."""
    device = build_device(client, _spec("drawer"), np.eye(4))
    assert device.no_depth_links == [(device.body, 2)]
    assert device.light_on() is None


def test_build_rejects_bad_specs(client):
    """Unknown kinds, bad sizes and unknown mechanics keys are config errors that say so."""
    with pytest.raises(ConfigError, match="no device kind named 'lamp'"):
        build_device(client, types.SimpleNamespace(name="x", kind="lamp", size=(1, 1),
                                                   mechanics=None, appearance=None), np.eye(4))
    with pytest.raises(ConfigError, match="size"):
        build_device(client, types.SimpleNamespace(name="x", kind="toggle", size=(0.07, 0),
                                                   mechanics=None, appearance=None), np.eye(4))
    with pytest.raises(ConfigError, match="mechanics: unknown key 'lever_lenght' — did you mean "
                                          "'lever_length'.*valid"):
        build_device(client, _spec("toggle", mechanics={"lever_lenght": 0.02}), np.eye(4))


def test_mechanics_and_appearance_come_from_mappings(client):
    """Mappings of the kind's declared fields configure a device; a bad value names the field."""
    assert {"throw", "initially_on"} <= set(device_kind("toggle").mechanics.names)
    with pytest.raises(ConfigError, match="devices/test-toggle/mechanics: 'throw' must be "
                                          "between 0.05 and 1.2, got 5.0"):
        build_device(client, _spec("toggle", mechanics={"throw": 5.0}), np.eye(4))
    device = build_device(client, _spec("toggle", mechanics={"throw": 0.4, "initially_on": True},
                                        appearance={"plate_texture": "ornate"}), np.eye(4))
    assert device.mechanics.throw == 0.4
    assert device.state()["on"] is True


def test_same_inputs_give_identical_trajectories():
    """Two fresh clients driven the same way end bit-identical."""
    angles = []
    for _ in range(2):
        c = new_client(0)
        device = build_device(c, _spec("toggle"), np.eye(4))
        p.resetJointState(device.body, 0, 0.01, 0.0, physicsClientId=c)
        _settle(c, device, 0.3)
        angles.append(p.getJointState(device.body, 0, physicsClientId=c)[:2])
        p.disconnect(c)
    assert angles[0] == angles[1]
