"""Empirical hydrodynamic coefficients of the model boat from its main particulars.

Linear sway/yaw derivatives: Clarke, Gedling & Hine (1983), "The application of manoeuvring
criteria in hull design using linear theory", Trans. RINA 125 (regressions on captive-model
tests; non-dimensional with 1/2 rho L^2 U^2, v' = v/U, r' = r L/U). They are *total*
quasi-steady derivatives (the Munk moment is inside N_v), used in Clarke's equations
(m' - Y'_vdot) v' + (-Y'_rdot) r' = Y'_v v' + (Y'_r - m') r' + ...  (rigid-body m u r only).

Resistance: ITTC-1957 friction line with a form factor, wetted surface by Denny-Mumford
(S = 1.7 L T + V / T). Rudder lift slope: Fujii, f_alpha = 6.13 Lambda / (Lambda + 2.25).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sim_bridge.model_boat.params import ModelBoatParams

__all__ = ["BoatCoefficients", "ClarkeDerivatives", "clarke_derivatives", "derive"]


@dataclass(frozen=True, slots=True)
class ClarkeDerivatives:
    """Non-dimensional linear derivatives (prime system), Clarke et al. (1983)."""

    Yv: float
    Yr: float
    Nv: float
    Nr: float
    Yvdot: float
    Yrdot: float
    Nvdot: float
    Nrdot: float


def clarke_derivatives(L: float, B: float, T: float, CB: float) -> ClarkeDerivatives:
    """Clarke et al. (1983) regressions; every term carries the factor pi (T/L)^2."""
    k = math.pi * (T / L) ** 2
    return ClarkeDerivatives(
        Yv=-k * (1.0 + 0.40 * CB * B / T),
        Yr=-k * (-0.5 + 2.2 * B / L - 0.080 * B / T),
        Nv=-k * (0.5 + 2.4 * T / L),
        Nr=-k * (0.25 + 0.039 * B / T - 0.56 * B / L),
        Yvdot=-k * (1.0 + 0.16 * CB * B / T - 5.1 * (B / L) ** 2),
        Yrdot=-k * (0.67 * B / L - 0.0033 * (B / T) ** 2),
        Nvdot=-k * (1.1 * B / L - 0.041 * B / T),
        Nrdot=-k * (1.0 / 12.0 + 0.017 * CB * B / T - 0.33 * B / L),
    )


@dataclass(frozen=True, slots=True)
class BoatCoefficients:
    """Dimensional constants the plant closes over (SI)."""

    block_coefficient: float
    wetted_surface_m2: float
    clarke: ClarkeDerivatives
    # linear hull force per unit total speed U: Y = U (Yv v + Yr r), N = U (Nv v + Nr r)
    Yv: float
    Yr: float
    Nv: float
    Nr: float
    # inertia: surge mass, and the inverse of [[m - Yvdot, -Yrdot], [-Nvdot, Iz - Nrdot]]
    m11: float
    m22: float          # m - Yvdot, for the (m - Yvdot) v r surge term (2.20)
    minv: tuple[float, float, float, float]
    crossflow_gain: float   # 1/2 rho T C_D
    resistance_gain: float  # 1/2 rho S
    rudder_gain: float      # 1/2 rho A_R f_alpha
    eta: float              # D / h_R (propeller disc share of the rudder span), <= 1


def derive(p: ModelBoatParams) -> BoatCoefficients:
    """All dimensional coefficients for ``p``."""
    h, prop, rud = p.hull, p.propeller, p.rudder
    L, B, T, m, rho = h.length_m, h.beam_m, h.draft_m, h.mass_kg, h.water_density_kgpm3
    volume = m / rho
    CB = volume / (L * B * T)
    if not 0.2 <= CB <= 0.95:
        raise ValueError(f"model boat: block coefficient m/(rho L B T) = {CB:.3f} is outside "
                         f"[0.2, 0.95]; check hull mass_kg/length_m/beam_m/draft_m")
    c = clarke_derivatives(L, B, T, CB)
    q2, q3, q4, q5 = (0.5 * rho * L**k for k in (2, 3, 4, 5))
    m_v, m_r = m - c.Yvdot * q3, -c.Yrdot * q4
    n_v, n_r = -c.Nvdot * q4, h.inertia_z_kgm2 - c.Nrdot * q5
    det = m_v * n_r - m_r * n_v
    minv = (n_r / det, -m_r / det, -n_v / det, m_v / det)
    lam = rud.aspect_ratio
    f_alpha = 6.13 * lam / (lam + 2.25)
    wetted = 1.7 * L * T + volume / T
    return BoatCoefficients(
        block_coefficient=CB, wetted_surface_m2=wetted, clarke=c,
        Yv=c.Yv * q2, Yr=c.Yr * q3, Nv=c.Nv * q3, Nr=c.Nr * q4,
        m11=m * (1.0 + h.surge_added_mass_ratio), m22=m_v, minv=minv,
        crossflow_gain=0.5 * rho * T * h.crossflow_drag_coefficient,
        resistance_gain=0.5 * rho * wetted,
        rudder_gain=0.5 * rho * rud.area_m2 * f_alpha,
        eta=min(1.0, prop.diameter_m / rud.span_m),
    )
