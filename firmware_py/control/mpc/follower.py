"""The MPC path follower (Sec. 4.2 one input, Sec. 4.3 two inputs, Ch. 5 soft/tightened roll).

Per step: measure x = (e, psi_tilde, v, r, p, phi), pick the model (one, or (4.15)), update the
QP vectors, warm-start from the shifted plan, solve, and check the status. When the solver does
not report "solved" the step falls back, in this order, each use counted in ``status()``:

1. hard roll rows dropped and the QP solved again (Remark 5.1), when ``relax_infeasible``;
2. the previous plan, shifted by the steps since it was made (``shifted_plan_max_steps``);
3. the injected fallback follower (FDBS), reset when it takes over;
4. rudder centred (HOLD's command), propeller at its nominal speed.

Every command leaves saturated and rate-limited like (4.9)-(4.10), non-finite values replaced.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from firmware_py.control.base import FollowerInput, FollowerOutput, PathFollower
from firmware_py.control.mpc.backends import QpBackend, QpSolution, make_backend
from firmware_py.control.mpc.linear_models import select_model
from firmware_py.control.mpc.params import MpcConfig
from firmware_py.control.mpc.problem import build_qps
from firmware_py.control.mpc.qp import INF, QpStructure

__all__ = ["MpcPathFollower", "MpcStatus"]


@dataclass(frozen=True, slots=True)
class MpcStatus:
    """The last step and the running counters (for logging)."""

    t_s: float
    source: str                 # mpc | mpc-relaxed | shifted-plan | fdbs | centred
    model: str
    solver_status: str
    iterations: int
    solve_time_s: float
    delta_c_rad: float
    n_c_rpm: float
    slack_rad: float            # soft roll slack of the last solution
    predicted_roll_max_rad: float
    steps: int
    solved: int
    infeasible: int             # steps whose first QP was not solved (Remark 5.1 counted)
    relaxed: int
    fallback_shifted: int
    fallback_fdbs: int
    fallback_centred: int
    model_switches: int
    iterations_max: int
    solve_time_max_s: float

    @property
    def fallback_level(self) -> int:
        """Index in ``FALLBACK_LEVELS`` (control/base.py) of the stage that made the command."""
        return _LEVEL.get(self.source, 0)


_LEVEL = {"mpc": 0, "mpc-relaxed": 1, "shifted-plan": 2, "fdbs": 3, "centred": 4}


class MpcPathFollower:
    """A ``PathFollower`` solving the roll-constrained MPC each ``ts_s``."""

    def __init__(self, config: MpcConfig, fallback: PathFollower | None = None) -> None:
        p = config.params
        if fallback is not None and abs(fallback.period_s - p.ts_s) > 1e-9:
            raise ValueError(f"MPC: the fallback follower '{fallback.name}' runs every "
                             f"{fallback.period_s} s; it must run at the MPC period {p.ts_s} s")
        self.config, self.params, self.fallback = config, p, fallback
        self.name = "mpc-2in" if p.n_inputs == 2 else "mpc-1in"
        self.period_s = p.ts_s
        self.qps: dict[str, QpStructure] = build_qps(config)
        codegen_dir = config.resolve(p.solver.codegen_dir) if p.solver.backend == \
            "osqp-codegen" else None
        self.backends: dict[str, QpBackend] = {
            name: make_backend(qp, p.solver, codegen_dir=Path(codegen_dir) if codegen_dir
                               else None, key=name) for name, qp in self.qps.items()}
        self._u_lo = np.array([-p.delta_max_rad, p.n_min_rpm][:p.n_inputs])
        self._u_hi = np.array([p.delta_max_rad, p.n_max_rpm][:p.n_inputs])
        self._du = np.array([p.delta_rate_max_radps * p.ts_s, INF][:p.n_inputs])
        self._u_ref = np.array([0.0, p.n_ref_rpm][:p.n_inputs])
        self._nx = next(iter(self.qps.values())).layout.nx
        self.reset()

    def __reduce__(self) -> tuple[type, tuple[MpcConfig, PathFollower | None]]:
        """Pickle as (config, fallback): the solver is set up again where it is unpickled
        (the onboard loop hands its follower to a worker process this way)."""
        return (type(self), (self.config, self.fallback))

    # -- the PathFollower interface ---------------------------------------------------------
    def reset(self) -> None:
        self._u_prev: np.ndarray | None = None
        self._plan: np.ndarray | None = None
        self._plan_age = 0
        self._z: np.ndarray | None = None
        self._y: np.ndarray | None = None
        self._model = next(iter(self.qps))
        self._in_fdbs = False
        self._relaxed_steps = 0
        self._delta_est = 0.0
        self.last_theta: np.ndarray | None = None
        self.last_solution: QpSolution | None = None
        self._counts = dict.fromkeys(("steps", "solved", "infeasible", "relaxed", "shifted",
                                      "fdbs", "centred", "switches", "iter_max"), 0)
        self._time_max = 0.0
        self._status = MpcStatus(0.0, "none", self._model, "not run", 0, 0.0, 0.0,
                                 self.params.n_ref_rpm, 0.0, 0.0, *([0] * 9), 0.0)
        if self.fallback is not None:
            self.fallback.reset()

    def step(self, inp: FollowerInput) -> FollowerOutput:
        c = self._counts
        c["steps"] += 1
        u_prev = self._previous_input(inp)
        x0 = np.array([inp.e_m, inp.psi_tilde_rad, inp.v_mps, inp.r_radps, inp.p_radps,
                       inp.phi_rad, self._rudder_angle(inp, u_prev)][:self._nx])
        model = self._pick_model(inp.r_radps)
        sol, source = None, "mpc"
        if np.all(np.isfinite(x0)) and math.isfinite(inp.u_mps):
            c_extra = np.zeros(self._nx)
            if math.isfinite(inp.kappa_1pm):  # psi_tilde_dot = r - kappa u on a curved path
                c_extra[1] = -inp.kappa_1pm * inp.u_mps
            theta = self.qps[model].layout.pack(x0, u_prev, self._u_ref, c_extra)
            self.last_theta = theta
            sol, source = self._solve(model, theta)
        if sol is not None:
            u_cmd = self.qps[model].first_input(sol.z)
            self._plan, self._plan_age = self.qps[model].inputs(sol.z), 0
            self._in_fdbs = False
        else:
            u_cmd, source = self._fallback(inp, u_prev)
        u_cmd = self._sanitise(u_cmd, u_prev)
        self._u_prev = u_cmd
        self._record(inp.t_s, source, model, sol, u_cmd)
        n_c = float(u_cmd[1]) if self.params.n_inputs == 2 else None
        return FollowerOutput(float(u_cmd[0]), n_c)

    def status(self) -> MpcStatus:
        return self._status

    # -- internals --------------------------------------------------------------------------
    def _previous_input(self, inp: FollowerInput) -> np.ndarray:
        if self._u_prev is not None:
            return self._u_prev
        delta = inp.delta_rad if math.isfinite(inp.delta_rad) else 0.0
        n = inp.n_rpm if math.isfinite(inp.n_rpm) else self.params.n_ref_rpm
        return np.clip(np.array([delta, n][:self.params.n_inputs]), self._u_lo, self._u_hi)

    def _rudder_angle(self, inp: FollowerInput, u_prev: np.ndarray) -> float:
        """The measured rudder angle, or where the lag (2.17) has taken the last command."""
        if math.isfinite(inp.delta_rad):
            self._delta_est = inp.delta_rad
        else:
            lag = self.params.rudder_lag_s
            a = math.exp(-self.params.ts_s / lag) if lag > 0.0 else 0.0
            self._delta_est = a * self._delta_est + (1.0 - a) * float(u_prev[0])
        return self._delta_est

    def _pick_model(self, r_radps: float) -> str:
        if len(self.qps) == 1 or not math.isfinite(r_radps):
            return self._model
        model = select_model(r_radps, self.config.models, self.params.model_rule)
        if model != self._model:
            self._counts["switches"] += 1
            self._model = model
        return model

    def _warm(self, qp: QpStructure, theta: np.ndarray):
        """(z0, y0): the previous plan shifted by one step (its last move repeated)."""
        if self.params.solver.warm_start != "shifted" or self._plan is None:
            return None, None
        z0 = qp.z_from_inputs(np.vstack([self._plan[1:], self._plan[-1:]]), theta)
        if qp.n_eps and self._z is not None and self._z.size == z0.size:
            z0[-qp.n_eps:] = self._z[-qp.n_eps:]
        y0 = self._y[qp.shift_y] if self._y is not None and self._y.size == qp.n_con else None
        return z0, y0

    def _solve(self, model: str, theta: np.ndarray) -> tuple[QpSolution | None, str]:
        qp, backend = self.qps[model], self.backends[model]
        q, lo, hi = qp.vectors(theta)
        z0, y0 = self._warm(qp, theta)
        sol = self._safe_solve(backend, q, lo, hi, z0, y0)
        source = "mpc"
        if not sol.ok:
            self._counts["infeasible"] += 1
            rows = qp.rows.get("y")
            if self.params.roll_constraint == "hard" and self.params.relax_infeasible \
                    and rows is not None:
                sol, source = self._relaxed(qp, backend, q, lo, hi, rows, z0)
        self.last_solution = sol
        if not sol.ok:
            return None, source
        self._counts["solved"] += 1
        self._z, self._y = sol.z, sol.y
        return sol, source

    def _relaxed(self, qp: QpStructure, backend: QpBackend, q: np.ndarray, lo: np.ndarray,
                 hi: np.ndarray, rows: np.ndarray, z0: np.ndarray | None
                 ) -> tuple[QpSolution, str]:
        """Remark 5.1: drop the hard roll rows of the first k steps, for each k of
        ``relax_first_steps`` in turn (k >= N_p drops them all: the seed's literal remedy)."""
        N = rows.shape[0]
        sol: QpSolution | None = None
        for k in sorted({min(k, N) for k in self.params.relax_first_steps}):
            lo_k, hi_k = lo.copy(), hi.copy()
            lo_k[rows[:k].ravel()], hi_k[rows[:k].ravel()] = -INF, INF
            sol = self._safe_solve(backend, q, lo_k, hi_k, z0, None)
            if sol.ok:
                self._counts["relaxed"] += 1
                self._relaxed_steps = k
                return sol, "mpc-relaxed"
        assert sol is not None
        return sol, "mpc-relaxed"

    def _safe_solve(self, backend: QpBackend, q: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                    z0: np.ndarray | None, y0: np.ndarray | None) -> QpSolution:
        """A solve that cannot raise: a solver error is a failed solve (-> the fallback chain)."""
        try:
            sol = backend.solve(q, lo, hi, z0, y0)
        except Exception as exc:  # a solver must never take the follower down
            empty = np.zeros(0)
            sol = QpSolution(False, f"error: {type(exc).__name__}: {exc}"[:120], empty, None,
                             0, 0.0)
        self._note_solve(sol)
        return sol

    def _note_solve(self, sol: QpSolution) -> None:
        self._counts["iter_max"] = max(self._counts["iter_max"], sol.iterations)
        self._time_max = max(self._time_max, sol.solve_time_s)

    def _fallback(self, inp: FollowerInput, u_prev: np.ndarray) -> tuple[np.ndarray, str]:
        p, c = self.params, self._counts
        if self._plan is not None:
            self._plan_age += 1
            if self._plan_age <= p.shifted_plan_max_steps and self._plan_age < len(self._plan):
                c["shifted"] += 1
                return self._plan[self._plan_age].copy(), "shifted-plan"
        if self.fallback is not None:
            if not self._in_fdbs:
                self.fallback.reset()
                self._in_fdbs = True
            try:
                out = self.fallback.step(inp)
            except Exception:  # a failing fallback: the last stage needs no computation
                out = None
            if out is not None:
                c["fdbs"] += 1
                return np.array([out.delta_c_rad, p.n_ref_rpm][:p.n_inputs]), "fdbs"
        c["centred"] += 1
        return np.array([0.0, p.n_ref_rpm][:p.n_inputs]), "centred"

    def _sanitise(self, u_cmd: np.ndarray, u_prev: np.ndarray) -> np.ndarray:
        """Non-finite -> centred/nominal; then (4.9) saturation and (4.10) rate limit."""
        safe = np.array([0.0, self.params.n_ref_rpm][:self.params.n_inputs])
        u = np.where(np.isfinite(u_cmd), u_cmd, safe)
        u = np.clip(u, u_prev - self._du, u_prev + self._du)
        return np.clip(u, self._u_lo, self._u_hi)

    def _record(self, t_s: float, source: str, model: str, sol: QpSolution | None,
                u_cmd: np.ndarray) -> None:
        c, qp = self._counts, self.qps[model]
        slack, roll_max = 0.0, math.nan
        last = self.last_solution
        if sol is not None and self.last_theta is not None:
            if qp.n_eps:
                slack = float(np.max(sol.z[-qp.n_eps:]))
            roll_max = float(np.max(np.abs(qp.predicted_states(sol.z, self.last_theta)[:, 5])))
        self._status = MpcStatus(
            t_s, source, model, "not solved" if last is None else last.status,
            0 if last is None else last.iterations, 0.0 if last is None else last.solve_time_s,
            float(u_cmd[0]), float(u_cmd[1]) if len(u_cmd) > 1 else self.params.n_ref_rpm,
            slack, roll_max, c["steps"], c["solved"], c["infeasible"], c["relaxed"],
            c["shifted"], c["fdbs"], c["centred"], c["switches"], c["iter_max"],
            self._time_max)
