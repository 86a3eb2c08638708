"""FDBS in waves (Sec. 3.6, Figures 3.8-3.10) and the steady-state offset (3.53)-(3.55).

Beam sea, sea state 5 (sim_bridge.waves), u = 10 m/s, |delta| <= 35 deg. The seed's offset
(e0 = -16.67 m, v0 = -0.64 m/s) is a drift to port, so its beam sea comes from starboard:
beta = 270 deg in this project's convention (docs/waves.md). The shaft runs at the speed that
holds 10 m/s against the mean added resistance (102.37 rpm; 95.50 rpm in calm water).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
from scipy.optimize import fsolve

from firmware_py.control.base import PathFollower
from firmware_py.control.fdbs import FdbsFollower, GainScheduledFdbs
from firmware_py.control.laws import FdbsGainParams, fdbs_gains
from sim_bridge.s175.model import make_core
from sim_bridge.s175.params import S175Params
from sim_bridge.waves import mean_drift_loads, sea_state_5
from sim_bridge.waves.free_roll import shaft_rpm_for_speed
from tools.experiments.exp_fdbs_common import plant_params, plot_runs, profile, record
from tools.experiments.registry import ExperimentResult, RunRecord, experiment
from tools.metrics import path_metrics

__all__ = ["MODELS", "SEED_OFFSET", "WAVE_BETA_RAD", "SteadyState", "fdbs_waves", "simulate_offset",
           "steady_state_offset", "wave_run"]

WAVE_BETA_RAD = math.radians(270.0)  # waves from starboard: the seed's Sec. 3.6 case
SEED_OFFSET = {"e0_m": -16.67, "psi_tilde0_deg": 4.6, "v0_mps": -0.64}  # (3.56)-(3.58)
WAVE_THRESHOLD_M = 25.0  # t_con in waves: |e| stays below 25 m (offsets 10-12 m, switch 20 m)
STEADY_FROM_S = 1000.0   # steady-state statistics over t >= this


@dataclass(frozen=True, slots=True)
class SteadyState:
    """The mean equilibrium of the closed loop in waves (SI)."""

    e0_m: float
    psi_tilde0_rad: float
    v0_mps: float
    phi0_rad: float
    delta0_rad: float

    def as_dict(self) -> dict[str, float]:
        return {"e0_m": self.e0_m, "psi_tilde0_deg": math.degrees(self.psi_tilde0_rad),
                "v0_mps": self.v0_mps, "phi0_deg": math.degrees(self.phi0_rad),
                "delta0_deg": math.degrees(self.delta0_rad)}


@lru_cache(maxsize=8)
def _plant_linear(u_mps: float):
    """(A, B) of (2.25)-(2.29) at u and the responses of (v, r, p)_dot to unit Y and N."""
    from tools.linearize import find_equilibrium, linearize

    p = S175Params()
    eq = find_equilibrium(p, delta_rad=0.0, u_mps=u_mps)
    lm = linearize(p, eq)
    core = make_core(p)
    x = [u_mps, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, eq.n_rpm]
    base = np.array(core(*x, 0.0, eq.n_rpm, 0.0, 0.0, 0.0, 0.0))
    per_y = (np.array(core(*x, 0.0, eq.n_rpm, 0.0, 1e5, 0.0, 0.0)) - base) / 1e5
    per_n = (np.array(core(*x, 0.0, eq.n_rpm, 0.0, 0.0, 0.0, 1e7)) - base) / 1e7
    return lm.A, lm.B[:, 0], per_y[[1, 2, 6]], per_n[[1, 2, 6]]


MODELS = ("4dof", "2dof", "seed-2dof")


def steady_state_offset(gains: FdbsGainParams, beta_rad: float, *, u_mps: float = 10.0,
                        model: str = "4dof", a22: float = -0.10676,
                        b2: float = 0.0028385) -> SteadyState:
    """Solve (3.53)-(3.55): e_dot = 0, v_dot = 0, r_dot = 0 at r = 0 with delta from (3.17).

    ``model``: "2dof" is (3.53)-(3.55) with the plant's a11, a21, b1, b2 from the S175
    linearised at u; "4dof" adds the roll row of (2.25)-(2.29) and the mean heel phi0 as a
    fourth unknown (p_dot = 0); "seed-2dof" is the seed's own shortcut, (3.53)-(3.55) with
    the 7 m/s coefficients (Table 4.2 M1) at speed u. The drift loads (f2, f6) enter through
    the model's own mass matrix (the (m66 f2 - m62 f6)/det terms of (3.51)-(3.52)); the
    law's gains use the design a22, b2 (Sec. 3.6); the ship sees the waves at beta - psi0.
    """
    if model not in MODELS:
        raise ValueError(f"steady-state model must be one of {MODELS}, got {model!r}")
    A, B, per_y, per_n = _plant_linear(7.0 if model == "seed-2dof" else u_mps)
    cbar = fdbs_gains(gains, a22, b2)
    roll = model == "4dof"

    def law(e: float, pt: float) -> float:
        return -cbar[0] * e - cbar[1] * pt - cbar[3] * u_mps * math.sin(pt)  # (3.17), r = 0

    def residual(z: np.ndarray) -> list[float]:
        v, e, pt, phi = z
        d = mean_drift_loads(u_mps, beta_rad - pt)
        force = d.f2_n * per_y + d.f6_nm * per_n            # (v, r, p)_dot per load
        rates = A @ np.array([v, 0.0, 0.0, phi if roll else 0.0]) + B * law(e, pt)
        rates[:3] += force
        return [u_mps * math.sin(pt) + v * math.cos(pt),    # (3.53)
                rates[0], rates[1],                         # (3.54), (3.55)
                rates[2] if roll else phi]                  # roll: p_dot = 0, else phi = 0

    sol, _, ok, msg = fsolve(residual, np.zeros(4), full_output=True, xtol=1e-12)
    if ok != 1 or max(abs(r) for r in residual(sol)) > 1e-8:
        raise ValueError(f"steady-state analysis did not converge: {msg}")
    v, e, pt, phi = (float(s) for s in sol)
    return SteadyState(e, pt, v, phi, law(e, pt))


def wave_shaft_rpm(beta_rad: float, u_mps: float = 10.0) -> float:
    """Shaft speed holding u against the mean added resistance (f1) in this sea."""
    return shaft_rpm_for_speed(S175Params(), u_mps, mean_drift_loads(u_mps, beta_rad).f1_n)


def wave_run(ctrl: PathFollower, beta_rad: float | None, e0_m: float, duration_s: float,
             seed: int = 1, u_mps: float = 10.0):
    """Straight path north; waves (or calm water with ``beta_rad=None``), ship from (e0, 0)."""
    from firmware_py.guidance.straight import StraightLine
    from tools.closed_loop import run_s175, s175_start_state

    prof = profile("waves")
    plant = plant_params(prof)
    if beta_rad is None:
        loads, n = None, shaft_rpm_for_speed(S175Params(), u_mps)
    else:
        loads = sea_state_5(theta_wave_rad=beta_rad, seed=seed, components=200)
        n = wave_shaft_rpm(beta_rad, u_mps)  # heading 0: theta_wave = beta
    return run_s175(ctrl, StraightLine(), s175_start_state(u_mps, n, e0_m, 0.0),
                    duration_s=duration_s, params=plant, n_rpm=n, loads=loads)


def _steady_stats(run) -> dict[str, float]:
    sl = run.t >= STEADY_FROM_S
    d = run.delta[sl]
    rate = np.diff(d) / np.diff(run.t[sl])
    return {"e_mean_steady_m": float(np.mean(run.e[sl])),
            "psi_tilde_mean_steady_deg": math.degrees(float(np.mean(run.psi_tilde[sl]))),
            "v_mean_steady_mps": float(np.mean(run.x[sl, 1])),
            "rudder_std_steady_deg": math.degrees(float(np.std(d))),
            "rudder_rate_rms_steady_degps": math.degrees(float(np.sqrt(np.mean(rate**2))))}


def simulate_offset(gains: FdbsGainParams, beta_rad: float, *, duration_s: float = 2000.0,
                    seed: int = 1) -> SteadyState:
    """The mean offset measured in the wave simulation (from e0 = 0, means over t >= 1000 s)."""
    from firmware_py.control.fdbs import FdbsParams

    prof = profile("waves")
    ctrl = FdbsFollower(FdbsParams("analysis", prof.follower.period_s, False, gains,
                                   prof.design, prof.rudder))
    run = wave_run(ctrl, beta_rad, 0.0, duration_s, seed)
    sl = run.t >= min(STEADY_FROM_S, 0.5 * duration_s)
    return SteadyState(float(np.mean(run.e[sl])), float(np.mean(run.psi_tilde[sl])),
                       float(np.mean(run.x[sl, 1])), float(np.mean(run.x[sl, 7])),
                       float(np.mean(run.delta[sl])))


def _wave_record(name: str, params: dict, run) -> RunRecord:
    rec = record(name, params, run.t, run.e, run.psi_tilde, run.delta, run.phi,
                 threshold_m=WAVE_THRESHOLD_M)
    rec.metrics.update(_steady_stats(run))
    t20 = path_metrics(run.t, run.e, run.delta, threshold_m=20.0)["t_con_s"]
    rec.metrics["t_within_20m_s"] = t20
    return rec


@experiment("fdbs-waves", "beam sea, sea state 5, 10 m/s: gain set 1, gain set 2 and the "
            "gain-scheduled FDBS (Figs. 3.8-3.10)",
            plot=lambda r, p: plot_runs(r, p, title="Figures 3.8-3.10"))
def fdbs_waves() -> ExperimentResult:
    prof = profile("waves")
    # start on the side the drift pushes to, so the approach works against it
    e0, duration = -300.0, 2000.0
    base = {"e0_m": e0, "psi_tilde0_deg": 0.0, "u_mps": 10.0, "sea_state": 5,
            "wave_beta_deg": math.degrees(WAVE_BETA_RAD), "seed": 1,
            "t_con_threshold_m": WAVE_THRESHOLD_M}
    hyst = replace(prof.scheduled(), hysteresis_m=5.0)
    cases = (("gain set 1, calm water", FdbsFollower(prof.fdbs("set1")), None),
             ("gain set 1, waves", FdbsFollower(prof.fdbs("set1")), WAVE_BETA_RAD),
             ("gain set 2, waves", FdbsFollower(prof.fdbs("set2")), WAVE_BETA_RAD),
             ("gain scheduled, waves", GainScheduledFdbs(prof.scheduled()), WAVE_BETA_RAD),
             ("gain scheduled 5 m hysteresis, waves", GainScheduledFdbs(hyst), WAVE_BETA_RAD))
    runs = []
    for name, ctrl, beta in cases:
        params = {**base, "controller": name.rsplit(",", 1)[0], "waves": beta is not None}
        runs.append(_wave_record(name, params, wave_run(ctrl, beta, e0, duration)))
    analysis = steady_state_offset(prof.gain_set("set1"), WAVE_BETA_RAD)
    t20 = {r.name: r.metrics["t_within_20m_s"] for r in runs}
    return ExperimentResult("fdbs-waves", runs, {
        "steady_state_analysis_gain_set_1": analysis.as_dict(), "seed_offset": SEED_OFFSET,
        "steady_statistics": f"means and spreads over t >= {STEADY_FROM_S:g} s",
        "seed": "claimed by the seed: gain set 1: steady offset and rudder oscillation; gain "
                "scheduling reduces both without slowing convergence",
        "deviations": _scheduling_note(t20)})


def _scheduling_note(t20: dict[str, float | None]) -> str:
    """How the 'no slower' finding depends on the switch (t_within_20m_s of the runs)."""
    def fmt(name: str) -> str:
        v = t20[f"{name}, waves"]
        return "never" if v is None else f"{v:.1f} s"

    return (f"'scheduling does not slow convergence' holds with the {WAVE_THRESHOLD_M:g} m "
            f"t_con threshold only: the seed's pure switch at 20 m chatters at the boundary, "
            f"so |e| < 20 m for good only after {fmt('gain scheduled')} vs "
            f"{fmt('gain set 1')} for gain set 1; with a 5 m hysteresis band "
            f"(run 'gain scheduled 5 m hysteresis') {fmt('gain scheduled 5 m hysteresis')}")
