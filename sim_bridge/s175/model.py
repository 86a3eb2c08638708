"""S175 4-DoF nonlinear container ship, equations (2.1)-(2.19).

State ``x = [u v r x y psi p phi delta n]`` (m/s, m/s, rad/s, m, m, rad, rad/s, rad, rad, rpm),
input ``(delta_c [rad], n_c [rpm])``, external loads ``tau_ext = (X, Y, K, N)`` in N and N m
(surge, sway, roll, yaw; wave loads enter here, (2.40)-(2.43)).

The printed equations carry misprints; this follows the source model (see
``shared/data/s175_son_nomoto.md``): + sign in the y kinematics, ``- m32^2 N`` in r-dot,
``m42 = +m_y alpha_y``, ``alpha_R = delta + atan(v_R/u_R)``, ``u_P`` with ``cos(v')``, and the
thrust (2.16) without the spurious rho.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import lru_cache

import numpy as np

from sim_bridge.s175.coefficients import HULL, K_COEF, MASS, N_COEF, RUDDER_PROP, X_COEF, Y_COEF
from sim_bridge.s175.params import S175Params

__all__ = ["N_STATES", "STATE_NAMES", "ModelDomainError", "RhsCore", "f", "make_core"]

STATE_NAMES = ("u", "v", "r", "x", "y", "psi", "p", "phi", "delta", "n")
N_STATES = 10

# core(u, v, r, x, y, psi, p, phi, delta, n, delta_c, n_c, X, Y, K, N) -> 10 derivatives
RhsCore = Callable[..., tuple[float, ...]]


class ModelDomainError(ValueError):
    """The state or command lies outside where the S175 model is defined or trusted."""


def _poly(c: dict[str, float]) -> tuple[float, ...]:
    return tuple(c[k] for k in ("v", "r", "p", "phi", "vvv", "rrr", "vvr", "vrr", "vvphi",
                                "vphiphi", "rrphi", "rphiphi"))


@lru_cache(maxsize=32)
def make_core(params: S175Params) -> RhsCore:
    """Build the scalar right-hand side for ``params`` (closure over constants: fast)."""
    L, D, rho, g = HULL["L"], HULL["D"], HULL["rho"], HULL["g"]
    GMp = HULL["GM"] / L
    rg_nabla = rho * g * HULL["nabla"]
    tt = HULL["tt"]
    lam = HULL["Lambda"]
    rudder_gain = (6.13 * lam / (lam + 2.25)) * (HULL["A_R"] / L**2)
    m, mx, my = MASS["m"], MASS["m_x"], MASS["m_y"]
    m11, m22 = m + mx, m + my
    m32, m42 = -my * MASS["l_y"], my * MASS["alpha_y"]
    m33, m44 = MASS["I_x"] + MASS["J_x"], MASS["I_z"] + MASS["J_z"]
    mxlx = mx * MASS["l_x"]
    xG = MASS["x_G"]
    det = m22 * m33 * m44 - m32**2 * m44 - m42**2 * m33
    Xuu, Xvr, Xvv, Xrr, Xff = (X_COEF[k] for k in ("uu", "vr", "vv", "rr", "phiphi"))
    Yc, Kc, Nc = _poly(Y_COEF), _poly(K_COEF), _poly(N_COEF)
    rp_ = RUDDER_PROP
    kk, eps, xR, wp, tau, xp = (rp_[k] for k in ("k", "epsilon", "x_R", "w_p", "tau", "x_p"))
    cpv, cpr, ga, cRr, cRrrr, cRrrv = (rp_[k] for k in ("c_pv", "c_pr", "gamma", "c_Rr",
                                                        "c_Rrrr", "c_Rrrv"))
    cRX, aH, zR, xH = (rp_[k] for k in ("c_RX", "a_H", "z_R", "x_H"))
    kT_rudder = 8.0 * kk / math.pi
    thrust_gain = 2.0 * D**4
    dmax, dratemax = params.delta_max_rad, params.delta_rate_max_radps
    inv_Td = 1.0 / params.t_delta_s
    nmax, n_thr = params.n_max_rpm, params.n_threshold_rps
    tn_coeff, tn_low = params.t_n_coeff_s_rps, params.t_n_low_s
    umin, phimax = params.speed_min_mps, params.phi_limit_rad
    umax, rpmax = params.speed_max_mps, params.yaw_rate_nondim_max
    delta_tol = dmax + 1e-3
    sin, cos, atan, sqrt, isfinite = math.sin, math.cos, math.atan, math.sqrt, math.isfinite

    def hydro(v, r, p, phi, c):  # (2.6)-(2.8) without the rudder term
        vv, rr, ff = v * v, r * r, phi * phi
        return (c[0] * v + c[1] * r + c[2] * p + c[3] * phi + c[4] * vv * v + c[5] * rr * r
                + c[6] * vv * r + c[7] * v * rr + c[8] * vv * phi + c[9] * v * ff
                + c[10] * rr * phi + c[11] * r * ff)

    def core(u, v, r, x, y, psi, p, phi, delta, n, delta_c, n_c, Xe, Ye, Ke, Ne):
        if not isfinite(u + v + r + x + y + psi + p + phi + delta + n + delta_c + n_c
                        + Xe + Ye + Ke + Ne):
            raise ModelDomainError("S175: non-finite state, command or load "
                                   f"(x={[u, v, r, x, y, psi, p, phi, delta, n]}, "
                                   f"u=({delta_c}, {n_c}), tau=({Xe}, {Ye}, {Ke}, {Ne}))")
        U2 = u * u + v * v
        U = sqrt(U2)
        if not umin <= U <= umax or u <= 0.0:
            raise ModelDomainError(f"S175: speed U={U:.4g} m/s, u={u:.4g} m/s; the model "
                                   f"needs u > 0 and {umin:g} <= U <= {umax:g} m/s")
        if abs(r) * L > rpmax * U:
            raise ModelDomainError(f"S175: non-dimensional yaw rate |r'| = |r| L / U = "
                                   f"{abs(r) * L / U:.3g} exceeds the model's limit "
                                   f"yaw_rate_nondim_max = {rpmax:g} (r={r:.4g} rad/s)")
        if n <= 0.0 or n > 1.5 * nmax:
            raise ModelDomainError(f"S175: shaft speed n={n:.4g} rpm outside (0, {1.5 * nmax}]")
        if abs(phi) > phimax:
            raise ModelDomainError(f"S175: roll {math.degrees(phi):.2f} deg exceeds the "
                                   f"model's limit phi_limit = {math.degrees(phimax):g} deg")
        if abs(delta) > delta_tol:
            raise ModelDomainError(f"S175: rudder angle {math.degrees(delta):.2f} deg exceeds "
                                   f"the steering gear's delta_max = {math.degrees(dmax):g} deg")
        if n_c < 0.0 or abs(delta_c) > 0.5 * math.pi:
            raise ModelDomainError(f"S175: command delta_c={delta_c:.4g} rad, n_c={n_c:.4g} "
                                   "rpm (needs |delta_c| <= pi/2, n_c >= 0)")
        # actuators (2.17)-(2.18) with saturation and rate limit
        dc = dmax if delta_c > dmax else (-dmax if delta_c < -dmax else delta_c)
        ddot = (dc - delta) * inv_Td
        ddot = dratemax if ddot > dratemax else (-dratemax if ddot < -dratemax else ddot)
        nc = nmax if n_c > nmax else n_c
        n_rps = n / 60.0
        Tn = tn_coeff / n_rps if n_rps > n_thr else tn_low
        ndot = (nc - n) / Tn
        # non-dimensional states
        inv_U = 1.0 / U
        up, vp, rp, pp = u * inv_U, v * inv_U, r * L * inv_U, p * L * inv_U
        # rudder and propeller (2.9)-(2.16)
        vR = ga * vp + cRr * rp + cRrrr * rp**3 + cRrrv * rp * rp * vp
        uP = cos(vp) * ((1.0 - wp) + tau * ((vp + xp * rp) ** 2 + cpv * vp + cpr * rp))
        J = uP * U / (n_rps * D)
        KT = 0.527 - 0.455 * J
        uR = uP * eps * sqrt(1.0 + kT_rudder * KT / (J * J))
        FN = -rudder_gain * (uR * uR + vR * vR) * sin(delta + atan(vR / uR))
        T = thrust_gain * KT * n_rps * abs(n_rps) / (U2 * L * L)
        q_force = 0.5 * rho * L * L * U2
        q_moment = q_force * L
        FNc = FN * cos(delta)
        X = (Xuu * up * up + (1.0 - tt) * T + Xvr * vp * rp + Xvv * vp * vp + Xrr * rp * rp
             + Xff * phi * phi + cRX * FN * sin(delta) + m22 * vp * rp + Xe / q_force)
        Y = hydro(vp, rp, pp, phi, Yc) + (1.0 + aH) * FNc - m11 * up * rp + Ye / q_force
        W = rg_nabla / q_force
        K = (hydro(vp, rp, pp, phi, Kc) - (1.0 + aH) * zR * FNc + mxlx * up * rp
             - W * GMp * phi + Ke / q_moment)
        N = hydro(vp, rp, pp, phi, Nc) + (xR + aH * xH) * FNc + Ne / q_moment - Y * xG
        # (2.19), dimensional
        s_l, s_l2 = U2 / L, U2 / (L * L)
        cphi, spsi, cpsi = cos(phi), sin(psi), cos(psi)
        out = (
            X / m11 * s_l,
            (m33 * m44 * Y - m32 * m44 * K - m42 * m33 * N) / det * s_l,
            (-m42 * m33 * Y + m32 * m42 * K + (m22 * m33 - m32 * m32) * N) / det * s_l2,
            u * cpsi - v * spsi * cphi,
            u * spsi + v * cpsi * cphi,
            r * cphi,
            (-m32 * m44 * Y + (m22 * m44 - m42 * m42) * K + m32 * m42 * N) / det * s_l2,
            p,
            ddot,
            ndot,
        )
        if not isfinite(sum(out)):
            state = [u, v, r, x, y, psi, p, phi, delta, n]
            raise ModelDomainError(f"S175: non-finite derivative {out} at x={state}")
        return out

    return core


def f(t: float, x: Sequence[float], u: Sequence[float], params: S175Params,
      tau_ext: Sequence[float] | None = None) -> np.ndarray:
    """The pure model ``xdot = f(t, x, u, params, tau_ext)`` (2.19); raises ModelDomainError."""
    del t  # time-invariant; the argument keeps the standard ODE signature
    if len(x) != N_STATES or len(u) != 2:
        raise ModelDomainError(f"S175: expected 10 states and 2 inputs, got {len(x)} and {len(u)}")
    tau = (0.0, 0.0, 0.0, 0.0) if tau_ext is None else tau_ext
    if len(tau) != 4:
        raise ModelDomainError(f"S175: tau_ext must be (X, Y, K, N), got {len(tau)} values")
    core = make_core(params)
    return np.array(core(*map(float, x), float(u[0]), float(u[1]), *map(float, tau)))
