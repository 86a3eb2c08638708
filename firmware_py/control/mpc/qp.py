"""The linear-MPC quadratic program, built once; each step only its vectors change.

A problem is a discrete model x_{k+1} = A x + B u + cd + Gamma c_extra (+ w_first at j = 0),
cost (4.8)/(4.17)/(5.1) sum_j x_j' Q x_j + (u_{j-1} - u_ref)' R (u_{j-1} - u_ref) + eps' P eps,
input bounds (4.9)/(4.18), input-rate bounds (4.10)/(4.19) and output bounds |C_y x_j| <= y_max
(4.11)/(4.20), hard or softened with a slack shared over the horizon (5.2).

The per-step data is the parameter vector theta = [x0, u_prev, u_ref, c_extra, w_first]; the
QP's vectors are affine in it: q = q0 + Gq theta, l = l0 + Gl theta, u = u0 + Gu theta. Both
forms (``qp_condensed``, ``qp_sparse``) produce a ``QpStructure``; backends only see P, A and
the vectors. Rows are normalised and variables scaled at set-up (the accuracy section).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import scipy.sparse as sp

from firmware_py.control.mpc.linear_models import DiscreteModel

__all__ = ["INF", "MpcProblem", "QpStructure", "ThetaLayout", "normalise_rows"]

INF = np.inf


@dataclass(frozen=True)
class MpcProblem:
    """What one MPC QP is, independent of its form (SI units, n in rpm)."""

    model: DiscreteModel
    horizon: int
    q_diag: np.ndarray              # (nx,) state weights Q
    r_diag: np.ndarray              # (nu,) input weights R (R' for two inputs)
    u_lo: np.ndarray                # (nu,) input bounds
    u_hi: np.ndarray
    du_max: np.ndarray              # (nu,) per-step input change limit, inf = none
    y_rows: np.ndarray              # (ny, nx) constrained outputs C_y
    y_max: np.ndarray               # (ny,) |C_y x_j| <= y_max
    y_mode: Literal["none", "hard", "soft"] = "none"
    soft_weight: float = 10.0       # P (5.1)
    regularization: float = 1e-8
    u_scale: np.ndarray | None = None   # QP variable = u / u_scale
    x_scale: np.ndarray | None = None   # sparse form: QP state = x / x_scale

    @property
    def nx(self) -> int:
        return self.model.Ad.shape[0]

    @property
    def nu(self) -> int:
        return self.model.Bd.shape[1]

    @property
    def ny(self) -> int:
        return 0 if self.y_mode == "none" else self.y_rows.shape[0]

    def __post_init__(self) -> None:
        if self.horizon < 1:
            raise ValueError(f"MPC: horizon must be >= 1, got {self.horizon}")
        if np.any(self.u_lo > self.u_hi):
            raise ValueError(f"MPC: input bounds lo {self.u_lo} > hi {self.u_hi}")
        if self.y_mode != "none" and np.any(self.y_max <= 0.0):
            raise ValueError(f"MPC: output bounds must be positive, got {self.y_max}")


@dataclass(frozen=True)
class ThetaLayout:
    """Slices of theta = [x0, u_prev, u_ref, c_extra, w_first]."""

    nx: int
    nu: int

    @property
    def size(self) -> int:
        return 3 * self.nx + 2 * self.nu

    def pack(self, x0: np.ndarray, u_prev: np.ndarray, u_ref: np.ndarray,
             c_extra: np.ndarray | None = None, w_first: np.ndarray | None = None) -> np.ndarray:
        zx = np.zeros(self.nx)
        return np.concatenate([x0, u_prev, u_ref, zx if c_extra is None else c_extra,
                               zx if w_first is None else w_first])

    def slices(self) -> dict[str, slice]:
        nx, nu = self.nx, self.nu
        return {"x0": slice(0, nx), "u_prev": slice(nx, nx + nu),
                "u_ref": slice(nx + nu, nx + 2 * nu),
                "c_extra": slice(nx + 2 * nu, 2 * nx + 2 * nu),
                "w_first": slice(2 * nx + 2 * nu, 3 * nx + 2 * nu)}


@dataclass
class QpStructure:
    """min 0.5 z'Pz + q'z s.t. l <= Az <= u, with the vectors affine in theta."""

    form: str
    P: sp.csc_matrix                 # upper triangle
    A: sp.csc_matrix
    q0: np.ndarray
    Gq: np.ndarray
    l0: np.ndarray
    Gl: np.ndarray
    u0: np.ndarray
    Gu: np.ndarray
    u_index: np.ndarray              # (N, nu) positions of the scaled inputs in z
    u_scale: np.ndarray              # (nu,)
    pred_const: np.ndarray           # rolled-out states X = c + G_theta theta + G_u U
    pred_theta: np.ndarray
    pred_u: np.ndarray
    shift_z: np.ndarray              # permutation: z of the next step from this one
    shift_y: np.ndarray              # same for the duals
    rows: dict[str, np.ndarray] = field(default_factory=dict)  # (N, k) row indices per group
    layout: ThetaLayout | None = None
    n_bound_rows: int = 0            # the first rows are identity bounds on z (DAQP uses it)
    x_index: np.ndarray | None = None  # sparse form: (N, nx) positions of the scaled states
    x_scale: np.ndarray | None = None
    n_eps: int = 0                   # soft-constraint slacks: the last entries of z
    row_scale: np.ndarray | None = None  # the factor each row was multiplied by

    @property
    def n_var(self) -> int:
        return self.P.shape[0]

    @property
    def n_con(self) -> int:
        return self.A.shape[0]

    def vectors(self, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q, l, u for one step."""
        return self.q0 + self.Gq @ theta, self.l0 + self.Gl @ theta, self.u0 + self.Gu @ theta

    def first_input(self, z: np.ndarray) -> np.ndarray:
        """u_0 of a solution, in physical units."""
        return z[self.u_index[0]] * self.u_scale

    def inputs(self, z: np.ndarray) -> np.ndarray:
        """The planned inputs (N, nu), physical units."""
        return z[self.u_index] * self.u_scale

    def predicted_states(self, z: np.ndarray, theta: np.ndarray) -> np.ndarray:
        """x_1 .. x_N (N, nx): the plan's inputs rolled out through the model."""
        return self.rollout(self.inputs(z), theta)

    def rollout(self, inputs: np.ndarray, theta: np.ndarray) -> np.ndarray:
        """States (N, nx) the model predicts for ``inputs`` (N, nu) from theta."""
        flat = self.pred_const + self.pred_theta @ theta + self.pred_u @ inputs.ravel()
        return flat.reshape(self.u_index.shape[0], -1)

    def z_from_inputs(self, inputs: np.ndarray, theta: np.ndarray) -> np.ndarray:
        """A primal point carrying the plan ``inputs`` (N, nu) (and, in the sparse form, the
        states it leads to): the warm start from a shifted plan."""
        z = np.zeros(self.n_var)
        z[self.u_index] = inputs / self.u_scale
        if self.x_index is not None and self.x_scale is not None:
            z[self.x_index] = self.rollout(inputs, theta) / self.x_scale
        return z


def normalise_rows(A: sp.csr_matrix, lo: np.ndarray, hi: np.ndarray, Gl: np.ndarray,
                   Gu: np.ndarray, n_main: int | None = None
                   ) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                              np.ndarray]:
    """Scale each row to unit infinity norm over its first ``n_main`` columns (the inputs; a
    slack column does not count), or over all columns where those are zero. Also returns the
    factor each row was multiplied by."""
    A = sp.csr_matrix(A)
    norms = np.asarray(abs(A).max(axis=1).todense()).ravel()
    if n_main is not None:
        main = np.asarray(abs(A[:, :n_main]).max(axis=1).todense()).ravel()
        norms = np.where(main > 0.0, main, norms)
    norms[norms == 0.0] = 1.0
    inv = 1.0 / norms
    D = sp.diags(inv)
    return (sp.csr_matrix(D @ A), lo * inv, hi * inv, Gl * inv[:, None], Gu * inv[:, None],
            inv)
