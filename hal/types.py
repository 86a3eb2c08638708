"""Typed records crossing the HAL boundary (SI units, timestamps, validity flags).

Two kinds of records live here:

* the 1 kHz records ``SensorFrame`` and ``ActuatorCmd``: slotted and *preallocated*. A backend
  owns one ``SensorFrame`` and refills it on every ``read_sensors()``; the loop owns one
  ``ActuatorCmd`` and refills it every tick. At 1 kHz a fresh object per tick would be 1000
  GC-tracked allocations a second, so these two are mutable buffers by design (DESIGN.md #5):
  a frame is valid until the next ``read_sensors()``; keep one with ``copy()``.
* everything else (events, truth samples, limits) is frozen.

Conventions: tank frame NED (x north = along the tank, y east, psi clockwise from north),
positive rudder turns the boat to starboard, propeller speeds in rpm (the project's unit for
shaft speed), motor commands in volts at the motor terminals.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from enum import IntEnum

__all__ = ["ActuatorCmd", "ActuatorLimits", "Mode", "SensorFrame"]


class Mode(IntEnum):
    """Onboard modes; the operator's three-position mode switch uses the same codes."""

    MANUAL = 0  # operator drives rudders and throttle
    AUTO = 1    # path following at the set propeller speed
    HOLD = 2    # rudders centred, propellers stopped


@dataclass(slots=True)
class SensorFrame:
    """Everything the onboard computer reads in one tick.

    Ages are seconds since the measurement was taken, as best the backend knows (camera:
    time since reception plus the system's nominal latency). ``*_seq`` counts new samples of
    the asynchronous sources, so the loop can tell a new fix from a repeated one. ``*_valid``
    is the device's own status (a driver that answered, a decoded frame); plausibility checks
    are the loop's job.
    """

    t_s: float = 0.0                    # HAL clock at the read
    # infra-red camera system (via RF modem): tank-frame pose of the boat
    fix_x_m: float = math.nan
    fix_y_m: float = math.nan
    fix_psi_rad: float = math.nan       # wrapped to (-pi, pi]
    fix_age_s: float = math.inf
    fix_valid: bool = False
    fix_seq: int = 0
    # towing carriage speed (second RF modem)
    carriage_u_mps: float = math.nan
    carriage_age_s: float = math.inf
    carriage_valid: bool = False
    carriage_seq: int = 0
    # rudder angle encoders [rad]
    rudder_port_rad: float = math.nan
    rudder_stbd_rad: float = math.nan
    rudder_port_valid: bool = False
    rudder_stbd_valid: bool = False
    # propeller tachometers [rpm]
    prop_port_rpm: float = math.nan
    prop_stbd_rpm: float = math.nan
    prop_port_valid: bool = False
    prop_stbd_valid: bool = False
    # operator input (mode switch, sticks normalised: rudder -1..1 = port..starboard,
    # throttle 0..1)
    op_switch: int = int(Mode.MANUAL)
    op_rudder: float = 0.0
    op_throttle: float = 0.0
    op_age_s: float = math.inf
    op_valid: bool = False
    # link status as the radios report it
    rf_link_ok: bool = False            # carriage/camera RF modems
    op_link_ok: bool = False            # operator/host link

    def copy(self) -> SensorFrame:
        """An independent snapshot (allocates: not for the 1 kHz path)."""
        out = SensorFrame()
        out.copy_from(self)
        return out

    def copy_from(self, other: SensorFrame) -> None:
        """Overwrite every field from ``other`` in place."""
        for f in fields(self):
            setattr(self, f.name, getattr(other, f.name))


@dataclass(slots=True)
class ActuatorCmd:
    """Terminal voltages for the two rudder servo motors and the two propeller motors."""

    t_s: float = 0.0
    rudder_port_v: float = 0.0
    rudder_stbd_v: float = 0.0
    prop_port_v: float = 0.0
    prop_stbd_v: float = 0.0

    def copy(self) -> ActuatorCmd:
        return ActuatorCmd(self.t_s, self.rudder_port_v, self.rudder_stbd_v, self.prop_port_v,
                           self.prop_stbd_v)

    def values(self) -> tuple[float, float, float, float]:
        return (self.rudder_port_v, self.rudder_stbd_v, self.prop_port_v, self.prop_stbd_v)


@dataclass(frozen=True, slots=True)
class ActuatorLimits:
    """What the motor drivers accept [V]; a backend clamps to these, never beyond."""

    rudder_v_max: float
    prop_v_min: float
    prop_v_max: float
