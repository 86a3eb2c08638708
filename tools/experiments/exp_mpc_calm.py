"""One-input MPC in calm water (Sec. 4.2.3): sampling time, horizon, weights, roll limits.

All on the nonlinear S175 at 7 m/s from (e0, psi_tilde0) = (200 m, 0), 300 s (docs/mpc.md).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tools.experiments.exp_mpc_common import CH4, mpc_config, plot_runs, run_mpc
from tools.experiments.registry import ExperimentResult, experiment

__all__ = ["GAIN_SETS", "mpc_horizon", "mpc_roll", "mpc_ts", "mpc_weights"]

GAIN_SETS = {"G1": (8.0, 1.0), "G2": (1.6, 1.0), "G3": (40.0, 1.0), "G4": (8.0, 0.1),
             "G5": (8.0, 10.0)}  # Table 4.1: (c1, c2)


def _plot(result: ExperimentResult, path: Path) -> None:
    plot_runs(result, path)


def _rms_diff(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((a - b) ** 2)))


@experiment("mpc-ts", "Fig. 4.1: T_s = 1-4 s with a 120 s prediction window, G1",
            plot=_plot)
def mpc_ts() -> ExperimentResult:
    runs = []
    for ts in (1.0, 2.0, 3.0, 4.0):
        rec, _ = run_mpc(f"ts{ts:g}", mpc_config(ts_s=ts, horizon=round(120.0 / ts)))
        runs.append(rec)
    ref = runs[0].series
    for rec in runs:  # how far each response is from the T_s = 1 s one (Fig. 4.1)
        rec.metrics["e_rms_diff_to_ts1_m"] = _rms_diff(rec.series["e"], ref["e"])
        rec.metrics["roll_rms_diff_to_ts1_deg"] = float(np.degrees(
            _rms_diff(rec.series["phi"], ref["phi"])))
    return ExperimentResult("mpc-ts", runs, {"seed": "Fig. 4.1: 1 s and 2 s almost "
                                             "indistinguishable, 3 s and 4 s deviate"})


@experiment("mpc-horizon", "Fig. 4.2: N_p = 10-160 at T_s = 2 s, G1", plot=_plot)
def mpc_horizon() -> ExperimentResult:
    runs = []
    for n in (10, 20, 40, 60, 80, 160):
        # past N_p = 80 the condensed QP is too ill-conditioned for eps = 1e-5 (first move off
        # by up to 1 deg at 160); the sparse form keeps it within 0.05 deg (docs/mpc.md)
        form = "sparse" if n > 80 else "condensed"
        runs.append(run_mpc(f"np{n}", mpc_config(horizon=n, solver={"formulation": form}),
                            extra_params={"formulation": form})[0])
    return ExperimentResult("mpc-horizon", runs, {
        "seed": "Fig. 4.2: longer N_p converges faster and avoids over-steering, diminishing "
                "returns beyond N_p = 40; solve time x4 at 80 and x16 at 160 vs 40"})


@experiment("mpc-weights", "Fig. 4.3: gain sets G1-G5 of Table 4.1", plot=_plot)
def mpc_weights() -> ExperimentResult:
    runs = []
    for name, (c1, c2) in GAIN_SETS.items():
        rec, _ = run_mpc(name, mpc_config(c1=c1, c2=c2), extra_params={"gain_set": name})
        runs.append(rec)
    return ExperimentResult("mpc-weights", runs, {
        "seed": "Fig. 4.3: convergence set by c1 (G2, G1, G3), nearly independent of c2 "
                "(G4, G1, G5); c2 shapes rudder and roll"})


@experiment("mpc-roll", "Fig. 4.4: hard roll limits 2-8 deg on the nonlinear S175, G1",
            plot=_plot)
def mpc_roll() -> ExperimentResult:
    runs = [run_mpc("no-limit", mpc_config())[0]]
    for limit in (2.0, 4.0, 6.0, 8.0):
        cfg = mpc_config(roll_constraint="hard", roll_max_deg=limit)
        runs.append(run_mpc(f"roll{limit:g}", cfg)[0])
    return ExperimentResult("mpc-roll", runs, {
        "seed": "Fig. 4.4: limits met; tighter limits slow the initial heading change, final "
                "convergence close; beyond 2 deg very slow or infeasible",
        "scenario": CH4.as_params()})
