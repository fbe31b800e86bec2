"""The push-button switch in the simulated hall: a button latches only when pressed near its
centre, pressing the button that is already in changes nothing, and the skills' own verdict
agrees with the simulator's ground truth."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import HOME

pytest.importorskip("pybullet")


def drive(gen, limit=5000):
    for _ in range(limit):
        try:
            next(gen)
        except StopIteration as done:
            return done.value
    raise AssertionError(f"still running after {limit} ticks")


@pytest.fixture
def hall(kinds):
    from worlds import SimWorld, load_home
    home = load_home(HOME)
    world = SimWorld(home, seed=0, image_size=(160, 120))
    stop = home.tour[0]
    spec = home.devices[stop.device]
    world.place_robot(stop.parking_pose)
    to_base = np.linalg.inv(world.true_pose().matrix())
    drive(world.robot.look_at((to_base @ np.append(spec.position, 1.0))[:3]))

    def at(y: float, z: float) -> np.ndarray:      # a point on the face → robot base frame
        return (to_base @ np.append(spec.to_map([0.0, y, z]), 1.0))[:3]
    yield world, spec, at
    world.close()


ON_Z = 0.028          # the ON button's centre above the plate's centre (spacing / 2)


def test_centre_press_switches_on_then_off(hall):
    """At the ON button's centre, on lights the hall; off at its next_point (the OFF button)
    darkens it again."""
    from homeskills_pushbutton.skills import PressOff, PressOn
    world, spec, at = hall
    world.set_device_state(spec.name, on=False)
    on = drive(PressOn().execute(world.robot, at(0.0, ON_Z), safe_zone=spec.safe_zone))
    assert on.success, on.reason
    assert world.ground_truth(spec.name)["on"] is True
    off = drive(PressOff().execute(world.robot, on.next_point, safe_zone=spec.safe_zone))
    assert off.success, off.reason
    assert world.ground_truth(spec.name)["light_on"] is False


@pytest.mark.parametrize("y, z", [(0.018, ON_Z), (0.0, ON_Z + 0.02), (-0.015, ON_Z - 0.015),
                                  (0.0, 0.0)])
def test_off_centre_press_is_stopped_by_the_bezel(hall, y, z):
    """Pressed 1.5–2 cm off the ON button's centre, or between the buttons, the fingertip lands
    on a bezel: nothing latches, and the skill says so from the camera alone."""
    from homeskills_pushbutton.skills import PressOn
    world, spec, at = hall
    world.set_device_state(spec.name, on=False)
    outcome = drive(PressOn().execute(world.robot, at(y, z), safe_zone=spec.safe_zone))
    assert not outcome.refused, outcome.reason
    assert not outcome.success and world.ground_truth(spec.name)["on"] is False


def test_pressing_the_button_that_is_in_changes_nothing(hall):
    """On while the light is on presses the latched ON button: the light stays on and the
    skill fails (no brightness change) — running a skill in its own end state is harmless."""
    from homeskills_pushbutton.skills import PressOn
    world, spec, at = hall
    world.set_device_state(spec.name, on=True)
    outcome = drive(PressOn().execute(world.robot, at(0.0, ON_Z), safe_zone=spec.safe_zone))
    assert not outcome.success and world.ground_truth(spec.name)["on"] is True
