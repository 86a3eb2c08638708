"""One-input MPC in waves (Ch. 5): hard limits (Figs. 5.1-5.2), re-tuning (Fig. 5.3), soft and
tightened limits (Figs. 5.4-5.5).

The seed gives no gains for Fig. 5.5; the soft runs use c1 = 1.6, c2 = 5. The mean drift
leaves a steady cross-track offset (the MPC has no integral action), so ``t_settle_s`` (|e| within
10 m of its final mean) is reported beside t_con.

Sea state 5 (Hs 3.25 m, Tp 9.53 s), long-crested, waves travelling east (beam sea for the
path along north), seed 1, first-order loads plus mean drift; 10 m/s (95.50 rpm) with the
models linearised at 10 m/s, from (e0, psi_tilde0) = (200 m, 0), 400 s. The tightening is the
largest roll of a free-roll run (rudder 0, 1000 s, beam sea, same sea; Fig. 5.4).
"""

from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path

from tools.experiments.exp_mpc_common import N10, Scenario, mpc_config, plot_runs, run_mpc
from tools.experiments.registry import ExperimentResult, experiment

__all__ = ["WAVE_SCENARIO", "free_roll_estimate_deg", "mpc_soft", "mpc_waves", "wave_loads"]

WAVE_SCENARIO = Scenario(e0_m=200.0, psi0_deg=0.0, u_mps=10.0, n_rpm=N10, duration_s=400.0)
WAVE_SEED = 1
CH5 = {"model_set": "speed_10mps", "n_ref_rpm": N10, "c1": 1.6, "c2": 1.0}  # G2 (Sec. 5.1)
GOALS_DEG = (15.0, 10.0)
RETUNE_C2 = (5.0, 10.0, 20.0, 30.0)
SOFT_C2 = 5.0  # the soft runs use the seed's re-tuned c2 of the milder goal


def wave_loads(seed: int = WAVE_SEED):
    """The sea-state-5 beam sea of the Chapter 5 runs (a ``loads(t, x)`` callable)."""
    from sim_bridge.waves import sea_state_5

    return sea_state_5(theta_wave_rad=math.pi / 2, seed=seed, spreading="long-crested")


@lru_cache(maxsize=4)
def free_roll_estimate_deg(seed: int = WAVE_SEED, duration_s: float = 1000.0) -> float:
    """Largest |roll| with the rudder at zero at 10 m/s in the same beam sea (Fig. 5.4)."""
    from sim_bridge.waves.free_roll import free_roll

    res = free_roll(wave_loads(seed).params, speed_mps=10.0, beta_rad=math.pi / 2,
                    duration_s=duration_s)
    return math.degrees(res.roll_max_rad)


def _plot(result: ExperimentResult, path: Path) -> None:
    plot_runs(result, path)


def _goal_metrics(metrics: dict, goal_deg: float) -> None:
    metrics["roll_goal_deg"] = goal_deg
    metrics["roll_goal_met"] = metrics["roll_max_deg"] <= goal_deg


@experiment("mpc-waves", "Figs. 5.1-5.2: G2 in sea state 5, no limit, 20 and 15 deg hard",
            plot=_plot)
def mpc_waves() -> ExperimentResult:
    loads = wave_loads()
    runs = [run_mpc("no-limit", mpc_config(**CH5), WAVE_SCENARIO, loads=loads)[0]]
    for limit in (20.0, 15.0):
        cfg = mpc_config(**CH5, roll_constraint="hard", roll_max_deg=limit)
        runs.append(run_mpc(f"hard{limit:g}", cfg, WAVE_SCENARIO, loads=loads)[0])
    return ExperimentResult("mpc-waves", runs, {
        "seed": "Fig. 5.1: max roll 26 deg without limit, 19 deg with a 20 deg hard limit; "
                "Fig. 5.2: 15 deg hard limit violated, QP infeasible at many steps "
                "(Remark 5.1: roll rows dropped to continue)"})


@experiment("mpc-soft", "Figs. 5.3, 5.5: re-tuned c2 and soft+tightened roll limits in waves",
            plot=_plot)
def mpc_soft() -> ExperimentResult:
    loads = wave_loads()
    wave_roll = free_roll_estimate_deg()
    runs = []
    for c2 in RETUNE_C2:  # Sec. 5.2.1: no roll rows, c1 = 1.6, c2 raised by trial and error
        rec, _ = run_mpc(f"retuned-c2-{c2:g}", mpc_config(**{**CH5, "c2": c2}), WAVE_SCENARIO,
                         loads=loads, extra_params={"strategy": "re-tuning"})
        runs.append(rec)
    smallest = {f"{goal:g}": next((r.params["c2"] for r in runs
                                   if r.metrics["roll_max_deg"] <= goal), None)
                for goal in GOALS_DEG}
    for goal in GOALS_DEG:  # Sec. 5.2.2: soft bound at goal - free-roll estimate, P = 10
        tightening = min(wave_roll, goal - 1.0)
        cfg = mpc_config(**{**CH5, "c2": SOFT_C2}, roll_constraint="soft", roll_max_deg=goal,
                         roll_tightening_deg=tightening, soft_weight=10.0)
        rec, _ = run_mpc(f"soft-goal{goal:g}", cfg, WAVE_SCENARIO, loads=loads,
                         extra_params={"strategy": "soft+tightened",
                                       "nominal_bound_deg": goal - tightening})
        _goal_metrics(rec.metrics, goal)
        rec.metrics["roll_violation_max_deg"] = max(0.0, rec.metrics["roll_max_deg"] - goal)
        runs.append(rec)
    return ExperimentResult("mpc-soft", runs, {
        "free_roll_max_deg": wave_roll,
        "smallest_retuned_c2_meeting_goal": smallest,
        "seed": "Fig. 5.4: free roll about 5 deg; Fig. 5.3: goals 15 and 10 deg met by "
                "re-tuning with c2 = 5 and 20; Fig. 5.5: soft bounds 10 and 5 deg (P = 10) "
                "keep 15 and 10 deg, the 5 deg bound converging slightly slower"})
