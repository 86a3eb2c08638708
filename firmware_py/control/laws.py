"""Rudder laws as pure functions of (e, psi_tilde, r, u): FDBS (3.17) and back-stepping (3.22).

Design model (3.1)-(3.3): e_dot = u sin(psi_tilde), psi_tilde_dot = r, r_dot = a22 r + b2 delta.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hal.params import param

__all__ = ["BackSteppingGainParams", "DesignModelParams", "FdbsGainParams", "backstepping_delta",
           "check_speed_condition", "fdbs_delta", "fdbs_gains"]


@dataclass(frozen=True, slots=True)
class DesignModelParams:
    """The design model's speed and yaw dynamics (2.24) with v neglected (3.3)."""

    u_mps: float = param(7.0, "m/s", (0.01, 30.0), "design surge speed u (Sec. 3.4: 7 m/s)")
    a22_1ps: float = param(-0.10676, "1/s", (-100.0, 100.0), "yaw damping a22 (Sec. 3.4)")
    b2_1ps2: float = param(0.0028385, "1/s^2", (1e-8, 1e3),
                           "rudder effectiveness b2 > 0 (Sec. 3.4)")


@dataclass(frozen=True, slots=True)
class FdbsGainParams:
    """Design gains of FDBS: virtual controls alpha1 = -c1 e, alpha2 = -c2 z2; weights p1, p2."""

    c1_1pm: float = param(0.001, "1/m", (1e-7, 100.0), "c1 (Table 3.1, gain2)")
    c2_1ps: float = param(0.2, "1/s", (1e-6, 1e3), "c2, must exceed c1 u (3.11)")
    c3_1ps: float = param(0.006, "1/s", (1e-8, 1e3), "c3 > 0")
    p2_m2s2: float = param(1e11, "m^2 s^2", (1e-6, 1e16), "Lyapunov weight p2 on z3 (3.14)")

    @property
    def p1_m2(self) -> float:
        """p1 = 1 / c1^2 (3.10), which removes the cross term of (3.9)."""
        return 1.0 / self.c1_1pm**2


def check_speed_condition(who: str, gains: FdbsGainParams, u_mps: float) -> None:
    """(3.11)-(3.12) need c2 > c1 u; raise a clear error otherwise."""
    if not gains.c2_1ps > gains.c1_1pm * u_mps:
        raise ValueError(f"{who}: FDBS needs c2 > c1 u (3.11): c2 = {gains.c2_1ps:g} 1/s but "
                         f"c1 u = {gains.c1_1pm:g} * {u_mps:g} = {gains.c1_1pm * u_mps:g} 1/s; "
                         f"lower c1 or the speed (u < {gains.c2_1ps / gains.c1_1pm:.4g} m/s), "
                         f"or raise c2")


def fdbs_gains(g: FdbsGainParams, a22: float, b2: float) -> tuple[float, float, float, float]:
    """(c1_bar, c2_bar, c3_bar, c4_bar) of (3.18)-(3.21)."""
    c1, c2, c3, p2 = g.c1_1pm, g.c2_1ps, g.c3_1ps, g.p2_m2s2
    return ((c1 * c2 * c3 + 1.0 / (c1 * p2)) / b2,        # (3.18)
            (c2 * c3 + 1.0 / (c1 * c1 * p2)) / b2,        # (3.19)
            (a22 + c2 + c3) / b2,                         # (3.20)
            c1 * c2 / b2)                                 # (3.21)


def fdbs_delta(cbar: tuple[float, float, float, float], e: float, psi_tilde: float, r: float,
               u: float, linearised: bool = False) -> float:
    """(3.17): delta = -c1b e - c2b psi_tilde - c3b r - c4b u sin(psi_tilde).

    ``linearised``: sin(psi_tilde) -> psi_tilde (the "linearised FDBS" of Sec. 3.4).
    """
    c1b, c2b, c3b, c4b = cbar
    s = psi_tilde if linearised else math.sin(psi_tilde)
    return -c1b * e - c2b * psi_tilde - c3b * r - c4b * u * s


@dataclass(frozen=True, slots=True)
class BackSteppingGainParams:
    """k1, k2, k3 of the standard back-stepping law (3.22)-(3.26)."""

    k1_1pm: float = param(0.01, "1/m", (1e-8, 100.0), "beta1 = -k1 e (3.23)")
    k2_1ps: float = param(0.5, "1/s", (1e-8, 1e3), "k2 of beta2 (3.25)")
    k3_1ps: float = param(1.0, "1/s", (1e-8, 1e3), "k3 of (3.22)")


PSI_LIMIT_RAD = math.radians(89.0)  # (3.22) needs cos(psi_tilde) > 0 (arcsin virtual control)


def backstepping_delta(g: BackSteppingGainParams, a22: float, b2: float, e: float,
                       psi_tilde: float, r: float, u: float) -> float:
    """(3.22) with z2, beta2, z3 of (3.23)-(3.26) and beta2_dot along (3.1)-(3.3).

    Evaluated from its definitions rather than the printed expansion (3.27), which carries
    two misprints (see docs/fdbs.md): the e r term needs sin sec^2 (printed: sin sec) and the
    tan term has +k1 k3 u (printed: -k1 k3 u). |psi_tilde| is clipped to 89 deg, where the
    law is defined (|psi_tilde| < 90 deg).
    """
    k1, k2, k3 = g.k1_1pm, g.k2_1ps, g.k3_1ps
    pt = min(max(psi_tilde, -PSI_LIMIT_RAD), PSI_LIMIT_RAD)
    s, c = math.sin(pt), math.cos(pt)
    sec, tan = 1.0 / c, s / c
    z2 = s + k1 * e                                       # (3.24), beta1 = -k1 e (3.23)
    beta2 = (-u * e - k2 * z2 - k1 * u * s) * sec         # (3.25), beta1_dot = -k1 u sin
    z3 = r - beta2                                        # (3.26)
    beta2_dot = (-(u + k1 * k2) * (u * tan + e * r * sec * tan)
                 - (k2 + k1 * u) * sec * sec * r)
    return -(k3 * z3 + c * z2 + a22 * r - beta2_dot) / b2  # (3.22)
