"""DC-MPC for heading control (Ch. 6): the Nomoto study (Figs. 6.1-6.6, Table 6.1) and the
nonlinear S175 in waves (Fig. 6.7).

Nomoto study (docs/mpc.md for the choices): T_s = 1 s, a 30 deg course change from rest,
Q = diag(1000, 300), R = 1, |r| <= 0.006 rad/s, |delta| <= 35 deg. Disturbances on r_dot:
constant 3.3e-4 rad/s^2 (TV-MPC's N_p = 1 steady error then matches Table 6.1's 19.07 deg),
1000 s; sinusoidal 9e-4 sin(0.1 t) rad/s^2 (E = 3e-4 bounds its change per step), 300 s.
Standard MPC uses N_p = 20.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from firmware_py.control.mpc.dcmpc import DcMpcHeading, DcMpcParams
from firmware_py.guidance.straight import StraightLine
from hal.params import replace_checked
from sim_bridge.s175.params import S175Params
from tools.closed_loop import run_s175, s175_start_state
from tools.experiments.exp_dcmpc_common import (
    Disturbance,
    heading_metrics,
    load_disturbance_cases,
    simulate_nomoto,
)
from tools.experiments.exp_mpc_common import N7, Recorder
from tools.experiments.registry import ExperimentResult, RunRecord, experiment

__all__ = ["DISTURBANCES", "SEED_TABLE_61", "dcmpc_heading", "dcmpc_waves"]

PSI_D_DEG = 30.0
HORIZONS = (1, 2, 5, 20)
# name: (disturbance, E, duration), from config/dcmpc_disturbances.toml
DISTURBANCES = {name: (case.disturbance, case.e_bound_radps, case.duration_s)
                for name, case in load_disturbance_cases().items()}
SEED_TABLE_61 = {  # N_p: (DC-MPC, TV-MPC)
    "steady_error_deg_const": {1: (0.0, 19.07), 2: (0.0, 5.16), 5: (0.0, 1.51), 20: (0.0, 1.38)},
    "int_abs_err_deg_s_sin": {1: (1650.2, 2163.7), 2: (1550.4, 1915.4), 5: (1499.7, 1603.5),
                              20: (1498.7, 1591.6)},
}


def _nomoto_run(name: str, params: DcMpcParams, dist: Disturbance, duration: float,
                label: str) -> RunRecord:
    ctrl = DcMpcHeading(params, name)
    run = simulate_nomoto(ctrl, params, dist, psi_d_rad=math.radians(PSI_D_DEG),
                          duration_s=duration, h_s=0.05)
    metrics: dict = heading_metrics(run, params.r_max_radps)
    st = ctrl.status()
    metrics.update(infeasible_steps=st.infeasible, compensation_clipped=st.compensation_clipped)
    rp = {"scheme": params.scheme, "horizon": params.horizon, "disturbance": label,
          "e_bound_radps": params.e_bound_radps, "ts_s": params.ts_s, "psi_d_deg": PSI_D_DEG,
          "bias_radps2": dist.bias_radps2, "amplitude_radps2": dist.amplitude_radps2,
          "omega_radps": dist.omega_radps, "duration_s": duration}
    series = {"t": run.t, "psi_err": run.psi_err, "r": run.r, "delta": run.delta}
    return RunRecord(name, rp, metrics, series)


def _plot_heading(result: ExperimentResult, path: Path) -> None:
    from tools.cli.common import new_figure, save_figure

    fig, axes = new_figure(3, 2, size=(12.0, 8.0))
    for run in result.runs:
        col = 0 if run.params.get("disturbance") in ("const", "calm") else 1
        s = run.series
        for row, (key, label) in enumerate((("psi_err", "psi - psi_d [deg]"),
                                            ("r", "r [deg/s]"), ("delta", "rudder [deg]"))):
            axes[row, col].plot(s["t"], np.degrees(s[key]), lw=0.9, label=run.name)
            axes[row, col].set_ylabel(label)
    for col, title in enumerate(("constant disturbance", "sinusoidal disturbance")):
        axes[0, col].set_title(f"{result.experiment}: {title}")
        axes[0, col].legend(fontsize=6, ncol=2)
        axes[0, col].set_xlim(0, 300)
    save_figure(fig, path)


@experiment("dcmpc-heading", "Table 6.1, Figs. 6.1-6.6: standard, TV- and DC-MPC on the "
            "Nomoto model with constant and sinusoidal disturbances", plot=_plot_heading)
def dcmpc_heading() -> ExperimentResult:
    base = DcMpcParams()
    runs = [_nomoto_run("standard-calm", replace(base, scheme="standard"), Disturbance(),
                        300.0, "calm")]
    for label, (dist, E, duration) in DISTURBANCES.items():
        runs.append(_nomoto_run(f"standard-{label}", replace(base, scheme="standard"), dist,
                                duration, label))
        for scheme in ("tv", "dc"):
            for n in HORIZONS:
                p = replace(base, scheme=scheme, horizon=n, e_bound_radps=E)
                runs.append(_nomoto_run(f"{scheme}-{label}-np{n}", p, dist, duration, label))
    return ExperimentResult("dcmpc-heading", runs, {
        "seed_table_6_1": {k: {str(n): {"dc": v[0], "tv": v[1]} for n, v in rows.items()}
                           for k, rows in SEED_TABLE_61.items()},
        "seed": "Fig. 6.1: standard MPC violates |r| <= 0.006 rad/s with disturbances, steady "
                "error (constant) and oscillation (sinusoidal); Fig. 6.6: oscillation about "
                "0.2 deg with DC-MPC, 0.9 deg with TV-MPC"})


@experiment("dcmpc-waves", "Fig. 6.7: DC-MPC vs unconstrained standard MPC, 30 deg course "
            "change of the nonlinear S175 in sea state 5", plot=_plot_heading)
def dcmpc_waves() -> ExperimentResult:
    from sim_bridge.waves import sea_state_5

    # following sea at the start (waves travel north, ship heads north), 30 deg turn to port:
    # the relative wave heading beta = theta_wave - psi goes from 0 to 30 deg (2.30)
    psi_d = math.radians(-30.0)
    loads = sea_state_5(theta_wave_rad=0.0, seed=1, spreading="long-crested")
    base = DcMpcParams(ts_s=1.0, horizon=40, e_bound_radps=3e-4)
    runs = []
    for name, p in (("dc-mpc", base),
                    ("standard-unconstrained", replace(base, scheme="standard",
                                                       r_max_radps=1.0))):
        rec = Recorder(DcMpcHeading(p, name))
        x0 = s175_start_state(7.0, N7, 0.0, -psi_d, path_chi_rad=psi_d)
        run = run_s175(rec, StraightLine(chi_rad=psi_d), x0, duration_s=300.0,
                       params=replace_checked(S175Params(), delta_max_deg=35.0), n_rpm=N7,
                       loads=loads)
        r = run.x[:, 2]
        r_slow = np.convolve(r, np.ones(100) / 100.0, mode="valid")  # 10 s mean: manoeuvring
        metrics = {
            "yaw_rate_10s_mean_max_radps": float(np.max(np.abs(r_slow))),
            "yaw_rate_violation_max_radps": float(max(0.0, np.max(np.abs(r)) - 0.006)),
            "yaw_rate_max_radps": float(np.max(np.abs(r))),
            "heading_error_final_deg": float(np.degrees(run.psi_tilde[-1])),
            "t_within_2deg_s": _settle(run.t, run.psi_tilde, math.radians(2.0)),
            "rudder_rms_last100s_deg": float(np.degrees(np.sqrt(np.mean(
                run.delta[run.t >= 200.0] ** 2)))),
            "infeasible_steps": rec.status().infeasible}
        runs.append(RunRecord(name, {"scheme": p.scheme, "horizon": p.horizon, "ts_s": p.ts_s,
                                     "psi_d_deg": -30.0, "u0_mps": 7.0, "sea_state": 5,
                                     "disturbance": "waves"}, metrics,
                              {"t": run.t, "psi_err": run.psi_tilde, "r": r,
                               "delta": run.delta}))
    return ExperimentResult("dcmpc-waves", runs, {
        "wave_yaw_rate_note": "first-order wave yaw alone (rudder 0, beta = 30 deg) reaches "
                              "about 0.01 rad/s here: see docs/mpc.md",
        "seed": "Fig. 6.7: DC-MPC keeps |r| <= 0.006 rad/s, slower initial turn, similar final "
                "convergence; large rudder action while course keeping"})


def _settle(t: np.ndarray, err: np.ndarray, band: float) -> float | None:
    outside = np.flatnonzero(np.abs(err) >= band)
    if outside.size == 0:
        return float(t[0])
    return None if outside[-1] == len(t) - 1 else float(t[outside[-1] + 1])
