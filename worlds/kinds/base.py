"""The device-kind contract: everything homeskills needs to know about one kind of device.

A kind (toggle switch, rocker, drawer, a third party's push button) declares:

- ``name`` — what a home file writes as ``kind:``; ``summary`` — one line for listings;
- ``default_skills`` — the complementary pair (B, B*) a tour stop uses when it names none;
- ``mechanics`` and ``appearance`` — :class:`~homeskills.schema.Schema` s of the fields a home
  file may set under ``mechanics:`` / ``appearance:`` (every field has a default);
- ``placement`` — extra keys of the device's own entry (a drawer's ``housing``), and
  ``controls_light`` — whether the device switches a room's ceiling light (its entry then
  needs ``light: ROOM``);
- ``state`` — the schema of its ground-truth state (a home file's ``state:``, what a persisted
  home remembers, what ``set_state`` takes), and ``states`` — named states in the pair's order:
  the first is where skill B starts, the second where its complement B* starts (``goal_reached``
  says when each skill's job is done);
- ``body`` — ``"module:Class"`` of the simulated device (a :class:`worlds.devices.Device`),
  imported only when a world is built, so that reading a home file needs no simulator;
- hooks with defaults: :meth:`check` (checks across fields, with located errors),
  :meth:`build`, :meth:`fixtures` (static geometry built with the scene, like a dresser),
  :meth:`footprint` (floor area for the occupancy map), ``color`` (the top view),
  ``typical_size`` (what the contract check builds).

Kinds are registered in the entry-point group ``homeskills.devices`` — homeskills' own three
exactly like a third party's — and checked by :func:`worlds.kinds.testing.check_device_kind`.
"""
from __future__ import annotations

import importlib
import math
from typing import Any, ClassVar, Mapping, Sequence

from homeskills.schema import Schema, Values

__all__ = ["DeviceKind"]


class DeviceKind:
    """One kind of device. Subclass it, set the class attributes, override what differs."""

    name: ClassVar[str] = ""
    summary: ClassVar[str] = ""
    default_skills: ClassVar[tuple[str, str]] = ("", "")
    mechanics: ClassVar[Schema] = Schema()
    appearance: ClassVar[Schema] = Schema()
    placement: ClassVar[Schema] = Schema()
    controls_light: ClassVar[bool] = False
    state: ClassVar[Schema] = Schema()
    states: ClassVar[Mapping[str, Mapping[str, Any]]] = {}
    body: ClassVar[str] = ""
    typical_size: ClassVar[tuple[float, float]] = (0.08, 0.12)
    """(width, height) of a typical face (m): what the contract check builds."""
    color: ClassVar[str] = "tab:gray"
    float_tolerance: ClassVar[float] = 1e-3
    """Two float states closer than this are the same state (see :meth:`goal_reached`)."""

    # --- validation -------------------------------------------------------------------------
    def check(self, device: Values) -> None:
        """Checks across fields of one validated device entry (``device.position``,
        ``device.size``, ``device.mechanics``, placement keys ...); raise
        ``device.error(key, message)`` so the error points at the right line. Default: none."""

    # --- the simulated device ---------------------------------------------------------------
    def build(self, client: int, spec: Any, T_map_device: Any) -> Any:
        """Create the device's bodies in pybullet client ``client`` at ``T_map_device`` and
        return the :class:`worlds.devices.Device`. ``spec`` has ``name``, ``size`` and validated
        ``mechanics`` / ``appearance``. Default: ``body(client, name, size, mechanics,
        appearance, T_map_device)``."""
        module, _, attr = self.body.partition(":")
        cls = getattr(importlib.import_module(module), attr)
        return cls(client, spec.name, tuple(spec.size), spec.mechanics, spec.appearance,
                   T_map_device)

    def fixtures(self, client: int, spec: Any) -> list[int]:
        """Static bodies around the device, built with the scene (before every device): a
        drawer's dresser. Returns their body ids. Default: none."""
        return []

    def footprint(self, spec: Any) -> Any:
        """The floor area (a :class:`worlds.navigation.Rect`) the device blocks for
        navigation, or None for a wall-mounted device (the default)."""
        return None

    # --- the state vocabulary ---------------------------------------------------------------
    def state_names(self) -> list[str]:
        """The named states, in the pair's order (``['off', 'on']``, ``['closed', 'open']``)."""
        return list(self.states)

    def start_state(self, first: bool) -> dict[str, Any]:
        """Where the pair's first skill (``first``) or its complement starts: a state
        ``set_state`` takes."""
        names = self.state_names()
        return dict(self.states[names[0] if first else names[1]])

    def goal_reached(self, first: bool, truth: Mapping[str, Any]) -> bool:
        """Whether the true state ``truth`` is the one the pair's first skill (``first``) or its
        complement should leave behind: the state the other skill starts from. Default: every
        key of that state matches (floats within :attr:`float_tolerance`)."""
        goal = self.start_state(not first)
        return all(_same(truth.get(key), value, self.float_tolerance)
                   for key, value in goal.items())

    def persisted(self, truth: Mapping[str, Any]) -> dict[str, Any]:
        """The part of a ground-truth reading that ``set_state`` takes back (the ``state``
        schema's fields): what a persisted home remembers."""
        return {f.name: _plain(truth[f.name]) for f in self.state if f.name in truth}

    def __repr__(self) -> str:
        return f"<device kind {self.name!r}>"


def _same(a: Any, b: Any, tolerance: float) -> bool:
    if isinstance(b, bool) or not isinstance(b, (int, float)):
        return a == b
    return isinstance(a, (int, float)) and math.isclose(float(a), float(b), abs_tol=tolerance)


def _plain(value: Any) -> Any:
    """numpy scalars → Python, so a state can be written as JSON."""
    if hasattr(value, "item") and not isinstance(value, (list, tuple, Sequence)):
        return value.item()
    return value
