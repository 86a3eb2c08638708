"""The abstract HAL: what the onboard loop sees of the boat (DESIGN.md #1).

``read_sensors() -> SensorFrame``, ``write_actuators(ActuatorCmd)``, ``clock``, ``close()``.
Every backend (``sim`` now; ``hw``, ``replay`` later) implements exactly this and passes the
contract suite in ``tests/test_contract_hal.py``.

Contract (tested):
* ``read_sensors()`` returns the backend's own preallocated frame, refreshed in place, with
  ``t_s == clock.now()`` at the read; it never raises for bad device data (it reports it
  through validity flags and the values, which may be non-finite);
* ``write_actuators(cmd)`` copies the values out before returning (the caller reuses
  ``cmd``); values beyond ``limits`` are clamped by the backend, non-finite values become 0 V;
* if no command arrives for ``command_timeout_s`` the drivers drop to 0 V on their own;
* after ``close()`` both calls raise ``HalClosedError``; ``close()`` may be called twice.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

from hal.clock import Clock
from hal.types import ActuatorCmd, ActuatorLimits, SensorFrame

__all__ = ["Hal", "HalClosedError", "HalError"]


class HalError(RuntimeError):
    """A backend cannot be opened or used; the message says which and why."""


class HalClosedError(HalError):
    """The backend was closed."""


class Hal(ABC):
    """Base class of all backends."""

    name: str = "abstract"
    limits: ActuatorLimits
    command_timeout_s: float

    @property
    @abstractmethod
    def clock(self) -> Clock: ...

    @abstractmethod
    def read_sensors(self) -> SensorFrame: ...

    @abstractmethod
    def write_actuators(self, cmd: ActuatorCmd) -> None: ...

    @abstractmethod
    def close(self) -> None: ...

    def __enter__(self) -> Hal:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
