"""The one rudder limiter every path follower shares: saturation, then rate (DESIGN.md #6).

Chapter 3 calm water: |delta| <= 20 deg, |delta_dot| <= 5 deg/s; Sec. 3.6 waves: 35 deg; the
model boat's mechanical stops: 30 deg. The rate limit is applied to the *command* sequence: a
new command may differ from the previous one by at most ``rate * period``. After ``reset()``
the first command is rate-limited against the measured rudder angle (bumpless engagement).
Non-finite law outputs are replaced by the previous command (or the measured angle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hal.params import param

__all__ = ["LimitedCommand", "RudderLimitParams", "RudderLimiter"]


@dataclass(frozen=True, slots=True)
class RudderLimitParams:
    """Rudder command limits."""

    delta_max_rad: float = param(math.radians(20.0), "rad", (math.radians(1.0), math.radians(45.0)),
                                 "rudder saturation |delta_c| <= delta_max", edge="deg")
    delta_rate_max_radps: float = param(math.radians(5.0), "rad/s",
                                        (math.radians(0.1), math.radians(500.0)),
                                        "rudder command rate limit |d delta_c / dt|", edge="deg")


@dataclass(frozen=True, slots=True)
class LimitedCommand:
    """What the limiter did to one raw command."""

    delta_c_rad: float
    saturated: bool      # the raw command exceeded delta_max
    rate_limited: bool   # the rate limit cut the step
    sanitised: bool      # the raw command was not finite


class RudderLimiter:
    """Saturation + rate limit with memory of the last command."""

    def __init__(self, params: RudderLimitParams, period_s: float) -> None:
        if not (math.isfinite(period_s) and period_s > 0.0):
            raise ValueError(f"rudder limiter: period must be positive, got {period_s!r}")
        self.params = params
        self.max_step_rad = params.delta_rate_max_radps * period_s
        self._last: float | None = None

    def reset(self) -> None:
        self._last = None

    def limit(self, raw_rad: float, measured_rad: float = 0.0) -> LimitedCommand:
        dmax = self.params.delta_max_rad
        ref = self._last if self._last is not None else \
            (measured_rad if math.isfinite(measured_rad) else 0.0)
        ref = min(max(ref, -dmax), dmax)
        sanitised = not math.isfinite(raw_rad)
        if sanitised:
            raw_rad = ref
        cmd = min(max(raw_rad, -dmax), dmax)
        saturated = cmd != raw_rad
        lo, hi = ref - self.max_step_rad, ref + self.max_step_rad
        limited = min(max(cmd, lo), hi)
        self._last = limited
        return LimitedCommand(limited, saturated, limited != cmd, sanitised)
