"""Discrete PI for the 1 kHz inner loops (rudder angle and propeller speed, seed Sec. 2.4).

``u = Kp e + I``, ``I += Ki e dt`` (forward Euler), output clamped to ``[out_min, out_max]``.
Anti-windup by conditional integration: the integrator does not move further into a
saturated side, and it is itself clamped to ``+/- integral_limit`` so a rudder held against
its stop cannot build up a stall current. Bumpless transfer comes from running the PI in every
mode on one shaped setpoint (firmware_py.setpoints); ``reset()`` zeroes the state when a
channel is disabled. Allocation-free: state is two floats.
"""

from __future__ import annotations

import math

__all__ = ["PiLoop"]


class PiLoop:
    """One PI channel; gains in output units per error unit (per second for ``ki``)."""

    __slots__ = ("dt_s", "integral", "integral_limit", "ki", "kp", "out_max", "out_min",
                 "saturated")

    def __init__(self, kp: float, ki: float, dt_s: float, out_min: float, out_max: float,
                 integral_limit: float) -> None:
        values = (kp, ki, dt_s, out_min, out_max, integral_limit)
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"PiLoop: gains and limits must be finite, got {values}")
        if kp < 0.0 or ki < 0.0 or dt_s <= 0.0 or out_min >= out_max or integral_limit < 0.0:
            raise ValueError(f"PiLoop: need kp, ki >= 0, dt > 0, out_min < out_max, "
                             f"integral_limit >= 0; got kp={kp}, ki={ki}, dt={dt_s}, "
                             f"out=[{out_min}, {out_max}], integral_limit={integral_limit}")
        self.kp, self.ki, self.dt_s = kp, ki, dt_s
        self.out_min, self.out_max, self.integral_limit = out_min, out_max, integral_limit
        self.integral = 0.0
        self.saturated = False

    def reset(self) -> None:
        self.integral = 0.0
        self.saturated = False

    def step(self, setpoint: float, measured: float, dt_s: float = 0.0) -> float:
        """One update; ``dt_s`` (> 0) overrides the nominal step after a missed tick."""
        e = setpoint - measured
        integral = self.integral
        u = self.kp * e + integral
        hi, lo = self.out_max, self.out_min
        if u > hi:
            out, self.saturated = hi, True
            if e < 0.0:  # only integrate back out of saturation
                integral += self.ki * e * (dt_s or self.dt_s)
        elif u < lo:
            out, self.saturated = lo, True
            if e > 0.0:
                integral += self.ki * e * (dt_s or self.dt_s)
        else:
            out, self.saturated = u, False
            integral += self.ki * e * (dt_s or self.dt_s)
        lim = self.integral_limit
        self.integral = lim if integral > lim else (-lim if integral < -lim else integral)
        return out
