"""The executive's tick rate in robot time (py_trees' ``tick_tock(period_ms=...)``, in robot time).

One tree tick advances every running motion by one control tick, and a control tick lasts
``TickRate.period`` seconds of robot time. A simulated robot advances its own clock by that much
in each motion tick, so nothing waits; a real robot's clock runs by itself, so :class:`Pacer`
sleeps the rest of each period (``realtime=True``). A tick that took longer than its period is
an *overrun*: the schedule restarts from then instead of bursting ticks to catch up.
:class:`RobotTimeout` is the ``timeout`` decorator of task trees, counting robot time too.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any, Callable

import py_trees
from py_trees.common import Status

from homeskills.errors import ConfigError

__all__ = ["TickRate", "Pacer", "RobotTimeout", "robot_clock"]


@dataclass(frozen=True)
class TickRate:
    """``period``: seconds of robot time per tick; ``realtime``: the robot's clock runs on its
    own, so the executive sleeps to keep the period."""

    period: float
    realtime: bool = False

    def __post_init__(self) -> None:
        if not (isinstance(self.period, (int, float)) and 0 < self.period <= 10):
            raise ConfigError(f"the tick period must be a number of seconds in (0, 10], "
                              f"got {self.period!r}")

    @property
    def hz(self) -> float:
        return 1.0 / self.period


def robot_clock(robot) -> Callable[[], float]:
    """The robot's clock (``robot.time``), or the monotonic wall clock when there is none."""
    clock = getattr(robot, "time", None)
    return clock if callable(clock) else time.monotonic


class Pacer:
    """Keeps a :class:`TickRate` against a clock: call :meth:`start` once, :meth:`wait` after
    every tick."""

    def __init__(self, rate: TickRate | None, clock: Callable[[], float],
                 sleep: Callable[[float], None] = time.sleep):
        self.rate, self.clock, self.sleep = rate, clock, sleep
        self.overruns = 0
        self._due: float | None = None

    @property
    def paces(self) -> bool:
        return self.rate is not None and self.rate.realtime

    def start(self) -> None:
        if self.paces:
            self._due = self.clock() + self.rate.period

    def wait(self) -> None:
        """Sleep until the next tick is due (a real robot); no-op for a simulated one."""
        if not self.paces:
            return
        now = self.clock()
        if self._due is None:
            self._due = now
        lag = self._due - now
        if lag > 0:
            self.sleep(lag)
            self._due += self.rate.period
        else:
            self.overruns += 1
            self._due = now + self.rate.period


class RobotTimeout(py_trees.decorators.Timeout):
    """FAILURE when the child has been RUNNING longer than ``duration`` seconds of *robot* time
    (the clock of the robot handed to ``setup``; the wall clock without one). The child is
    stopped, which stops its motion. In the simulator this is simulated time, so a timeout
    means the same whether the simulation runs faster or slower than real time."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, duration: float):
        super().__init__(name=name, child=child, duration=duration)
        self.clock: Callable[[], float] = time.monotonic

    def setup(self, **kwargs: Any) -> None:
        self.clock = robot_clock(kwargs.get("robot"))

    def initialise(self) -> None:
        self.finish_time = self.clock() + self.duration
        self.feedback_message = ""

    def update(self) -> Status:
        now = self.clock()
        child = self.decorated.status
        if child == Status.RUNNING and now > self.finish_time:
            self.decorated.stop(Status.INVALID)
            self.feedback_message = f"timed out after {self.duration:g} s of robot time"
            return Status.FAILURE
        if child == Status.RUNNING:
            self.feedback_message = f"{self.finish_time - now:.1f} s of robot time left"
        else:
            self.feedback_message = "child finished before the timeout"
        return child
