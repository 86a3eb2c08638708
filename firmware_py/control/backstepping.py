"""The standard back-stepping path follower (3.22)-(3.27), for comparison with FDBS.

Its unit Lyapunov weights leave fixed terms such as u^2 tan(psi_tilde) / b2 in the law, so on
the S175 (u = 7 m/s, b2 = 0.0028) it saturates the rudder for any heading error of a fraction
of a degree: the scaling problem the seed's weights p1, p2 solve (Remark 3.2).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from firmware_py.control.base import FollowerInput
from firmware_py.control.laws import BackSteppingGainParams, DesignModelParams, backstepping_delta
from firmware_py.control.limiter import RudderLimitParams
from firmware_py.control.rudder_follower import IntegralParams, RudderFollower
from hal.params import param

__all__ = ["BackSteppingFollower", "BackSteppingParams"]


@dataclass(frozen=True, slots=True)
class BackSteppingParams:
    """Gains, design model and limits of the standard back-stepping follower."""

    name: str = param("backstepping", "-", None, "name shown in logs and results")
    period_s: float = param(0.1, "s", (1e-4, 60.0), "control period (zero-order hold)")
    gains: BackSteppingGainParams = field(default_factory=BackSteppingGainParams)
    model: DesignModelParams = field(default_factory=DesignModelParams)
    rudder: RudderLimitParams = field(default_factory=RudderLimitParams)


class BackSteppingFollower(RudderFollower):
    """(3.22) behind the shared limiter."""

    def __init__(self, params: BackSteppingParams) -> None:
        self.params = params
        super().__init__(params.name, params.period_s, params.rudder, IntegralParams(),
                         params.model.u_mps)

    def _law(self, inp: FollowerInput, u_mps: float) -> float:
        m = self.params.model
        return backstepping_delta(self.params.gains, m.a22_1ps, m.b2_1ps2, inp.e_m,
                                  inp.psi_tilde_rad, inp.r_radps, u_mps)
