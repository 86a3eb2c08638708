"""From an MPC profile to its QPs: one per linear model the profile uses (Sec. 4.2, 4.3).

Shared by the onboard follower and the code generator, so both build exactly the same QP.
"""

from __future__ import annotations

import numpy as np

from firmware_py.control.mpc.linear_models import discretise
from firmware_py.control.mpc.params import MpcConfig
from firmware_py.control.mpc.qp import MpcProblem, QpStructure
from firmware_py.control.mpc.qp_condensed import build_condensed
from firmware_py.control.mpc.qp_sparse import build_sparse

__all__ = ["ROLL_ROW", "X_SCALE", "build_problems", "build_qps", "model_names"]

ROLL_ROW = np.array([[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]])  # C_y: phi, the constrained state
# typical magnitudes of (e, psi_tilde, v, r, p, phi, delta), to scale the sparse form's states
X_SCALE = np.array([100.0, 0.1, 0.5, 0.01, 0.005, 0.05, 0.2])
N_SCALE_RPM = 100.0


def model_names(config: MpcConfig) -> tuple[str, ...]:
    """The linear models a profile predicts with: one, or M1/M2/M3 switched by (4.15)."""
    return ("m1", "m2", "m3") if config.params.model == "switched" else (config.params.model,)


def build_problems(config: MpcConfig) -> dict[str, MpcProblem]:
    """The MPC problem (4.8)-(4.11) or (4.17)-(4.20), (5.1)-(5.2) for each model."""
    p = config.params
    nu = p.n_inputs
    nx = 7 if p.rudder_lag_s > 0.0 else 6
    q_diag = np.array([p.q_e, p.c1, 0.0, 0.0, 0.0, 0.0, 0.0][:nx])  # Q (4.8)
    r_diag = np.array([p.c2, p.c3][:nu])                          # R = c2, R' = diag(c2, c3)
    u_lo = np.array([-p.delta_max_rad, p.n_min_rpm][:nu])         # (4.9), (4.18)
    u_hi = np.array([p.delta_max_rad, p.n_max_rpm][:nu])
    du = np.array([p.delta_rate_max_radps * p.ts_s, np.inf][:nu])  # (4.10); no shaft limit
    u_scale = np.array([p.delta_max_rad if p.delta_max_rad > 0 else 1.0, N_SCALE_RPM][:nu])
    out = {}
    for name in model_names(config):
        lin = getattr(config.models, name)
        model = discretise(name, lin, p.ts_s, nu, n_hold_rpm=p.n_ref_rpm,
                           rudder_lag_s=p.rudder_lag_s)
        out[name] = MpcProblem(
            model=model, horizon=p.horizon, q_diag=q_diag, r_diag=r_diag, u_lo=u_lo,
            u_hi=u_hi, du_max=du, y_rows=ROLL_ROW[:, :nx], y_max=np.array([p.roll_bound_rad]),
            y_mode=p.roll_constraint, soft_weight=p.soft_weight,
            regularization=p.solver.regularization, u_scale=u_scale, x_scale=X_SCALE[:nx])
    return out


def build_qps(config: MpcConfig) -> dict[str, QpStructure]:
    """The QP of each model, in the profile's formulation."""
    build = build_condensed if config.params.solver.formulation == "condensed" else build_sparse
    return {name: build(pb) for name, pb in build_problems(config).items()}
