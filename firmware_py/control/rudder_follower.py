"""What every rudder-only path follower shares: the limiter, the integral term, the status.

A subclass supplies ``_law(inp, u) -> delta`` (unlimited, rad) and optionally ``_gain_set``.
The step is: law -> optional integral term -c_I e_I (Remark 3.6) -> the shared limiter.
Anti-windup: the integral stops while the limiter saturates in the direction the integral
pushes (conditional integration), and |e_I| never exceeds its clamp.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from firmware_py.control.base import FollowerInput, FollowerOutput
from firmware_py.control.limiter import RudderLimiter, RudderLimitParams
from hal.params import param

__all__ = ["FollowerStatus", "IntegralParams", "RudderFollower"]


@dataclass(frozen=True, slots=True)
class IntegralParams:
    """Optional integral of the cross-track error (Remark 3.6), off by default."""

    enabled: bool = param(False, "-", None, "add -c_I e_I to the rudder law (Remark 3.6)")
    gain_radpms: float = param(0.0, "rad/(m s)", (0.0, 10.0), "c_I (the seed's c4_bar)")
    limit_ms: float = param(1e4, "m s", (0.0, 1e9), "anti-windup clamp |e_I| <= limit")


@dataclass(frozen=True, slots=True)
class FollowerStatus:
    """A small record for logging, one per step."""

    t_s: float
    gain_set: str
    delta_law_rad: float     # the law's raw output, before the integral and the limiter
    delta_c_rad: float       # the command sent
    saturated: bool
    rate_limited: bool
    sanitised: bool          # the law gave a non-finite value; the last command was held
    e_int_ms: float
    speed_condition_ok: bool  # FDBS: c2 > c1 u at the measured speed (True for others)
    steps: int


class RudderFollower:
    """Base class: subclasses set ``name``, ``period_s`` and implement ``_law``."""

    name: str
    period_s: float

    def __init__(self, name: str, period_s: float, rudder: RudderLimitParams,
                 integral: IntegralParams, design_u_mps: float) -> None:
        if not (math.isfinite(period_s) and period_s > 0.0):
            raise ValueError(f"{name}: period_s must be positive, got {period_s!r}")
        self.name, self.period_s = name, float(period_s)
        self.limiter = RudderLimiter(rudder, period_s)
        self.integral = integral
        self.design_u_mps = design_u_mps
        self.reset()

    def reset(self) -> None:
        self.limiter.reset()
        self._e_int = 0.0
        self._last_push = 0.0   # sign of (raw - sent) at the last step, for anti-windup
        self._steps = 0
        self._status = FollowerStatus(math.nan, self._gain_set(0.0), 0.0, 0.0, False, False,
                                      False, 0.0, True, 0)

    def _gain_set(self, e_m: float) -> str:
        return "default"

    def _speed_ok(self, u_mps: float) -> bool:
        return True

    def _law(self, inp: FollowerInput, u_mps: float) -> float:
        raise NotImplementedError

    def _speed(self, inp: FollowerInput) -> float:
        """The measured surge speed; the design speed where it is missing or not positive."""
        u = inp.u_mps
        return u if math.isfinite(u) and u > 0.0 else self.design_u_mps

    def step(self, inp: FollowerInput) -> FollowerOutput:
        u = self._speed(inp)
        raw = self._law(inp, u)
        total = raw
        integ = self.integral
        if integ.enabled and math.isfinite(inp.e_m):
            push = -math.copysign(1.0, inp.e_m)  # d(delta)/d(e_I) sign times e
            if not (self._last_push != 0.0 and push == self._last_push):
                lim = integ.limit_ms
                self._e_int = min(max(self._e_int + inp.e_m * self.period_s, -lim), lim)
            total = raw - integ.gain_radpms * self._e_int
        out = self.limiter.limit(total, inp.delta_rad)
        excess = total - out.delta_c_rad if out.saturated else 0.0
        self._last_push = 0.0 if excess == 0.0 else math.copysign(1.0, excess)
        self._steps += 1
        self._status = FollowerStatus(inp.t_s, self._gain_set(inp.e_m), raw, out.delta_c_rad,
                                      out.saturated, out.rate_limited, out.sanitised,
                                      self._e_int, self._speed_ok(u), self._steps)
        return FollowerOutput(out.delta_c_rad)

    def status(self) -> FollowerStatus:
        return self._status
