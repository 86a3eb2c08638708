"""Discrete-time prediction models for the MPC: ZOH of (4.12)-(4.14) and the switch rule (4.15).

A model of Table 4.2 is a linearisation at an equilibrium (straight run for M1, steady turn at
delta_0 = +/-15 deg for M2/M3). In absolute coordinates it is affine:

    x_dot = A6 x + B6 u + c,   c = -(A6 x_eq + B6 u_eq) on the dynamic rows (v, r, p, phi),

while the kinematic rows e_dot = u psi_tilde + v and psi_tilde_dot = r (1.2)-(1.3) stay
absolute (they hold in any turn). For M1 ``c`` is zero apart from rounding. Discretised by
zero-order hold at T_s, once, at set-up (scipy ``expm`` of the augmented matrix).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from firmware_py.control.mpc.params import LinearModelParams, ModelSetParams

__all__ = ["DiscreteModel", "discretise", "select_model"]

KINEMATIC_ROWS = (0, 1)  # e, psi_tilde


@dataclass(frozen=True)
class DiscreteModel:
    """x_{k+1} = Ad x_k + Bd u_k + cd + Gamma c_extra (4.16); u in (delta [rad], n [rpm]).

    x = (e, psi_tilde, v, r, p, phi), plus the rudder angle when the steering lag is modelled.
    """

    name: str
    Ad: np.ndarray      # (nx, nx), nx = 6 or 7
    Bd: np.ndarray      # (nx, n_inputs)
    cd: np.ndarray      # (nx,) the equilibrium's affine term
    Gamma: np.ndarray   # (nx, nx) ZOH of a constant continuous-time term (e.g. -u kappa)
    ts_s: float
    u_mps: float        # speed in the kinematic row (the equilibrium's)


def _affine_term(lin: LinearModelParams, a6: np.ndarray, b6: np.ndarray) -> np.ndarray:
    x_eq = np.array([0.0, 0.0, lin.v_mps, lin.r_radps, 0.0, lin.phi_rad])
    u_eq = np.array([lin.delta_rad, lin.n_rpm])
    c = -(a6 @ x_eq + b6 @ u_eq)
    c[list(KINEMATIC_ROWS)] = 0.0
    return c


def discretise(name: str, lin: LinearModelParams, ts_s: float, n_inputs: int,
               n_hold_rpm: float | None = None, rudder_lag_s: float = 0.0) -> DiscreteModel:
    """ZOH discretisation of one linear model, keeping ``n_inputs`` (1: rudder, 2: + shaft).

    The one-input model holds the shaft at ``n_hold_rpm`` (default: the equilibrium's speed);
    its column then becomes part of the affine term. With ``rudder_lag_s`` > 0 the steering
    gear's lag delta_dot = (delta_c - delta) / T_delta (2.17) is a seventh state and the
    input is the rudder command (the seed's (4.1) takes the rudder angle itself as input).
    """
    if not ts_s > 0.0:
        raise ValueError(f"MPC: sampling time must be positive, got {ts_s}")
    a6, b6 = np.array(lin.a6, float), np.array(lin.b6, float)
    c = _affine_term(lin, a6, b6)
    if n_inputs == 1:
        n_hold = lin.n_rpm if n_hold_rpm is None else n_hold_rpm
        c[2:] += b6[2:, 1] * n_hold
    a, b = a6, b6[:, :n_inputs]
    if rudder_lag_s > 0.0:  # x = (e, psi_tilde, v, r, p, phi, delta), u = (delta_c[, n])
        a = np.zeros((7, 7))
        a[:6, :6], a[:6, 6], a[6, 6] = a6, b6[:, 0], -1.0 / rudder_lag_s
        b = np.zeros((7, n_inputs))
        b[6, 0] = 1.0 / rudder_lag_s
        if n_inputs == 2:
            b[:6, 1] = b6[:, 1]
        c = np.append(c, 0.0)
    nx, nu = a.shape[0], n_inputs
    size = nx + nu + 1 + nx
    aug = np.zeros((size, size))
    aug[:nx, :nx] = a
    aug[:nx, nx:nx + nu] = b
    aug[:nx, nx + nu] = c
    aug[:nx, nx + nu + 1:] = np.eye(nx)
    phi = expm(aug * ts_s)
    return DiscreteModel(name, phi[:nx, :nx].copy(), phi[:nx, nx:nx + nu].copy(),
                         phi[:nx, nx + nu].copy(), phi[:nx, nx + nu + 1:].copy(), ts_s,
                         lin.u_mps)


def select_model(r_radps: float, models: ModelSetParams,
                 rule: str = "consistent") -> str:
    """The yaw-rate rule (4.15).

    The printed rule takes r_c = r(delta = -10 deg), which is negative in this model (positive
    rudder gives r > 0); read literally its M1 band is empty. ``"consistent"`` reads it with
    |r_c| and pairs each turn with the model linearised in a turn of the same sign: M1 for
    |r| < |r_c|, the +15 deg model M2 (r > 0) for r >= |r_c|, M3 (-15 deg) for r <= -|r_c|.
    ``"printed"`` keeps the printed pairing with r_c read as |r_c|: M2 for r <= -|r_c|, M3
    for r >= |r_c| (the +15 deg model predicts port turns, so the model's propeller
    derivatives b_i2 have the wrong sign in every turn).
    """
    r_c = abs(models.r_c_radps)
    turn_model = ("m2", "m3") if rule == "consistent" else ("m3", "m2")
    if r_radps >= r_c:
        return turn_model[0]
    if r_radps <= -r_c:
        return turn_model[1]
    return "m1"
