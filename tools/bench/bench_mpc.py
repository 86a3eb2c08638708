"""MPC solve time per step over a closed-loop run, every backend in the same run.

One input with N_p = 40, 60, 160 and two inputs with N_p = 60, hard 5 deg roll bound, on the
nonlinear S175 (the Ch. 4 scenario: 7 m/s, e0 = 200 m, 300 s, 151 steps). Per step: the wall
time of all QP solves of that step (relaxations included). Backends: OSQP condensed and sparse,
DAQP, the generated OSQP C code (built into codegen_build/bench/, reused while its fingerprint
matches), and a plain cvxpy formulation rebuilt and solved each step (every 5th step, same
states) as the research-prototype baseline. The seed's 0.6 s / 0.9 s (P4 2.4 GHz, MATLAB) are
printed beside ours. The figures are noisy on a shared machine.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from firmware_py.control.mpc.backends import QpSolution, osqp_settings, qp_fingerprint
from firmware_py.control.mpc.follower import MpcPathFollower
from firmware_py.control.mpc.problem import build_problems
from firmware_py.control.mpc.qp import MpcProblem
from tools.bench.core import Result
from tools.experiments.exp_mpc_common import CONFIG, Recorder, mpc_config, run_mpc

__all__ = ["run"]

ROOT = Path(__file__).resolve().parents[2]
CASES = {"1-input Np=40": ("mpc", 40), "1-input Np=60": ("mpc", 60),
         "1-input Np=160": ("mpc", 160), "2-input Np=60": ("mpc_two_input", 60)}
ONLY = None  # e.g. {"1-input Np=60"} while tuning
SEED_MS = {"1-input Np=60": 600.0, "2-input Np=60": 900.0}
ROLL = {"roll_constraint": "hard", "roll_max_deg": 5.0}


class TimedBackend:
    """Adds the wall time of every solve to the current step's total."""

    def __init__(self, inner, clock: list[float]) -> None:
        self.inner, self.clock, self.name = inner, clock, inner.name

    def solve(self, q, l, u, z0, y0) -> QpSolution:
        t0 = time.perf_counter()
        sol = self.inner.solve(q, l, u, z0, y0)
        self.clock[-1] += time.perf_counter() - t0
        return sol


class StepClock(Recorder):
    """Opens a new per-step total before each step; keeps each step's (model, theta)."""

    def __init__(self, inner: MpcPathFollower, clock: list[float]) -> None:
        super().__init__(inner)
        self.clock, self.thetas = clock, []

    def step(self, inp):
        self.clock.append(0.0)
        out = super().step(inp)
        st = self.inner.status()
        if self.inner.last_theta is not None and st.source == "mpc":
            self.thetas.append((st.model, self.inner.last_theta.copy(), out.delta_c_rad))
        return out


def _codegen_dir(profile: str, horizon: int, backend_cfg) -> Path:
    from firmware_py.control.mpc.problem import build_qps
    from tools.codegen.mpc_codegen import generate_mpc

    out = ROOT / "codegen_build" / "bench" / f"{profile}_np{horizon}"
    manifest = out / "manifest.json"
    want = {k: qp_fingerprint(q) for k, q in build_qps(backend_cfg).items()}
    if manifest.is_file():
        data = json.loads(manifest.read_text())
        have = {k: v["fingerprint"] for k, v in data["qps"].items()}
        if have == want and data["settings"] == osqp_settings(backend_cfg.params.solver):
            return out
    cfg_path = out / "bench_mpc.toml"
    out.mkdir(parents=True, exist_ok=True)
    text = (CONFIG / f"{profile}.toml").read_text()
    text = text.replace(f'"{backend_cfg.params.linear_models_file}"',
                        f'"{CONFIG / backend_cfg.params.linear_models_file}"')
    text = text.replace("horizon = 60", f"horizon = {horizon}")
    text = text.replace('roll_constraint = "none"', 'roll_constraint = "hard"')
    text = text.replace("time_limit_s = 0.05", "time_limit_s = 0.0")
    cfg_path.write_text(text)
    generate_mpc(cfg_path, out)
    return out


def _timed_run(profile: str, horizon: int, backend: str, form: str = "condensed"):
    solver = {"backend": backend, "formulation": form, "time_limit_s": 0.0}
    if backend == "osqp-codegen":
        ref = mpc_config(profile, horizon=horizon, solver=solver, **ROLL)
        solver["codegen_dir"] = str(_codegen_dir(profile, horizon, ref))
    cfg = mpc_config(profile, horizon=horizon, solver=solver, **ROLL)
    clock: list[float] = []
    follower = MpcPathFollower(cfg)
    for name in follower.backends:
        follower.backends[name] = TimedBackend(follower.backends[name], clock)
    stepper = StepClock(follower, clock)
    rec, _ = run_mpc(f"{backend}-{form}", cfg, follower=stepper)
    return np.array(clock) * 1e3, rec, stepper.thetas, cfg


def _cvxpy_step_ms(pb: MpcProblem, theta: np.ndarray) -> float:
    """Formulate (4.8)-(4.11) in cvxpy from scratch and solve it: the prototype's way."""
    import cvxpy as cp

    N, nx, nu = pb.horizon, pb.nx, pb.nu
    m = pb.model
    x0, u_prev, u_ref = theta[:nx], theta[nx:nx + nu], theta[nx + nu:nx + 2 * nu]
    t0 = time.perf_counter()
    X, U = cp.Variable((N, nx)), cp.Variable((N, nu))
    cons, cost, prev, xk = [], 0, u_prev, x0
    for j in range(N):
        xn = m.Ad @ xk + m.Bd @ U[j] + m.cd
        cons += [X[j] == xn, U[j] >= pb.u_lo, U[j] <= pb.u_hi]
        rated = np.isfinite(pb.du_max)
        if rated.any():
            cons += [cp.abs(U[j][rated] - prev[rated]) <= pb.du_max[rated]]
        if pb.y_mode == "hard":
            cons += [cp.abs(pb.y_rows @ X[j]) <= pb.y_max]
        cost += cp.sum(cp.multiply(pb.q_diag, cp.square(X[j]))) \
            + cp.sum(cp.multiply(pb.r_diag + pb.regularization, cp.square(U[j] - u_ref)))
        prev, xk = U[j], X[j]
    cp.Problem(cp.Minimize(cost), cons).solve()
    return (time.perf_counter() - t0) * 1e3


def _pct(ms: np.ndarray) -> tuple[float, float, float]:
    return float(np.median(ms)), float(np.percentile(ms, 99)), float(np.max(ms))


def _first_move_error_deg(cfg, thetas) -> float:
    """Largest |first rudder move - DAQP's| over the run's solved steps (same QPs)."""
    from firmware_py.control.mpc.backends import DaqpBackend
    from firmware_py.control.mpc.qp_condensed import build_condensed

    qps = {k: build_condensed(pb) for k, pb in build_problems(cfg).items()}
    refs = {k: DaqpBackend(q, cfg.params.solver) for k, q in qps.items()}
    worst = 0.0
    for model, theta, delta in thetas:
        r = refs[model].solve(*qps[model].vectors(theta), None, None)
        if r.ok:
            worst = max(worst, abs(delta - qps[model].first_input(r.z)[0]))
    return float(np.degrees(worst))


def _case(label: str, profile: str, horizon: int) -> list[Result]:
    out: list[Result] = []
    ms_osqp, rec, thetas, cfg = _timed_run(profile, horizon, "osqp")
    pbs = build_problems(cfg)
    cvx = np.array([_cvxpy_step_ms(pbs[m], th) for m, th, _ in thetas[::5]])
    cvx_p50 = float(np.median(cvx))
    p50, p99, mx = _pct(ms_osqp)
    one60 = label == "1-input Np=60"
    out.append(Result(f"{label} OSQP p50", p50, cvx_p50, "ms", "cvxpy rebuilt per step p50",
                      "<= 1 ms, >= 100x cvxpy" if one60 else "",
                      (p50 <= 1.0 and cvx_p50 / p50 >= 100) if one60 else None))
    out.append(Result(f"{label} OSQP p99", p99, cvx_p50, "ms", "cvxpy p50",
                      "<= 5 ms" if one60 else "", p99 <= 5.0 if one60 else None))
    out.append(Result(f"{label} OSQP max", mx, cvx_p50, "ms", "cvxpy p50"))
    accuracy = {"osqp condensed": _first_move_error_deg(cfg, thetas)}
    for backend, form in (("osqp", "sparse"), ("daqp", "condensed"),
                          ("osqp-codegen", "condensed")):
        ms, _, th, cfg_b = _timed_run(profile, horizon, backend, form)
        b50, b99, bmx = _pct(ms)
        accuracy[f"{backend} {form}"] = _first_move_error_deg(cfg_b, th)
        out.append(Result(f"{label} {backend} {form} p50", b50, p50, "ms",
                          f"OSQP condensed p50 (this: p99 {b99:.3g}, max {bmx:.3g})"))
    for name, err in accuracy.items():
        # past N_p = 80 only the sparse form is meant to meet the bound (docs/mpc.md)
        judged = horizon <= 80 or "sparse" in name or "daqp" in name
        out.append(Result(f"{label} {name} first-move error", err, 0.1, "deg",
                          "issue's bound vs DAQP", "< 0.1 deg" if judged else
                          "info: condensed too ill-conditioned here", err < 0.1 if judged
                          else None))
    if label in SEED_MS:
        out.append(Result(f"{label} OSQP p50 vs the seed", p50, SEED_MS[label], "ms",
                          "seed (P4 2.4 GHz, MATLAB)"))
    out.append(Result(f"{label} roll max on the S175", rec.metrics["roll_max_deg"], 5.0, "deg",
                      "hard bound", higher_is_better=True))
    return out


def run() -> list[Result]:
    results: list[Result] = []
    for label, (profile, horizon) in CASES.items():
        if ONLY and label not in ONLY:
            continue
        results.extend(_case(label, profile, horizon))
    return results
