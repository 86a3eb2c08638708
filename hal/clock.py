"""Clocks: the HAL owns time (DESIGN.md #3).

``Clock.now()`` is seconds on a monotonic time base chosen by the backend; ``sleep_until(t)``
returns when ``now() >= t`` and gives the wake-up time. On the boat that is the wall clock
with a sleep-then-spin wake-up; in lock-step simulation it is simulated time, and sleeping
simply advances it.
"""

from __future__ import annotations

import time
from typing import Protocol, runtime_checkable

__all__ = ["Clock", "MonotonicClock"]


@runtime_checkable
class Clock(Protocol):
    """The one time source of a HAL."""

    realtime: bool  # True: follows the wall clock; False: simulated lock-step time

    def now(self) -> float: ...

    def sleep_until(self, t_s: float) -> float: ...


class MonotonicClock:
    """CLOCK_MONOTONIC with a sleep-then-spin wake-up.

    ``time.sleep`` (clock_nanosleep) wakes late by the kernel's timer slack and scheduling
    latency: tens of microseconds on PREEMPT_RT with SCHED_FIFO, 50-1000 us on a desktop
    kernel. So it sleeps until ``spin_s`` before the deadline and busy-waits the rest. The
    spin costs CPU on the loop's core (``spin_s`` per tick) and buys a wake-up within about a
    microsecond of the deadline when the sleep itself was on time.
    """

    realtime = True

    def __init__(self, spin_s: float = 2e-4) -> None:
        if not 0.0 <= spin_s <= 0.01:
            raise ValueError(f"MonotonicClock: spin_s must be in [0, 0.01] s, got {spin_s!r}")
        self.spin_s = float(spin_s)
        self._t0 = time.perf_counter()

    def restart(self) -> None:
        """Move the time origin to now (a SIL harness starting its world at t = 0)."""
        self._t0 = time.perf_counter()

    def now(self) -> float:
        return time.perf_counter() - self._t0

    def sleep_until(self, t_s: float) -> float:
        perf, t0 = time.perf_counter, self._t0
        remaining = t_s - (perf() - t0)
        if remaining > self.spin_s:
            time.sleep(remaining - self.spin_s)
        now = perf() - t0
        while now < t_s:
            now = perf() - t0
        return now
