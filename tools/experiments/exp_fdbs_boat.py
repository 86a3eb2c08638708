"""FDBS on the model boat (Sec. 3.4 end, Figure 3.6) with the seed's gains.

The seed simulates a 2-DoF sway-yaw model at constant surge; this runs the 3-DoF nonlinear
hull plant of ``sim_bridge.model_boat`` (surge free, both propellers at the 1.0 m/s trim
speed, the seed's "constant propeller speed"), both rudders at the follower's limited
command (an ideal servo inside the limiter's 30 deg and 60 deg/s; the servo model of the
onboard-loop SIL adds its own dynamics). t_con uses the S175's 10 m scaled by length:
10 m x 1.6 / 175 = 0.091 m.
"""

from __future__ import annotations

import math

import numpy as np

from firmware_py.control.base import FollowerInput, PathFollower
from firmware_py.control.fdbs import FdbsFollower
from firmware_py.guidance.straight import StraightLine
from sim_bridge.model_boat.params import ModelBoatParams, load_model_boat_params
from sim_bridge.model_boat.simulator import ModelBoatSimulator, trim_propeller_rpm
from tools.experiments.exp_fdbs_common import plot_runs, profile, record
from tools.experiments.registry import ExperimentResult, RunRecord, experiment

__all__ = ["BOAT_CASES", "BOAT_THRESHOLD_M", "BoatRun", "model_boat", "run_model_boat"]

BOAT_THRESHOLD_M = 10.0 * 1.60 / 175.0
BOAT_CASES = ((1.0, 0.0), (-1.5, 10.0), (2.0, -30.0), (-2.5, 0.0), (0.5, 30.0))  # (m, deg)
PLANT_DT_S = 0.01


class BoatRun:
    """Histories of one model-boat run (arrays over the plant steps)."""

    def __init__(self, t, x, e, psi_tilde, delta) -> None:
        self.t, self.x, self.e, self.psi_tilde, self.delta = t, x, e, psi_tilde, delta


def run_model_boat(ctrl: PathFollower, e0_m: float, psi0_rad: float, duration_s: float, *,
                   params: ModelBoatParams | None = None, u_mps: float = 1.0) -> BoatRun:
    """Straight path north through the origin; start at speed u with offset e0."""
    p = params or load_model_boat_params()
    n = trim_propeller_rpm(p, u_mps)
    path = StraightLine()
    sim = ModelBoatSimulator(p, [u_mps, 0.0, 0.0, 0.0, e0_m, psi0_rad], PLANT_DT_S)
    every = round(ctrl.period_s / PLANT_DT_S)
    if every < 1 or abs(ctrl.period_s / PLANT_DT_S - every) > 1e-9:
        raise ValueError(f"controller period {ctrl.period_s} s must be a multiple of "
                         f"{PLANT_DT_S} s")
    ctrl.reset()
    steps = round(duration_s / PLANT_DT_S)
    t, e, pt, d = (np.empty(steps + 1) for _ in range(4))
    xs = np.empty((steps + 1, 6))
    delta = 0.0
    for k in range(steps + 1):
        x = sim.x
        err = path.errors(x[3], x[4], x[5])
        if k % every == 0:
            delta = ctrl.step(FollowerInput(sim.t, err.e_m, err.psi_tilde_rad, x[0], x[2],
                                            x[1], delta_rad=delta)).delta_c_rad
        t[k], xs[k], e[k], pt[k], d[k] = sim.t, x, err.e_m, err.psi_tilde_rad, delta
        if k < steps:
            sim.step(delta, delta, n, n)
    return BoatRun(t, xs, e, pt, d)


@experiment("model-boat", "FDBS (c1 0.35, c2 0.5, c3 10, p2 1e4) on the model boat from "
            "several offsets (Fig. 3.6)",
            plot=lambda r, p: plot_runs(r, p, title="Figure 3.6 (model boat)"))
def model_boat() -> ExperimentResult:
    prof = profile("model_boat")
    g = prof.gain_set("boat")
    runs: list[RunRecord] = []
    for e0, psi0_deg in BOAT_CASES:
        psi0 = math.radians(psi0_deg)
        run = run_model_boat(FdbsFollower(prof.fdbs("boat")), e0, psi0, 60.0,
                             u_mps=prof.design.u_mps)
        rec = record(f"({e0:g} m, {psi0_deg:g} deg)", {
            "e0_m": e0, "psi_tilde0_deg": psi0_deg, "u_mps": prof.design.u_mps,
            "c1": g.c1_1pm, "c2": g.c2_1ps, "c3": g.c3_1ps, "p2": g.p2_m2s2,
            "threshold_m": BOAT_THRESHOLD_M}, run.t, run.e, run.psi_tilde, run.delta, None,
            threshold_m=BOAT_THRESHOLD_M)
        rec.metrics["u_min_mps"] = float(np.min(run.x[:, 0]))
        runs.append(rec)
    return ExperimentResult("model-boat", runs, {
        "seed": "all path-following errors go to zero for all initial conditions",
        "rudder_limit_deg": math.degrees(prof.rudder.delta_max_rad)})
