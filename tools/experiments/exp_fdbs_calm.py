"""FDBS on the S175 in calm water, Sec. 3.4: Figures 3.1-3.5 as experiments.

Runs: u = 7 m/s, n = 66.85 rpm, |delta| <= 20 deg, 5 deg/s, the follower every 0.1 s on a
straight path (north through the origin). Gains and design model from config/fdbs_s175.toml.
"""

from __future__ import annotations

import math

import numpy as np

from firmware_py.control.fdbs import FdbsFollower
from firmware_py.control.lqr import LqrFollower
from tools.closed_loop import MeasurementNoise
from tools.experiments.exp_fdbs_common import (
    REFERENCE_IC,
    plot_runs,
    profile,
    record,
    run_linear,
    run_s175_case,
)
from tools.experiments.registry import ExperimentResult, RunRecord, experiment
from tools.metrics import rudder_reversals

__all__ = ["FIG32_CASES", "NOISE_FACTORS", "compare", "compare_deviations", "fdbs_delay",
           "fdbs_gains", "fdbs_initial", "fdbs_noise", "linear_agreement_m"]

GAINS_IC = (200.0, 0.0)  # Figure 3.1: a parallel offset (the seed does not state its IC)
FIG32_CASES = ((100.0, -5.0), (500.0, -45.0), (1000.0, 15.0))  # (e0 m, psi_tilde0 deg)
NOISE_FACTORS = (0.01, 0.05)  # p of "std = p |S|"; S = 100 m, 1 rad, 0.01 rad/s
NOISE_SCALES = (100.0, 1.0, 0.01)
REVERSAL_DEADBAND_RADPS = math.radians(0.01)  # rudder rates below this are not "motion"


def _ic(e0: float, psi0: float) -> dict[str, float]:
    return {"e0_m": e0, "psi_tilde0_deg": math.degrees(psi0)}


def _s175_record(name: str, params: dict, run) -> RunRecord:
    return record(name, params, run.t, run.e, run.psi_tilde, run.delta, run.phi)


def linear_agreement_m(nonlinear: RunRecord, linear: RunRecord) -> float:
    """Largest |e_nonlinear - e_linear| over the run [m]."""
    return float(np.max(np.abs(nonlinear.series["e"] - linear.series["e"])))


@experiment("fdbs-gains", "Table 3.1 gain sets, nonlinear S175 beside the linear model "
            "(Fig. 3.1)", plot=lambda r, p: plot_runs(r, p, title="Figure 3.1"))
def fdbs_gains() -> ExperimentResult:
    prof = profile("s175")
    e0, psi0 = GAINS_IC
    runs, notes = [], {}
    for gain in ("gain1", "gain2", "gain3"):
        g = prof.gain_set(gain)
        params = {"gains": gain, "c1": g.c1_1pm, "c2": g.c2_1ps, "c3": g.c3_1ps,
                  "p2": g.p2_m2s2, **_ic(e0, psi0)}
        nl = _s175_record(f"{gain}-nonlinear", {**params, "plant": "S175 4-DoF"},
                          run_s175_case(FdbsFollower(prof.fdbs(gain)), prof, e0, psi0, 1500.0))
        lr = run_linear(FdbsFollower(prof.fdbs(gain)), prof, e0, psi0, 1500.0)
        lin = record(f"{gain}-linear", {**params, "plant": "2-DoF linear (2.23)-(2.24)"},
                     lr.t, lr.e, lr.psi_tilde, lr.delta, None)
        runs += [nl, lin]
        notes[f"{gain}_max_abs_e_difference_m"] = linear_agreement_m(nl, lin)
    notes["seed"] = "gain3 converges fastest and saturates the rudder; linear ~ nonlinear"
    return ExperimentResult("fdbs-gains", runs, notes)


@experiment("fdbs-initial", "gain2 from the three initial conditions of Fig. 3.2",
            plot=lambda r, p: plot_runs(r, p, title="Figure 3.2"))
def fdbs_initial() -> ExperimentResult:
    prof = profile("s175")
    runs = []
    for e0, psi0_deg in FIG32_CASES:
        psi0 = math.radians(psi0_deg)
        run = run_s175_case(FdbsFollower(prof.fdbs("gain2")), prof, e0, psi0, 2500.0)
        runs.append(_s175_record(f"({e0:g} m, {psi0_deg:g} deg)",
                                 {"gains": "gain2", **_ic(e0, psi0)}, run))
    return ExperimentResult("fdbs-initial", runs,
                            {"seed": "gain2 converges from every initial condition"})


@experiment("fdbs-delay", "gain2 with 0, 1 and 5 s execution delay (Fig. 3.3)",
            plot=lambda r, p: plot_runs(r, p, title="Figure 3.3"))
def fdbs_delay() -> ExperimentResult:
    prof = profile("s175")
    e0, psi0 = REFERENCE_IC
    runs = []
    for delay in (0.0, 1.0, 5.0):
        run = run_s175_case(FdbsFollower(prof.fdbs("gain2")), prof, e0, psi0, 1500.0,
                            delay_s=delay)
        rec = _s175_record(f"delay {delay:g} s", {"gains": "gain2", "delay_s": delay,
                                                  **_ic(e0, psi0)}, run)
        rec.metrics["rudder_reversals"] = rudder_reversals(run.t, run.delta,
                                                           REVERSAL_DEADBAND_RADPS)
        runs.append(rec)
    return ExperimentResult("fdbs-delay", runs, {
        "seed": "claimed by the seed (Fig. 3.3): path following almost unaffected; "
                "oscillations in the rudder",
        "rudder_reversals": "sign changes of the rudder rate, rates below 0.01 deg/s ignored",
        "deviations": "the rudder oscillation is small here: the delay adds rudder reversals "
                      "of 0.1-0.4 deg peak to peak during the approach (t 110-280 s at 5 s "
                      "delay), the rudder-rate RMS barely changes (see the runs), and after "
                      "convergence the rudder moves < 0.01 deg with any delay"})


@experiment("fdbs-noise", "gain2 with white measurement noise on e, psi_tilde, r (Fig. 3.4)",
            plot=lambda r, p: plot_runs(r, p, title="Figure 3.4"))
def fdbs_noise() -> ExperimentResult:
    prof = profile("s175")
    e0, psi0 = REFERENCE_IC
    runs = []
    for p in (0.0, *NOISE_FACTORS):
        s_e, s_psi, s_r = (p * s for s in NOISE_SCALES)
        noise = MeasurementNoise(s_e, s_psi, s_r)
        run = run_s175_case(FdbsFollower(prof.fdbs("gain2")), prof, e0, psi0, 1500.0,
                            noise=noise, seed=7)
        runs.append(_s175_record(f"noise factor {p:g}", {
            "gains": "gain2", "noise_factor": p, "sigma_e_m": s_e,
            "sigma_psi_tilde_deg": math.degrees(s_psi),
            "sigma_r_degps": math.degrees(s_r), "seed": 7, **_ic(e0, psi0)}, run))
    return ExperimentResult("fdbs-noise", runs, {
        "noise": "std = p |S| with S = 100 m, 1 rad, 0.01 rad/s, sampled every 0.1 s",
        "seed": "path following almost unaffected; oscillations in the rudder"})


@experiment("compare", "FDBS vs LQR vs linearised FDBS (Fig. 3.5), three initial conditions",
            plot=lambda r, p: plot_runs(r, p, title="Figure 3.5"))
def compare() -> ExperimentResult:
    prof = profile("s175")
    runs = []
    for e0, psi0_deg in FIG32_CASES:
        psi0 = math.radians(psi0_deg)
        tag = f"({e0:g} m, {psi0_deg:g} deg)"
        followers = (("fdbs", FdbsFollower(prof.fdbs("compare"))),
                     ("fdbs-linearised", FdbsFollower(prof.fdbs("compare", linearised=True))),
                     ("lqr", LqrFollower(prof.lqr_params())))
        for name, ctrl in followers:
            params = {"controller": name, **_ic(e0, psi0)}
            if name == "lqr":
                params["K"] = [float(k) for k in ctrl.K]
            else:
                g = prof.gain_set("compare")
                params.update(c1=g.c1_1pm, c2=g.c2_1ps, c3=g.c3_1ps, p2=g.p2_m2s2)
            run = run_s175_case(ctrl, prof, e0, psi0, 1500.0)
            runs.append(_s175_record(f"{name} {tag}", params, run))
    return ExperimentResult("compare", runs, {
        "seed": "claimed by the seed (Fig. 3.5): FDBS fastest with least rudder; LQR slower "
                "with more rudder; linearised FDBS slight overshoot (see deviations)",
        "deviations": compare_deviations(runs)})


def compare_deviations(runs: list[RunRecord]) -> list[str]:
    """The seed's Fig. 3.5 claims that these runs do not reproduce, with the numbers."""
    by_name = {r.name: r.metrics for r in runs}
    out = []
    for e0, psi0_deg in FIG32_CASES:
        tag = f"({e0:g} m, {psi0_deg:g} deg)"
        fd, lin, lqr = (by_name[f"{n} {tag}"] for n in ("fdbs", "fdbs-linearised", "lqr"))
        if lqr["t_con_s"] is not None and (fd["t_con_s"] is None
                                           or lqr["t_con_s"] < fd["t_con_s"]):
            out.append(f"from {tag} LQR converges faster than FDBS ({lqr['t_con_s']:.1f} s vs "
                       f"{fd['t_con_s']:.1f} s; LQR overshoots {lqr['e_overshoot_m']:.2f} m "
                       f"and uses {lqr['rudder_rms_deg']:.2f} vs {fd['rudder_rms_deg']:.2f} "
                       "deg RMS rudder)")
        if lin["e_overshoot_m"] <= fd["e_overshoot_m"]:
            out.append(f"from {tag} the linearised FDBS overshoots no more than FDBS "
                       f"({lin['e_overshoot_m']:.2f} m vs {fd['e_overshoot_m']:.2f} m; the "
                       "seed has it overshoot slightly)")
    return out
