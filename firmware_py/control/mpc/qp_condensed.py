"""Condensed form (4.5)-(4.7): the inputs are the only variables, X = F x + H U (+ offsets).

Variables z = [U / u_scale, eps] (eps: one slack per constrained output, shared over the
horizon as in (5.2)). Rows: identity bounds on z first (input saturation (4.9), eps >= 0), then
input-rate rows (4.10), then output rows (4.11) or their softened pairs (5.2); every row scaled
to unit infinity norm.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import scipy.sparse as sp

from firmware_py.control.mpc.qp import INF, MpcProblem, QpStructure, ThetaLayout, normalise_rows

__all__ = ["build_condensed", "prediction_maps", "prediction_matrices", "rate_rows"]


def prediction_matrices(pb: MpcProblem) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                 np.ndarray]:
    """F (4.7), H (4.7), Fc (sum of A^i: a constant per-step term), Fw (A^(j-1): first step)."""
    A, B, N = pb.model.Ad, pb.model.Bd, pb.horizon
    nx, nu = pb.nx, pb.nu
    powers = [np.eye(nx)]
    for _ in range(N):
        powers.append(A @ powers[-1])
    F = np.vstack(powers[1:])
    H = np.zeros((N * nx, N * nu))
    AB = [p @ B for p in powers[:N]]
    for j in range(N):
        for i in range(j + 1):
            H[j * nx:(j + 1) * nx, i * nu:(i + 1) * nu] = AB[j - i]
    sums = np.cumsum(np.stack(powers[:N]), axis=0)
    Fc = sums.reshape(N * nx, nx)
    Fw = np.vstack(powers[:N])
    return F, H, Fc, Fw


def prediction_maps(pb: MpcProblem, layout: ThetaLayout) -> tuple[np.ndarray, np.ndarray,
                                                                  np.ndarray]:
    """X = const + G_theta theta + G_u U."""
    F, H, Fc, Fw = prediction_matrices(pb)
    s = layout.slices()
    G = np.zeros((F.shape[0], layout.size))
    G[:, s["x0"]] = F
    G[:, s["c_extra"]] = Fc @ pb.model.Gamma
    G[:, s["w_first"]] = Fw
    return Fc @ pb.model.cd, G, H


def rate_rows(pb: MpcProblem, layout: ThetaLayout, u_cols: np.ndarray, n_var: int
              ) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                         np.ndarray]:
    """(4.10): -du <= u_j - u_{j-1} <= du for inputs with a finite rate limit; u_{-1} = u_prev."""
    rated = [i for i in range(pb.nu) if np.isfinite(pb.du_max[i])]
    N, scale = pb.horizon, pb.u_scale
    rows, cols, vals, index = [], [], [], np.zeros((N, len(rated)), int)
    lo, hi = [], []
    Gl = np.zeros((N * len(rated), layout.size))
    s_prev = layout.slices()["u_prev"]
    r = 0
    for j in range(N):
        for k, i in enumerate(rated):
            rows += [r]
            cols += [u_cols[j, i]]
            vals += [scale[i]]
            if j > 0:
                rows += [r]
                cols += [u_cols[j - 1, i]]
                vals += [-scale[i]]
            else:
                Gl[r, s_prev.start + i] = 1.0
            lo.append(-pb.du_max[i])
            hi.append(pb.du_max[i])
            index[j, k] = r
            r += 1
    A = sp.csr_matrix((vals, (rows, cols)), shape=(r, n_var))
    return A, np.array(lo), np.array(hi), Gl, Gl.copy(), index


def _output_rows(pb: MpcProblem, pred_const: np.ndarray, G: np.ndarray, H: np.ndarray,
                 n_var: int, eps_col: int | None):
    """(4.11) hard rows, or the pairs (5.2) of a softened bound, on C_y x_j."""
    N, ny = pb.horizon, pb.ny
    Cbar = sp.kron(sp.eye(N), sp.csr_matrix(pb.y_rows)).toarray()
    Y_u = Cbar @ H * np.tile(pb.u_scale, N)[None, :]
    Y_c, Y_t = Cbar @ pred_const, Cbar @ G
    ymax = np.tile(pb.y_max, N)
    if pb.y_mode == "hard":
        A = np.zeros((N * ny, n_var))
        A[:, :N * pb.nu] = Y_u
        idx = np.arange(N * ny).reshape(N, ny)
        return A, -ymax - Y_c, ymax - Y_c, -Y_t, -Y_t, {"y": idx}
    # soft: y - eps <= ymax (upper rows), y + eps >= -ymax (lower rows)
    A = np.zeros((2 * N * ny, n_var))
    A[:N * ny, :N * pb.nu] = Y_u
    A[N * ny:, :N * pb.nu] = Y_u
    eps = np.tile(np.arange(ny), N)
    A[np.arange(N * ny), eps_col + eps] = -1.0
    A[N * ny + np.arange(N * ny), eps_col + eps] = 1.0
    lo = np.concatenate([np.full(N * ny, -INF), -ymax - Y_c])
    hi = np.concatenate([ymax - Y_c, np.full(N * ny, INF)])
    Gt = np.vstack([-Y_t, -Y_t])
    up = np.arange(N * ny).reshape(N, ny)
    return A, lo, hi, Gt, Gt.copy(), {"y_hi": up, "y_lo": up + N * ny}


def _cost(pb: MpcProblem, layout: ThetaLayout, pred_const, G, H, n_var):
    N, nu = pb.horizon, pb.nu
    su = np.tile(pb.u_scale, N)
    Qb = np.tile(pb.q_diag, N)
    Rb = np.tile(pb.r_diag + pb.regularization, N)
    HQ = H.T * Qb[None, :]
    P = np.zeros((n_var, n_var))
    P[:N * nu, :N * nu] = 2.0 * (HQ @ H + np.diag(Rb)) * np.outer(su, su)
    if pb.y_mode == "soft":
        k = N * nu
        P[k:, k:] = 2.0 * N * pb.soft_weight * np.eye(pb.ny)  # sum_j eps'P eps (5.1)
    q0 = np.zeros(n_var)
    q0[:N * nu] = 2.0 * (HQ @ pred_const) * su
    Gq = np.zeros((n_var, layout.size))
    Gq[:N * nu] = 2.0 * (HQ @ G) * su[:, None]
    s_ref = layout.slices()["u_ref"]
    for j in range(N):
        for i in range(nu):
            Gq[j * nu + i, s_ref.start + i] -= 2.0 * Rb[j * nu + i] * su[j * nu + i]
    return P, q0, Gq


def _shift_perms(pb: MpcProblem, n_var: int, rows: dict[str, np.ndarray], n_con: int,
                 u_cols: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    shift_z = np.arange(n_var)
    shift_z[u_cols[:-1].ravel()] = u_cols[1:].ravel()
    shift_y = np.arange(n_con)
    for idx in rows.values():
        if idx.shape[0] == pb.horizon and idx.size:
            shift_y[idx[:-1].ravel()] = idx[1:].ravel()
    return shift_z, shift_y


def build_condensed(pb: MpcProblem) -> QpStructure:
    """The condensed QP of ``pb``, rows normalised."""
    layout = ThetaLayout(pb.nx, pb.nu)
    pb = _with_scale(pb)
    N, nu = pb.horizon, pb.nu
    n_eps = pb.ny if pb.y_mode == "soft" else 0
    n_var = N * nu + n_eps
    u_cols = np.arange(N * nu).reshape(N, nu)
    pred_const, G, H = prediction_maps(pb, layout)
    P, q0, Gq = _cost(pb, layout, pred_const, G, H, n_var)
    # identity bounds on z: saturation (4.9), eps >= 0
    lo_b = np.concatenate([np.tile(pb.u_lo / pb.u_scale, N), np.zeros(n_eps)])
    hi_b = np.concatenate([np.tile(pb.u_hi / pb.u_scale, N), np.full(n_eps, INF)])
    zero = np.zeros((n_var, layout.size))
    blocks = [(sp.eye(n_var, format="csr"), lo_b, hi_b, zero, zero)]
    rows: dict[str, np.ndarray] = {"u_bound": u_cols.copy()}
    A_r, lo_r, hi_r, Gl_r, Gu_r, idx_r = rate_rows(pb, layout, u_cols, n_var)
    blocks.append((A_r, lo_r, hi_r, Gl_r, Gu_r))
    rows["u_rate"] = idx_r + n_var
    if pb.y_mode != "none":
        A_y, lo_y, hi_y, Gl_y, Gu_y, idx_y = _output_rows(pb, pred_const, G, H, n_var,
                                                          N * nu if n_eps else None)
        offset = n_var + A_r.shape[0]
        blocks.append((sp.csr_matrix(A_y), lo_y, hi_y, Gl_y, Gu_y))
        rows.update({k: v + offset for k, v in idx_y.items()})
    A = sp.vstack([b[0] for b in blocks], format="csr")
    lo, hi = np.concatenate([b[1] for b in blocks]), np.concatenate([b[2] for b in blocks])
    Gl, Gu = np.vstack([b[3] for b in blocks]), np.vstack([b[4] for b in blocks])
    A, lo, hi, Gl, Gu, row_scale = normalise_rows(A, lo, hi, Gl, Gu, N * nu)
    shift_z, shift_y = _shift_perms(pb, n_var, rows, A.shape[0], u_cols)
    return QpStructure("condensed", sp.triu(sp.csc_matrix(P), format="csc"),
                       sp.csc_matrix(A), q0, Gq, lo, Gl, hi, Gu, u_cols, pb.u_scale.copy(),
                       pred_const, G, H, shift_z, shift_y, rows, layout, n_bound_rows=n_var,
                       n_eps=n_eps, row_scale=row_scale)


def _with_scale(pb: MpcProblem) -> MpcProblem:
    return pb if pb.u_scale is not None else replace(pb, u_scale=np.ones(pb.nu))
