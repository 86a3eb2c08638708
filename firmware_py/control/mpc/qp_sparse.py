"""Sparse form: inputs and states are variables, the model (4.4) is an equality constraint.

Variables z = [U / u_scale, X / x_scale, eps]. States are scaled (``x_scale``, e.g. 100 m for
e and 0.05 rad for phi) and each model row is divided by its state's scale, so the equality
rows are O(1); the roll bound is a plain bound on a scaled state.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import scipy.sparse as sp

from firmware_py.control.mpc.qp import INF, MpcProblem, QpStructure, ThetaLayout, normalise_rows
from firmware_py.control.mpc.qp_condensed import prediction_maps, rate_rows

__all__ = ["build_sparse"]


def _dynamics_rows(pb: MpcProblem, layout: ThetaLayout, n_var: int, x0_col: int):
    """x_{j+1} - A x_j - B u_j = cd + Gamma c_extra (+ A x0 + w_first at j = 0), scaled."""
    N, nx, nu = pb.horizon, pb.nx, pb.nu
    dx_inv = 1.0 / pb.x_scale
    A_s = dx_inv[:, None] * pb.model.Ad * pb.x_scale[None, :]
    B_s = dx_inv[:, None] * pb.model.Bd * pb.u_scale[None, :]
    rows = sp.lil_matrix((N * nx, n_var))
    for j in range(N):
        r = slice(j * nx, (j + 1) * nx)
        rows[r, x0_col + j * nx:x0_col + (j + 1) * nx] = np.eye(nx)
        rows[r, j * nu:(j + 1) * nu] = -B_s
        if j > 0:
            rows[r, x0_col + (j - 1) * nx:x0_col + j * nx] = -A_s
    rhs0 = np.tile(dx_inv * pb.model.cd, N)
    G = np.zeros((N * nx, layout.size))
    s = layout.slices()
    for j in range(N):
        G[j * nx:(j + 1) * nx, s["c_extra"]] = dx_inv[:, None] * pb.model.Gamma
    G[:nx, s["x0"]] = dx_inv[:, None] * pb.model.Ad
    G[:nx, s["w_first"]] = np.diag(dx_inv)
    idx = np.arange(N * nx).reshape(N, nx)
    return sp.csr_matrix(rows), rhs0, G, idx


def _output_rows(pb: MpcProblem, n_var: int, x0_col: int, eps_col: int):
    N, nx, ny = pb.horizon, pb.nx, pb.ny
    C_s = pb.y_rows * pb.x_scale[None, :]
    A = sp.lil_matrix(((2 if pb.y_mode == "soft" else 1) * N * ny, n_var))
    ymax = np.tile(pb.y_max, N)
    for j in range(N):
        A[j * ny:(j + 1) * ny, x0_col + j * nx:x0_col + (j + 1) * nx] = C_s
    if pb.y_mode == "hard":
        return sp.csr_matrix(A), -ymax, ymax, {"y": np.arange(N * ny).reshape(N, ny)}
    for j in range(N):
        A[N * ny + j * ny:N * ny + (j + 1) * ny, x0_col + j * nx:x0_col + (j + 1) * nx] = C_s
    k = np.arange(N * ny)
    eps = eps_col + np.tile(np.arange(ny), N)
    A[k, eps] = -1.0
    A[N * ny + k, eps] = 1.0
    lo = np.concatenate([np.full(N * ny, -INF), -ymax])
    hi = np.concatenate([ymax, np.full(N * ny, INF)])
    up = k.reshape(N, ny)
    return sp.csr_matrix(A), lo, hi, {"y_hi": up, "y_lo": up + N * ny}


def _cost(pb: MpcProblem, layout: ThetaLayout, n_var: int, x0_col: int):
    N, nx, nu = pb.horizon, pb.nx, pb.nu
    su, sx = np.tile(pb.u_scale, N), np.tile(pb.x_scale, N)
    Rb = np.tile(pb.r_diag + pb.regularization, N)
    diag = np.zeros(n_var)
    diag[:N * nu] = 2.0 * Rb * su**2
    diag[x0_col:x0_col + N * nx] = 2.0 * np.tile(pb.q_diag, N) * sx**2
    if pb.y_mode == "soft":
        diag[x0_col + N * nx:] = 2.0 * N * pb.soft_weight  # sum_j eps'P eps (5.1)
    Gq = np.zeros((n_var, layout.size))
    s_ref = layout.slices()["u_ref"]
    for j in range(N):
        for i in range(nu):
            Gq[j * nu + i, s_ref.start + i] = -2.0 * Rb[j * nu + i] * su[j * nu + i]
    return sp.diags(diag, format="csc"), np.zeros(n_var), Gq


def build_sparse(pb: MpcProblem) -> QpStructure:
    """The sparse QP of ``pb`` with scaled states and normalised rows."""
    if pb.u_scale is None:
        pb = replace(pb, u_scale=np.ones(pb.nu))
    if pb.x_scale is None:
        pb = replace(pb, x_scale=np.ones(pb.nx))
    layout = ThetaLayout(pb.nx, pb.nu)
    N, nx, nu = pb.horizon, pb.nx, pb.nu
    n_eps = pb.ny if pb.y_mode == "soft" else 0
    x0_col = N * nu
    n_var = N * (nu + nx) + n_eps
    u_cols = np.arange(N * nu).reshape(N, nu)
    x_cols = x0_col + np.arange(N * nx).reshape(N, nx)
    P, q0, Gq = _cost(pb, layout, n_var, x0_col)
    bound_cols = np.concatenate([u_cols.ravel(), x0_col + N * nx + np.arange(n_eps)])
    n_b = bound_cols.size
    A_b = sp.csr_matrix((np.ones(n_b), (np.arange(n_b), bound_cols)), shape=(n_b, n_var))
    lo_b = np.concatenate([np.tile(pb.u_lo / pb.u_scale, N), np.zeros(n_eps)])
    hi_b = np.concatenate([np.tile(pb.u_hi / pb.u_scale, N), np.full(n_eps, INF)])
    zero_b = np.zeros((n_b, layout.size))
    A_d, rhs, G_d, idx_d = _dynamics_rows(pb, layout, n_var, x0_col)
    A_r, lo_r, hi_r, Gl_r, Gu_r, idx_r = rate_rows(pb, layout, u_cols, n_var)
    blocks = [(A_b, lo_b, hi_b, zero_b, zero_b), (A_d, rhs, rhs, G_d, G_d),
              (A_r, lo_r, hi_r, Gl_r, Gu_r)]
    rows = {"u_bound": u_cols.copy(), "eq": idx_d + n_b, "u_rate": idx_r + n_b + A_d.shape[0]}
    if pb.y_mode != "none":
        A_y, lo_y, hi_y, idx_y = _output_rows(pb, n_var, x0_col, x0_col + N * nx)
        zero_y = np.zeros((A_y.shape[0], layout.size))
        offset = n_b + A_d.shape[0] + A_r.shape[0]
        blocks.append((A_y, lo_y, hi_y, zero_y, zero_y))
        rows.update({k: v + offset for k, v in idx_y.items()})
    A = sp.vstack([b[0] for b in blocks], format="csr")
    lo, hi = np.concatenate([b[1] for b in blocks]), np.concatenate([b[2] for b in blocks])
    Gl, Gu = np.vstack([b[3] for b in blocks]), np.vstack([b[4] for b in blocks])
    A, lo, hi, Gl, Gu, row_scale = normalise_rows(A, lo, hi, Gl, Gu, N * (nu + nx))
    shift_z = np.arange(n_var)
    shift_z[u_cols[:-1].ravel()] = u_cols[1:].ravel()
    shift_z[x_cols[:-1].ravel()] = x_cols[1:].ravel()
    shift_y = np.arange(A.shape[0])
    for idx in rows.values():
        shift_y[idx[:-1].ravel()] = idx[1:].ravel()
    pred_const, G, H = prediction_maps(pb, layout)
    return QpStructure("sparse", sp.triu(P, format="csc"), sp.csc_matrix(A), q0, Gq, lo, Gl,
                       hi, Gu, u_cols, pb.u_scale.copy(), pred_const, G, H, shift_z, shift_y,
                       rows, layout, n_bound_rows=0, x_index=x_cols,
                       x_scale=pb.x_scale.copy(), n_eps=n_eps, row_scale=row_scale)
