"""Disturbance-compensating MPC for heading control (Ch. 6), with standard MPC (6.2)-(6.6) and
TV-MPC (6.25)-(6.29) for comparison, on the Nomoto model (6.31)-(6.33).

State x = (r, psi - psi_d), input delta. Every step:

- (6.7)  w_hat(k-1) = x(k) - A x(k-1) - B u(k-1), with u(k-1) the command applied;
- standard: the nominal QP (6.2)-(6.5); TV-MPC: w_hat enters the first prediction (6.26);
- DC-MPC: Delta u* from (6.9)-(6.11), the QP (6.12)-(6.16) with the first input's bounds
  shifted by Delta u* (6.15), and u(k) = u*(k|k) + Delta u* (6.17).

The printed (6.10), C B Delta u <= -C w_hat - E, cannot hold for E > 0 when C has both rows
(r <= r_max and -r <= r_max): it asks C B Delta u + C w_hat to be <= -E on both sides. What the
proof (6.21)-(6.24) needs is C x*(k+1|k) + (C B Delta u* + C w_hat) + E <= D, so here (6.9)
minimises the residual C B Delta u + C w_hat within the input bounds (6.11) and the first-step
constraint (6.14, j = 0) is tightened by E plus that residual. With E = 0 and an exact
compensation this is the printed scheme. When the QP is infeasible the yaw-rate rows of the
first 1, 3, then all steps are dropped for that step (as Remark 5.1), counted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from scipy.linalg import expm
from scipy.optimize import lsq_linear

from firmware_py.control.base import FollowerInput, FollowerOutput
from firmware_py.control.mpc.backends import QpSolution, make_backend
from firmware_py.control.mpc.linear_models import DiscreteModel
from firmware_py.control.mpc.params import SolverParams
from firmware_py.control.mpc.qp import INF, MpcProblem
from firmware_py.control.mpc.qp_condensed import build_condensed
from hal.params import load_toml, param

__all__ = ["DcMpcHeading", "DcMpcParams", "DcMpcStatus", "load_dcmpc_params", "nomoto_model"]


@dataclass(frozen=True, slots=True)
class DcMpcParams:
    """Heading MPC on the Nomoto model (6.31)-(6.33); seed values as defaults."""

    scheme: Literal["standard", "tv", "dc"] = param("dc", "-", None,
                                                   "standard (6.2), TV-MPC (6.25), DC-MPC")
    ts_s: float = param(1.0, "s", (0.01, 20.0), "sampling time T_s")
    horizon: int = param(20, "-", (1, 500), "prediction horizon N_p")
    a_1ps: float = param(-0.1068, "1/s", (-10.0, 10.0), "Nomoto r_dot = a r + b delta (6.32)")
    b_1ps2: float = param(0.0026, "1/s^2", (-1.0, 1.0), "Nomoto rudder gain b (6.32)")
    q_r: float = param(1000.0, "s^2/rad^2", (0.0, 1e9), "Q = diag(q_r, q_psi) (Sec. 6.4.2)")
    q_psi: float = param(300.0, "1/rad^2", (0.0, 1e9), "heading-error weight")
    r_weight: float = param(1.0, "1/rad^2", (1e-9, 1e9), "R on delta")
    r_max_radps: float = param(0.006, "rad/s", (1e-6, 1.0), "yaw-rate limit D (6.33)")
    delta_max_rad: float = param(math.radians(35.0), "rad", (0.0, math.radians(45.0)),
                                 "rudder limit T (6.33)", edge="deg")
    e_bound_radps: float = param(0.0, "rad/s", (0.0, 1.0),
                                 "E = max(C eps) (6.10): 0 constant, 3e-4 sinusoidal")
    solver: SolverParams = field(default_factory=SolverParams)

    def __post_init__(self) -> None:
        if self.e_bound_radps >= self.r_max_radps:
            raise ValueError("e_bound_radps must be smaller than r_max_radps")


@dataclass(frozen=True, slots=True)
class DcMpcStatus:
    t_s: float
    scheme: str
    w_hat_r: float          # (6.7), yaw-rate component
    w_hat_psi: float
    delta_u_rad: float      # Delta u* (6.9)
    residual_radps: float   # C B Delta u* + C w_hat, upper row
    solver_status: str
    iterations: int
    solve_time_s: float
    steps: int
    infeasible: int
    relaxed: int
    compensation_clipped: int


def load_dcmpc_params(path) -> DcMpcParams:
    """Read ``[dcmpc]`` (with ``[dcmpc.solver]``) strictly."""
    return load_toml(DcMpcParams, path, "dcmpc")


def nomoto_model(p: DcMpcParams) -> DiscreteModel:
    """ZOH of (6.31)-(6.32), x = (r, psi)."""
    Ac = np.array([[p.a_1ps, 0.0], [1.0, 0.0]])
    Bc = np.array([[p.b_1ps2], [0.0]])
    aug = np.zeros((3, 3))
    aug[:2, :2], aug[:2, 2:] = Ac, Bc
    phi = expm(aug * p.ts_s)
    aug_g = np.zeros((4, 4))
    aug_g[:2, :2], aug_g[:2, 2:] = Ac, np.eye(2)
    gamma = expm(aug_g * p.ts_s)[:2, 2:]
    return DiscreteModel("nomoto", phi[:2, :2], phi[:2, 2:], np.zeros(2), gamma, p.ts_s, 0.0)


class DcMpcHeading:
    """A heading controller as a ``PathFollower``: it uses psi_tilde = psi - psi_d and r."""

    def __init__(self, params: DcMpcParams, name: str | None = None) -> None:
        self.params = params
        self.name = name or f"{params.scheme}-mpc"
        self.period_s = params.ts_s
        self.model = nomoto_model(params)
        pb = MpcProblem(
            model=self.model, horizon=params.horizon,
            q_diag=np.array([params.q_r, params.q_psi]), r_diag=np.array([params.r_weight]),
            u_lo=np.array([-params.delta_max_rad]), u_hi=np.array([params.delta_max_rad]),
            du_max=np.array([INF]), y_rows=np.array([[1.0, 0.0]]),
            y_max=np.array([params.r_max_radps]), y_mode="hard", regularization=0.0,
            u_scale=np.array([max(params.delta_max_rad, 1e-3)]))
        self.qp = build_condensed(pb)
        self.backend = make_backend(self.qp, params.solver)
        self._CB = np.array([[1.0], [-1.0]]) @ self.model.Bd[:1]  # C B with C = [1 0; -1 0]
        self.reset()

    def reset(self) -> None:
        self._x_prev: np.ndarray | None = None
        self._u_prev = 0.0
        self._counts = dict.fromkeys(("steps", "infeasible", "relaxed", "clipped"), 0)
        self._status = DcMpcStatus(0.0, self.params.scheme, 0.0, 0.0, 0.0, 0.0, "not run", 0,
                                   0.0, 0, 0, 0, 0)

    def status(self) -> DcMpcStatus:
        return self._status

    def compensation(self, w_hat: np.ndarray) -> tuple[float, float]:
        """(6.9)-(6.11): Delta u* minimising |C B Delta u + C w_hat| with |Delta u| <= T."""
        lim = self.params.delta_max_rad
        cw = np.array([w_hat[0], -w_hat[0]])
        sol = lsq_linear(self._CB, -cw, bounds=(-lim, lim)) if lim > 0 else None
        du = 0.0 if sol is None else float(sol.x[0])
        if abs(du) >= lim - 1e-12 and lim > 0:
            self._counts["clipped"] += 1
        return du, float(self._CB[0, 0] * du + w_hat[0])

    def step(self, inp: FollowerInput) -> FollowerOutput:
        p, c, qp = self.params, self._counts, self.qp
        c["steps"] += 1
        x = np.array([inp.r_radps, inp.psi_tilde_rad])
        if not np.all(np.isfinite(x)):
            return self._finish(inp.t_s, 0.0, np.zeros(2), 0.0, 0.0, None)
        w_hat = np.zeros(2) if self._x_prev is None else \
            x - self.model.Ad @ self._x_prev - self.model.Bd[:, 0] * self._u_prev  # (6.7)
        du, resid = self.compensation(w_hat) if p.scheme == "dc" else (0.0, 0.0)
        w_first = w_hat if p.scheme == "tv" else None                          # (6.26)
        theta = qp.layout.pack(x, np.zeros(1), np.zeros(1), None, w_first)
        q, lo, hi = qp.vectors(theta)
        if p.scheme == "dc":
            self._dc_bounds(lo, hi, du, resid)
        sol = self.backend.solve(q, lo, hi, None, None)
        if not sol.ok:
            c["infeasible"] += 1
            sol = self._relaxed(q, lo, hi)
            c["relaxed"] += int(sol.ok)
        u_star = float(qp.first_input(sol.z)[0]) if sol.ok else 0.0
        u = float(np.clip(u_star + du, -p.delta_max_rad, p.delta_max_rad))       # (6.17)
        self._x_prev = x
        return self._finish(inp.t_s, u, w_hat, du, resid, sol)

    def _relaxed(self, q: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> QpSolution:
        """Yaw-rate rows of the first k steps dropped, k = 1, 3, then all (as Remark 5.1)."""
        rows = self.qp.rows["y"]
        sol = None
        for k in sorted({1, min(3, rows.shape[0]), rows.shape[0]}):
            lo_k, hi_k = lo.copy(), hi.copy()
            lo_k[rows[:k].ravel()], hi_k[rows[:k].ravel()] = -INF, INF
            sol = self.backend.solve(q, lo_k, hi_k, None, None)
            if sol.ok:
                break
        assert sol is not None
        return sol

    def _dc_bounds(self, lo: np.ndarray, hi: np.ndarray, du: float, resid: float) -> None:
        """(6.15) first input in [lo - du, hi - du]; (6.14) at j = 0 tightened by E + resid."""
        qp, E = self.qp, self.params.e_bound_radps
        r0 = qp.rows["u_bound"][0, 0]
        shift = du / qp.u_scale[0] * qp.row_scale[r0]
        lo[r0] -= shift
        hi[r0] -= shift
        y0 = qp.rows["y"][0, 0]
        s = qp.row_scale[y0]
        hi[y0] -= (E + resid) * s     # r_1 + resid + E <= r_max
        lo[y0] += (E - resid) * s     # -(r_1 + resid) + E <= r_max

    def _finish(self, t_s: float, u: float, w_hat: np.ndarray, du: float, resid: float,
                sol: QpSolution | None) -> FollowerOutput:
        c = self._counts
        self._u_prev = u
        self._status = DcMpcStatus(
            t_s, self.params.scheme, float(w_hat[0]), float(w_hat[1]), du, resid,
            "not solved" if sol is None else sol.status, 0 if sol is None else sol.iterations,
            0.0 if sol is None else sol.solve_time_s, c["steps"], c["infeasible"],
            c["relaxed"], c["clipped"])
        return FollowerOutput(u)
