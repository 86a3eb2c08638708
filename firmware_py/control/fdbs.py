"""The FDBS path follower (3.17)-(3.21), its linearised form, and gain scheduling (Sec. 3.6).

The law uses the measured surge speed in ``c4_bar u sin(psi_tilde)`` (the design speed where
u is not measured). c2 > c1 u is checked at the design speed when the follower is built (a
clear error); during a run a speed above c2/c1 is only flagged in ``status()`` because the
loop must never stop on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from firmware_py.control.base import FollowerInput
from firmware_py.control.laws import (
    DesignModelParams,
    FdbsGainParams,
    check_speed_condition,
    fdbs_delta,
    fdbs_gains,
)
from firmware_py.control.limiter import RudderLimitParams
from firmware_py.control.rudder_follower import IntegralParams, RudderFollower
from hal.params import param

__all__ = ["FdbsFollower", "FdbsParams", "GainScheduleParams", "GainScheduledFdbs"]


@dataclass(frozen=True, slots=True)
class FdbsParams:
    """One FDBS follower: gains, design model, rudder limits, integral term, period."""

    name: str = param("fdbs", "-", None, "name shown in logs and experiment results")
    period_s: float = param(0.1, "s", (1e-4, 60.0), "control period (zero-order hold)")
    linearised: bool = param(False, "-", None, "replace sin(psi_tilde) by psi_tilde")
    gains: FdbsGainParams = field(default_factory=FdbsGainParams)
    model: DesignModelParams = field(default_factory=DesignModelParams)
    rudder: RudderLimitParams = field(default_factory=RudderLimitParams)
    integral: IntegralParams = field(default_factory=IntegralParams)

    def __post_init__(self) -> None:
        check_speed_condition(self.name, self.gains, self.model.u_mps)


class FdbsFollower(RudderFollower):
    """FDBS (3.17) behind the shared limiter."""

    def __init__(self, params: FdbsParams) -> None:
        self.params = params
        m = params.model
        self.cbar = fdbs_gains(params.gains, m.a22_1ps, m.b2_1ps2)
        super().__init__(params.name, params.period_s, params.rudder, params.integral,
                         m.u_mps)

    @property
    def p1_m2(self) -> float:
        return self.params.gains.p1_m2

    def _speed_ok(self, u_mps: float) -> bool:
        g = self.params.gains
        return g.c2_1ps > g.c1_1pm * u_mps

    def _law(self, inp: FollowerInput, u_mps: float) -> float:
        return fdbs_delta(self.cbar, inp.e_m, inp.psi_tilde_rad, inp.r_radps, u_mps,
                          self.params.linearised)


@dataclass(frozen=True, slots=True)
class GainScheduleParams:
    """Sec. 3.6: gain set 1 (``far``) while |e| > switch_e, gain set 2 (``near``) otherwise."""

    name: str = param("fdbs-scheduled", "-", None, "name shown in logs and results")
    period_s: float = param(0.1, "s", (1e-4, 60.0), "control period (zero-order hold)")
    switch_e_m: float = param(20.0, "m", (0.0, 1e5), "|e| above which gain set 1 is used")
    hysteresis_m: float = param(0.0, "m", (0.0, 1e4),
                                "band around switch_e without switching (0: the seed's rule)")
    far: FdbsGainParams = field(default_factory=lambda: FdbsGainParams(0.0033, 0.1, 0.1, 1e11))
    near: FdbsGainParams = field(
        default_factory=lambda: FdbsGainParams(0.0023, 0.05, 0.05676, 1e11))
    model: DesignModelParams = field(default_factory=lambda: DesignModelParams(10.0))
    rudder: RudderLimitParams = field(
        default_factory=lambda: RudderLimitParams(math.radians(35.0)))
    integral: IntegralParams = field(default_factory=IntegralParams)

    def __post_init__(self) -> None:
        check_speed_condition(f"{self.name} (gain set 1)", self.far, self.model.u_mps)
        check_speed_condition(f"{self.name} (gain set 2)", self.near, self.model.u_mps)


class GainScheduledFdbs(RudderFollower):
    """FDBS switching between two gain sets on |e| (Sec. 3.6)."""

    def __init__(self, params: GainScheduleParams) -> None:
        self.params = params
        m = params.model
        self.cbar_far = fdbs_gains(params.far, m.a22_1ps, m.b2_1ps2)
        self.cbar_near = fdbs_gains(params.near, m.a22_1ps, m.b2_1ps2)
        self._far = True
        super().__init__(params.name, params.period_s, params.rudder, params.integral,
                         m.u_mps)

    def reset(self) -> None:
        self._far = True
        super().reset()

    def _select(self, e_m: float) -> None:
        p = self.params
        ae = abs(e_m)
        if ae > p.switch_e_m + p.hysteresis_m:
            self._far = True
        elif ae <= p.switch_e_m - p.hysteresis_m or p.hysteresis_m == 0.0:
            self._far = ae > p.switch_e_m

    def _gain_set(self, e_m: float) -> str:
        return "gain set 1" if self._far else "gain set 2"

    def _speed_ok(self, u_mps: float) -> bool:
        g = self.params.far if self._far else self.params.near
        return g.c2_1ps > g.c1_1pm * u_mps

    def _law(self, inp: FollowerInput, u_mps: float) -> float:
        if math.isfinite(inp.e_m):
            self._select(inp.e_m)
        cbar = self.cbar_far if self._far else self.cbar_near
        return fdbs_delta(cbar, inp.e_m, inp.psi_tilde_rad, inp.r_radps, u_mps)
