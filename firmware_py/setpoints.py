"""Setpoint shaping (limits, slew; bumpless mode switches) and the output sanitiser.

``SetpointShaper``: every mode writes a *target* (stick, follower, or 0 in HOLD); the inner
loops follow the shaped setpoint, which starts from where it was and moves towards the target
at most at the slew rate. A mode switch therefore never steps the rudder setpoint by more than
``rudder_slew * tick`` per tick, and the PI loops (running in every mode) never see a jump.

``OutputSanitiser``: the last step before ``Hal.write_actuators``: non-finite -> 0 V (counted,
reported), clamp to the drivers' limits, rate-limit, de-energised channels -> 0 V at once.
"""

from __future__ import annotations

from firmware_py.config import OutputParams, SetpointParams
from hal.types import ActuatorCmd

__all__ = ["OutputSanitiser", "SetpointShaper"]

_INF = float("inf")


class SetpointShaper:
    """Rudder (one setpoint for both rudders) and propeller setpoints."""

    __slots__ = ("clamped", "nonfinite", "prop_max", "prop_sp", "prop_step", "rudder_lim",
                 "rudder_sp", "rudder_step")

    def __init__(self, p: SetpointParams, tick_s: float) -> None:
        self.rudder_lim, self.prop_max = p.rudder_limit_rad, p.prop_max_rpm
        self.rudder_step = p.rudder_slew_radps * tick_s
        self.prop_step = p.prop_slew_rpmps * tick_s
        self.rudder_sp = 0.0
        self.prop_sp = 0.0
        self.clamped = 0
        self.nonfinite = 0

    def start_at(self, rudder_rad: float, prop_rpm: float) -> None:
        """Begin from the measured state (at start-up), so nothing jumps."""
        if rudder_rad == rudder_rad and abs(rudder_rad) <= self.rudder_lim:
            self.rudder_sp = rudder_rad
        if prop_rpm == prop_rpm and 0.0 <= prop_rpm <= self.prop_max:
            self.prop_sp = prop_rpm

    def shape(self, rudder_target: float, prop_target: float, steps: int = 1) -> None:
        if rudder_target != rudder_target or rudder_target in (_INF, -_INF):
            rudder_target = self.rudder_sp
            self.nonfinite += 1
        if prop_target != prop_target or prop_target in (_INF, -_INF):
            prop_target = self.prop_sp
            self.nonfinite += 1
        lim = self.rudder_lim
        if rudder_target > lim or rudder_target < -lim:
            rudder_target = lim if rudder_target > 0.0 else -lim
            self.clamped += 1
        if prop_target > self.prop_max or prop_target < 0.0:
            prop_target = self.prop_max if prop_target > 0.0 else 0.0
            self.clamped += 1
        step = self.rudder_step * steps
        d = rudder_target - self.rudder_sp
        self.rudder_sp += step if d > step else (-step if d < -step else d)
        step = self.prop_step * steps
        d = prop_target - self.prop_sp
        self.prop_sp += step if d > step else (-step if d < -step else d)


class OutputSanitiser:
    """Finite, within limits, within rate; ``disabled`` channels forced to 0 V."""

    __slots__ = ("_last", "clamped", "nonfinite", "prop_max", "prop_min", "rudder_max",
                 "step_v")

    def __init__(self, p: OutputParams, tick_s: float) -> None:
        self.rudder_max, self.prop_min, self.prop_max = p.rudder_v_max, p.prop_v_min, \
            p.prop_v_max
        self.step_v = p.slew_vps * tick_s
        self._last = [0.0, 0.0, 0.0, 0.0]
        self.clamped = 0
        self.nonfinite = 0

    def _one(self, k: int, v: float, lo: float, hi: float, off: bool, steps: int) -> float:
        if off:
            self._last[k] = 0.0
            return 0.0
        if v != v or v in (_INF, -_INF):
            self.nonfinite += 1
            v = 0.0
        if v > hi or v < lo:
            v = hi if v > hi else lo
            self.clamped += 1
        last = self._last[k]
        step = self.step_v * steps
        if v > last + step:
            v = last + step
        elif v < last - step:
            v = last - step
        self._last[k] = v
        return v

    def apply(self, cmd: ActuatorCmd, disabled: int, steps: int = 1) -> bool:
        """Sanitise ``cmd`` in place; ``disabled`` bits 1, 2, 4, 8 = rudder p/s, prop p/s.

        Returns True when a non-finite value had to be replaced this call.
        """
        before = self.nonfinite
        rm = self.rudder_max
        cmd.rudder_port_v = self._one(0, cmd.rudder_port_v, -rm, rm, bool(disabled & 1), steps)
        cmd.rudder_stbd_v = self._one(1, cmd.rudder_stbd_v, -rm, rm, bool(disabled & 2), steps)
        lo, hi = self.prop_min, self.prop_max
        cmd.prop_port_v = self._one(2, cmd.prop_port_v, lo, hi, bool(disabled & 4), steps)
        cmd.prop_stbd_v = self._one(3, cmd.prop_stbd_v, lo, hi, bool(disabled & 8), steps)
        return self.nonfinite != before
