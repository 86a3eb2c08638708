"""Model-boat hull plant: 3-DoF (surge, sway, yaw) nonlinear manoeuvring model, pure functions.

State ``[u v r x y psi]`` (m/s, m/s, rad/s, m, m, rad; NED, x north, y east, psi clockwise).
Inputs: the two *actual* rudder angles (port, starboard) [rad] and the two *actual* propeller
speeds (port, starboard) [rpm] (servo and motor dynamics live outside, in the actuator
models), optional external loads ``tau_ext = (X, Y, N)`` [N, N, N m].
Positive rudder turns the boat to starboard (r > 0), as for the S175.

Equations (origin at the centre of gravity, x_G = 0):
  (m - X_udot) u_dot = X + (m - Y_vdot) v r                                   (as 2.20)
  [[m - Y_vdot, -Y_rdot], [-N_vdot, I_z - N_rdot]] [v_dot, r_dot] = [Y - m u r, N]
with hull forces = Clarke (1983) linear terms * U + cross-flow drag (quadratic), resistance
from ITTC-1957, thrust from K_T(J), and MMG rudder forces with the propeller slipstream.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import lru_cache

import numpy as np

from sim_bridge.model_boat.coefficients import derive
from sim_bridge.model_boat.params import ModelBoatParams

__all__ = ["N_STATES", "STATE_NAMES", "BoatCore", "ModelBoatDomainError", "derivatives",
           "make_core"]

STATE_NAMES = ("u", "v", "r", "x", "y", "psi")
N_STATES = 6
SPEED_LIMIT_MPS = 5.0      # plant domain: |u|, |v| (the boat does ~1 m/s)
YAW_RATE_LIMIT_RADPS = 10.0

# core(u, v, r, x, y, psi, delta_port, delta_stbd, n_port, n_stbd, X, Y, N) -> 6 derivatives
BoatCore = Callable[..., tuple[float, float, float, float, float, float]]


class ModelBoatDomainError(ValueError):
    """State, input or load outside where the model-boat plant is defined."""


def _crossflow_integrals(v: float, r: float, L: float) -> tuple[float, float]:
    """I1 = int |w| w dx, I2 = int x |w| w dx over x in [-L/2, L/2], w = v + r x (exact)."""
    half = 0.5 * L
    if abs(r) * half <= abs(v):  # w keeps its sign: expand (v + r x)^2
        s = 1.0 if v >= 0.0 else -1.0
        return s * (v * v * L + r * r * L**3 / 12.0), s * v * r * L**3 / 6.0
    wa, wb = v - r * half, v + r * half
    ca, cb = abs(wa) ** 3, abs(wb) ** 3
    i1 = (cb - ca) / (3.0 * r)
    i2 = ((wb * cb - wa * ca) / 4.0 - v * (cb - ca) / 3.0) / (r * r)
    return i1, i2


@lru_cache(maxsize=16)
def make_core(p: ModelBoatParams) -> BoatCore:
    """The scalar right-hand side for ``p`` (a closure over the derived constants)."""
    c = derive(p)
    h, prop, rud = p.hull, p.propeller, p.rudder
    L, rho, nu, m = h.length_m, h.water_density_kgpm3, h.kinematic_viscosity_m2ps, h.mass_kg
    k_form, c_r = 1.0 + h.form_factor, h.residual_resistance_coefficient
    D, yP = prop.diameter_m, prop.lateral_offset_m
    rho_d4, kt0, kt1_d = rho * D**4, prop.kt0, prop.kt1 / D
    one_w, one_t = 1.0 - prop.wake_fraction, 1.0 - prop.thrust_deduction
    slip = 8.0 / (math.pi * rho * D * D)
    xR, lR = rud.x_m, rud.lever_ratio * L
    gam, eps, kap, eta = rud.flow_straightening, rud.wake_ratio, rud.slipstream_kappa, c.eta
    one_tR, one_aH = 1.0 - rud.drag_factor, 1.0 + rud.hull_force_ratio
    lever_N = xR + rud.hull_force_ratio * rud.hull_force_x_ratio * L
    Yv, Yr, Nv, Nr, m11, m22 = c.Yv, c.Yr, c.Nv, c.Nr, c.m11, c.m22
    i11, i12, i21, i22 = c.minv
    k_cf, k_res, k_rud = c.crossflow_gain, c.resistance_gain, c.rudder_gain
    n_max = prop.n_max_rpm
    d_max = rud.delta_domain_rad
    re_floor = 1e5  # below this the ITTC line is frozen (laminar regime not modelled)

    def unit(u: float, v: float, r: float, y: float, delta: float, n_rpm: float
             ) -> tuple[float, float, float]:
        """(X, Y, N) of one propeller + rudder pair on the line y."""
        n = n_rpm / 60.0
        u_p = one_w * (u - y * r)                     # local inflow (yaw rate, wake)
        thrust = rho_d4 * (kt0 * n * abs(n) + kt1_d * u_p * abs(n))  # K_T(J) n|n| D^4
        if u_p >= 0.0:  # MMG slipstream: actuator-disc far speed, kappa of it at the rudder
            far = math.sqrt(max(0.0, u_p * u_p + slip * max(thrust, 0.0)))
            u_s = u_p + kap * (far - u_p)
            u_r = eps * math.sqrt(eta * u_s * u_s + (1.0 - eta) * u_p * u_p)
        else:
            u_r = eps * u_p
        v_r = gam * (v + lR * r)
        alpha = delta + math.atan2(v_r, u_r) if u_r != 0.0 or v_r != 0.0 else delta
        f_n = k_rud * (u_r * u_r + v_r * v_r) * math.sin(alpha)
        cd, sd = math.cos(delta), math.sin(delta)
        x_r = -one_tR * f_n * sd
        y_r = -one_aH * f_n * cd
        n_r = -lever_N * f_n * cd - y * x_r - y * thrust
        return one_t * thrust + x_r, y_r, n_r

    def core(u: float, v: float, r: float, x: float, yy: float, psi: float,
             d_port: float, d_stbd: float, n_port: float, n_stbd: float,
             X_ext: float = 0.0, Y_ext: float = 0.0, N_ext: float = 0.0
             ) -> tuple[float, float, float, float, float, float]:
        if not (abs(u) <= SPEED_LIMIT_MPS and abs(v) <= SPEED_LIMIT_MPS
                and abs(r) <= YAW_RATE_LIMIT_RADPS and math.isfinite(x)
                and math.isfinite(yy) and math.isfinite(psi)):
            raise ModelBoatDomainError(
                f"model boat: state outside the plant's domain (|u|,|v| <= {SPEED_LIMIT_MPS} "
                f"m/s, |r| <= {YAW_RATE_LIMIT_RADPS} rad/s, finite): "
                f"{[u, v, r, x, yy, psi]}")
        if not (abs(d_port) <= d_max and abs(d_stbd) <= d_max
                and abs(n_port) <= n_max and abs(n_stbd) <= n_max):
            raise ModelBoatDomainError(
                f"model boat: inputs outside the domain (|delta| <= {math.degrees(d_max):g} "
                f"deg, |n| <= {n_max:g} rpm): delta = ({d_port}, {d_stbd}) rad, "
                f"n = ({n_port}, {n_stbd}) rpm")
        if not (math.isfinite(X_ext) and math.isfinite(Y_ext) and math.isfinite(N_ext)):
            raise ModelBoatDomainError(f"model boat: non-finite load {(X_ext, Y_ext, N_ext)}")
        U = math.sqrt(u * u + v * v)
        re = max(abs(u) * L / nu, re_floor)
        c_t = k_form * 0.075 / (math.log10(re) - 2.0) ** 2 + c_r      # ITTC-1957
        i1, i2 = _crossflow_integrals(v, r, L)
        xp, yp, np_ = unit(u, v, r, -yP, d_port, n_port)
        xs, ys, ns = unit(u, v, r, yP, d_stbd, n_stbd)
        X = -k_res * c_t * u * abs(u) + xp + xs + X_ext
        Y = U * (Yv * v + Yr * r) - k_cf * i1 + yp + ys + Y_ext
        N = U * (Nv * v + Nr * r) - k_cf * i2 + np_ + ns + N_ext
        fy, fn = Y - m * u * r, N
        cpsi, spsi = math.cos(psi), math.sin(psi)
        return ((X + m22 * v * r) / m11, i11 * fy + i12 * fn, i21 * fy + i22 * fn,
                u * cpsi - v * spsi, u * spsi + v * cpsi, r)

    return core


def derivatives(state: Sequence[float], delta_rad: Sequence[float], n_rpm: Sequence[float],
                params: ModelBoatParams, tau_ext: Sequence[float] = (0.0, 0.0, 0.0)
                ) -> np.ndarray:
    """State derivative of ``[u v r x y psi]`` for rudders/propellers ``(port, starboard)``."""
    if len(state) != N_STATES or len(delta_rad) != 2 or len(n_rpm) != 2 or len(tau_ext) != 3:
        raise ModelBoatDomainError(
            f"model boat: need 6 states, 2 rudder angles, 2 propeller speeds and 3 loads; got "
            f"{len(state)}, {len(delta_rad)}, {len(n_rpm)}, {len(tau_ext)}")
    core = make_core(params)
    return np.array(core(*map(float, state), *map(float, delta_rad), *map(float, n_rpm),
                         *map(float, tau_ext)))
