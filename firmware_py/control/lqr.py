"""LQR path follower on the linearised design model (3.1)-(3.3) (Sec. 3.4, Figure 3.5).

x = (e, psi_tilde, r): e_dot = u psi_tilde, psi_tilde_dot = r, r_dot = a22 r + b2 delta;
cost int x' Q x + R delta^2 with Q = diag(0.018^2, 3.5^2, 0), R = 1 (Sec. 3.4). The gain is
K = R^-1 B' P from scipy's continuous algebraic Riccati solver, computed once at set-up.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import solve_continuous_are

from firmware_py.control.base import FollowerInput
from firmware_py.control.laws import DesignModelParams
from firmware_py.control.limiter import RudderLimitParams
from firmware_py.control.rudder_follower import IntegralParams, RudderFollower
from hal.params import param

__all__ = ["LqrFollower", "LqrParams", "lqr_gain"]


@dataclass(frozen=True, slots=True)
class LqrParams:
    """Weights of the LQR design and the follower's limits."""

    name: str = param("lqr", "-", None, "name shown in logs and results")
    period_s: float = param(0.1, "s", (1e-4, 60.0), "control period (zero-order hold)")
    q_e_1pm2: float = param(0.018**2, "1/m^2", (0.0, 1e6), "Q weight on e (Sec. 3.4: 0.018^2)")
    q_psi: float = param(3.5**2, "1/rad^2", (0.0, 1e6), "Q weight on psi_tilde (3.5^2)")
    q_r_s2: float = param(0.0, "s^2/rad^2", (0.0, 1e6), "Q weight on r (0)")
    r_weight: float = param(1.0, "1/rad^2", (1e-12, 1e6), "R weight on delta (1)")
    model: DesignModelParams = field(default_factory=DesignModelParams)
    rudder: RudderLimitParams = field(default_factory=RudderLimitParams)


def lqr_gain(p: LqrParams) -> np.ndarray:
    """K (3,) of delta = -K x for x = (e, psi_tilde, r)."""
    m = p.model
    A = np.array([[0.0, m.u_mps, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, m.a22_1ps]])
    B = np.array([[0.0], [0.0], [m.b2_1ps2]])
    Q = np.diag([p.q_e_1pm2, p.q_psi, p.q_r_s2])
    R = np.array([[p.r_weight]])
    P = solve_continuous_are(A, B, Q, R)
    K = np.linalg.solve(R, B.T @ P).ravel()
    if not np.all(np.isfinite(K)):
        raise ValueError(f"{p.name}: the Riccati solution is not finite: K = {K}")
    return K


class LqrFollower(RudderFollower):
    """delta = -K (e, psi_tilde, r) behind the shared limiter."""

    def __init__(self, params: LqrParams) -> None:
        self.params = params
        self.K = lqr_gain(params)
        self._k = tuple(float(v) for v in self.K)
        super().__init__(params.name, params.period_s, params.rudder, IntegralParams(),
                         params.model.u_mps)

    def _law(self, inp: FollowerInput, u_mps: float) -> float:
        k_e, k_psi, k_r = self._k
        return -(k_e * inp.e_m + k_psi * inp.psi_tilde_rad + k_r * inp.r_radps)
