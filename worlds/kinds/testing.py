"""The device-kind contract, checked: run :func:`check_device_kind` on every kind you write.

It builds the kind in a fresh pybullet client with its default mechanics and appearance and
checks what homeskills relies on: the declaration is valid (the registry's checks), the device
reports every field of its ``state`` schema, each named state holds when set and left alone for
half a second, the state vocabulary is consistent (each skill's goal is the other's start, and
not its own), a kind that switches a light has its room dark in its first state and lit in its
second, and the same inputs give the same trajectory. The main test suite runs it over every
registered kind; a third-party package runs it in its own tests::

    from worlds.kinds.testing import check_device_kind
    check_device_kind(PushButton)
"""
from __future__ import annotations

import types
from typing import Any, Callable

import numpy as np

from worlds.kinds.base import DeviceKind, _same
from worlds.kinds.registry import kind_problems

__all__ = ["check_device_kind", "DeviceKindContractError", "device_kind_checks"]

SETTLE_S = 0.5


class DeviceKindContractError(AssertionError):
    """A device kind breaks the contract; the message lists every failed check."""


def _build(kind: DeviceKind, client: int, size: tuple[float, float] | None = None) -> Any:
    from worlds.devices import build_device
    spec = types.SimpleNamespace(name=f"check-{kind.name}", kind=kind.name,
                                 size=size or kind.typical_size, mechanics=None, appearance=None)
    return build_device(client, spec, np.eye(4), kind=kind)


def _settle(client: int, device: Any, seconds: float = SETTLE_S) -> None:
    import pybullet as p
    for _ in range(int(seconds * 240)):
        device.before_step()
        p.stepSimulation(physicsClientId=client)


def device_kind_checks(kind_cls: type[DeviceKind]) -> list[tuple[str, Callable[[], None]]]:
    """``(name, check)`` for every contract check on ``kind_cls``, in order."""
    import pybullet as p
    from worlds.engine import new_client

    def check_declaration() -> None:
        problems = kind_problems(kind_cls)
        assert not problems, "; ".join(f"expected {e}; found {f}" for e, f in problems)

    def in_client(body: Callable[[Any, int, DeviceKind], None]) -> None:
        client = new_client(0)
        try:
            kind = kind_cls()
            body(_build(kind, client), client, kind)
        finally:
            p.disconnect(client)

    def check_state_fields() -> None:
        def body(device, client, kind):
            truth = device.state()
            missing = [f.name for f in kind.state if f.name not in truth]
            assert not missing, f"state() lacks {', '.join(missing)} (got {truth})"
            kind.state.validate(kind.persisted(truth))
        in_client(body)

    def check_named_states_hold() -> None:
        def body(device, client, kind):
            for label, state in kind.states.items():
                device.set_state(**state)
                _settle(client, device)
                now = kind.persisted(device.state())
                for key, want in state.items():
                    assert _same(now.get(key), want, kind.float_tolerance), \
                        f"state '{label}' {dict(state)} did not hold: {key} is {now.get(key)!r}"
        in_client(body)

    def check_vocabulary() -> None:
        kind = kind_cls()
        for first in (True, False):
            which = "the first skill" if first else "the complement"
            assert kind.goal_reached(first, kind.start_state(not first)), \
                f"{which}'s goal is not reached in the state the other skill starts from"
            assert not kind.goal_reached(first, kind.start_state(first)), \
                f"{which}'s goal is already reached in its own start state"

    def check_light() -> None:
        def body(device, client, kind):
            if not kind.controls_light:
                assert device.light_on() is None, "light_on() must be None for a kind that " \
                                                  "switches no light (controls_light = False)"
                return
            for first, lit in ((True, False), (False, True)):
                device.set_state(**kind.start_state(first))
                _settle(client, device, 0.1)
                assert device.light_on() is lit, \
                    f"light_on() is {device.light_on()!r} in state {kind.start_state(first)}"
        in_client(body)

    def check_deterministic() -> None:
        finals = []
        for _ in range(2):
            client = new_client(0)
            try:
                kind = kind_cls()
                device = _build(kind, client)
                device.set_state(**kind.start_state(False))
                _settle(client, device, 0.2)
                finals.append(repr(device.state()))
            finally:
                p.disconnect(client)
        assert finals[0] == finals[1], f"two fresh clients ended apart: {finals}"

    return [("check_declaration", check_declaration), ("check_state_fields", check_state_fields),
            ("check_named_states_hold", check_named_states_hold),
            ("check_vocabulary", check_vocabulary), ("check_light", check_light),
            ("check_deterministic", check_deterministic)]


def check_device_kind(kind_cls: type[DeviceKind]) -> None:
    """Run every contract check; raise :class:`DeviceKindContractError` listing the failures."""
    failures = []
    for name, check in device_kind_checks(kind_cls):
        try:
            check()
        except AssertionError as exc:
            failures.append(f"{name}: {exc}")
        except Exception as exc:          # a crash is a breach too; say which check
            failures.append(f"{name}: raised {type(exc).__name__}: {exc}")
        if failures and name == "check_declaration":
            break
    if failures:
        raise DeviceKindContractError(
            f"device kind {kind_cls.__module__}.{kind_cls.__qualname__} breaks the contract:\n  "
            + "\n  ".join(failures))
