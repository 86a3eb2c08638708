"""The model boat's linear model as MPC config data: (2.23)-(2.24) in the 6-state form (4.3).

The boat's plant is 3-DoF (no roll), so the roll rows of A6/B6 are zero and the MPC runs with
``roll_constraint = "none"``; e_dot = u psi_tilde + v and psi_tilde_dot = r as for the S175.
One straight-run model serves as M1, M2 and M3 (the boat's MPC has one input).
"""

from __future__ import annotations

from firmware_py.control.mpc.params import LinearModelParams, ModelSetParams
from sim_bridge.model_boat.params import ModelBoatParams
from sim_bridge.model_boat.simulator import design_model

__all__ = ["boat_model_set"]


def boat_model_set(params: ModelBoatParams, u_mps: float) -> ModelSetParams:
    """The straight-run design model at ``u`` (trim propellers) as an MPC model set."""
    dm = design_model(params, u_mps)
    a6 = [[0.0] * 6 for _ in range(6)]
    a6[0][1], a6[0][2] = dm.u_mps, 1.0            # (1.2) linearised
    a6[1][3] = 1.0                                # (1.3)
    a6[2][2], a6[2][3] = dm.a11, dm.a12           # (2.23)
    a6[3][2], a6[3][3] = dm.a21, dm.a22           # (2.24)
    a6[5][4] = 1.0                                # phi_dot = p (roll not modelled: p stays 0)
    b6 = [[0.0, 0.0] for _ in range(6)]
    b6[2][0], b6[3][0] = dm.b1, dm.b2
    model = LinearModelParams(u_mps=dm.u_mps, v_mps=0.0, r_radps=0.0, phi_rad=0.0,
                              delta_rad=0.0, n_rpm=dm.n_rpm,
                              a6=tuple(tuple(r) for r in a6), b6=tuple(tuple(r) for r in b6))
    # r_c only matters for two inputs; the steady yaw rate at 10 deg rudder is a fair scale
    r_c = abs(dm.b2 * 0.1745 / dm.a22)
    return ModelSetParams(u_ref_mps=dm.u_mps, n_ref_rpm=dm.n_rpm, r_c_radps=r_c,
                          sway_in_e=True, m1=model, m2=model, m3=model)
