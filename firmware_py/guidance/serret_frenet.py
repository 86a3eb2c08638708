"""Serret-Frenet error dynamics (1.1)-(1.2) in this project's sign conventions.

With e > 0 to starboard, psi_tilde = psi - psi_SF and kappa > 0 for a starboard turn, the
closest point moves at s_dot = (u cos psi_tilde - v sin psi_tilde) / (1 - kappa e), so

    e_dot         = u sin(psi_tilde) + v cos(psi_tilde)                        (1.2)
    psi_tilde_dot = r - kappa (u cos(psi_tilde) - v sin(psi_tilde)) / (1 - kappa e)   (1.1)

The printed (1.1) reads "kappa/(1 - e kappa) (u sin psi_tilde - v cos psi_tilde) + r"; on a
circle with e = psi_tilde = v = 0 that would demand r = 0 instead of r = kappa u, so the
printed trigonometric factors are swapped (and the sign follows the kappa convention). For
kappa = 0 both reduce to (1.3), psi_tilde_dot = r. The tests differentiate the errors of
simulated runs numerically and check this form.
"""

from __future__ import annotations

import math

__all__ = ["error_rates"]


def error_rates(e_m: float, psi_tilde_rad: float, u_mps: float, v_mps: float, r_radps: float,
                kappa_1pm: float) -> tuple[float, float, float]:
    """``(e_dot, psi_tilde_dot, s_dot)`` from (1.1)-(1.2)."""
    c, s = math.cos(psi_tilde_rad), math.sin(psi_tilde_rad)
    s_dot = (u_mps * c - v_mps * s) / (1.0 - kappa_1pm * e_m)
    return u_mps * s + v_mps * c, r_radps - kappa_1pm * s_dot, s_dot
