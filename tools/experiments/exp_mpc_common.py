"""Shared pieces of the MPC experiments (Ch. 4-5): profiles, scenario, runs, records, plots.

No experiment is registered here. Choices where the seed is silent (docs/mpc.md): Chapter 4
runs at 7 m/s (66.8523 rpm, the speed of Table 4.2 and of the propeller "~70 rpm" of Fig. 4.8)
from (e0, psi_tilde0) = (200 m, 0) for 300 s (T_final of Table 4.3); Chapter 5 runs at 10 m/s
(95.50 rpm in this model; the seed's 99.5 rpm gives 10.42 m/s) with the models relinearised at
10 m/s, in a beam sea for the path (sea state 5, long-crested, seed 1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from firmware_py.control.base import FollowerInput, FollowerOutput, PathFollower
from firmware_py.control.mpc.follower import MpcPathFollower
from firmware_py.control.mpc.params import MpcConfig, load_mpc_config
from firmware_py.guidance.straight import StraightLine
from hal.params import replace_checked, to_mapping
from sim_bridge.s175.params import S175Params
from tools.closed_loop import ClosedLoopRun, run_s175, s175_start_state
from tools.experiments.registry import ExperimentResult, RunRecord
from tools.metrics import convergence_time, path_metrics

__all__ = [
    "CH4",
    "CONFIG",
    "N7",
    "N10",
    "Recorder",
    "Scenario",
    "mpc_config",
    "plot_runs",
    "run_mpc",
    "seed_table",
]

CONFIG = Path(__file__).resolve().parents[2] / "config"
N7 = 66.8523        # trim at 7 m/s
N10 = 95.50331709917265  # trim at 10 m/s in this model


@dataclass(frozen=True)
class Scenario:
    """Initial offset, speed and length of a path-following run on a line along north."""

    e0_m: float = 200.0
    psi0_deg: float = 0.0
    u_mps: float = 7.0
    n_rpm: float = N7
    duration_s: float = 300.0
    delta_max_deg: float = 35.0

    def as_params(self) -> dict[str, float]:
        return {"e0_m": self.e0_m, "psi_tilde0_deg": self.psi0_deg, "u0_mps": self.u_mps,
                "n_rpm": self.n_rpm, "duration_s": self.duration_s}


CH4 = Scenario()


def mpc_config(profile: str = "mpc", *, solver: dict[str, Any] | None = None,
               **overrides: Any) -> MpcConfig:
    """``config/<profile>.toml`` with validated overrides (edge units, e.g. roll_max_deg)."""
    path = CONFIG / f"{profile}.toml"
    base = load_mpc_config(path)
    if solver:
        overrides["solver"] = {**to_mapping(base.params.solver), **solver}
    if not overrides:
        return base
    return load_mpc_config(path, replace_checked(base.params, f"experiment ({path})",
                                                 **overrides))


@dataclass
class Recorder:
    """Wraps a follower and keeps its status after every step (solver statistics)."""

    inner: PathFollower
    statuses: list = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.inner.name

    @property
    def period_s(self) -> float:
        return self.inner.period_s

    def reset(self) -> None:
        self.inner.reset()
        self.statuses.clear()

    def step(self, inp: FollowerInput) -> FollowerOutput:
        out = self.inner.step(inp)
        self.statuses.append(self.inner.status())
        return out

    def status(self) -> object:
        return self.inner.status()


def _solver_metrics(statuses: list, roll_limit_rad: float | None) -> dict[str, Any]:
    if not statuses or not hasattr(statuses[-1], "solved"):
        return {}
    last = statuses[-1]
    times = np.array([s.solve_time_s for s in statuses]) * 1e3
    return {"steps": last.steps, "solved": last.solved, "infeasible_steps": last.infeasible,
            "relaxed_steps": last.relaxed, "fallback_shifted": last.fallback_shifted,
            "fallback_fdbs": last.fallback_fdbs, "fallback_centred": last.fallback_centred,
            "model_switches": last.model_switches, "iterations_max": last.iterations_max,
            "solve_ms_p50": float(np.median(times)), "solve_ms_max": float(np.max(times))}


def run_mpc(name: str, config: MpcConfig, scenario: Scenario = CH4, *,
            loads=None, fallback: PathFollower | None = None,
            extra_params: dict[str, Any] | None = None,
            follower: PathFollower | None = None) -> tuple[RunRecord, ClosedLoopRun]:
    """One MPC run on the nonlinear S175; metrics (4.21) plus constraint and solver figures.

    ``follower`` replaces the follower built from ``config`` (e.g. an instrumented one)."""
    p = config.params
    rec = follower if isinstance(follower, Recorder) else \
        Recorder(follower or MpcPathFollower(config, fallback))
    s175 = replace_checked(S175Params(), delta_max_deg=scenario.delta_max_deg)
    x0 = s175_start_state(scenario.u_mps, scenario.n_rpm, scenario.e0_m,
                          math.radians(scenario.psi0_deg))
    run = run_s175(rec, StraightLine(), x0, duration_s=scenario.duration_s, params=s175,
                   n_rpm=scenario.n_rpm, loads=loads)
    metrics: dict[str, Any] = path_metrics(run.t, run.e, run.delta, run.phi)
    limit = p.roll_max_rad if p.roll_constraint != "none" else None
    excess = float(np.max(np.abs(run.phi)) - limit) if limit is not None else None
    metrics["roll_violation_max_deg"] = None if excess is None else \
        max(0.0, math.degrees(excess))
    tail = run.t >= run.t[-1] - 100.0
    e_tail = float(np.mean(run.e[tail]))
    metrics["e_mean_last100s_m"] = e_tail
    settle = convergence_time(run.t, run.e - e_tail, 10.0)
    metrics["t_settle_s"] = None if math.isnan(settle) else settle
    metrics["speed_min_mps"] = float(np.min(run.x[:, 0]))
    metrics["n_min_rpm"], metrics["n_max_rpm"] = float(np.min(run.x[:, 9])), \
        float(np.max(run.x[:, 9]))
    metrics.update(_solver_metrics(rec.statuses, limit))
    params: dict[str, Any] = {
        "inputs": p.inputs, "model": p.model, "ts_s": p.ts_s, "horizon": p.horizon,
        "c1": p.c1, "c2": p.c2, "c3": p.c3, "roll_constraint": p.roll_constraint,
        "roll_max_deg": round(math.degrees(p.roll_max_rad), 9)
        if p.roll_constraint != "none" else None,
        "delta_max_deg": round(math.degrees(p.delta_max_rad), 9), **scenario.as_params(),
        **(extra_params or {})}
    series = {"t": run.t, "e": run.e, "psi_tilde": run.psi_tilde, "phi": run.phi,
              "delta": run.delta, "n": run.x[:, 9], "u": run.x[:, 0]}
    return RunRecord(name, params, metrics, series), run


def seed_table(rows: dict[str, tuple[float, float, float]]) -> dict[str, dict[str, float]]:
    """The seed's (phi_max, phi_RMS, t_con) rows as a JSON-friendly note."""
    return {k: {"roll_max_deg": a, "roll_rms_deg": b, "t_con_s": c}
            for k, (a, b, c) in rows.items()}


def plot_runs(result: ExperimentResult, path: Path, *, extra: str | None = None) -> None:
    """e, psi_tilde, roll and rudder (and one extra series) of every run against time."""
    from tools.cli.common import new_figure, save_figure

    keys = ["e", "psi_tilde", "phi", "delta"] + ([extra] if extra else [])
    labels = {"e": "e [m]", "psi_tilde": "psi_tilde [deg]", "phi": "roll [deg]",
              "delta": "rudder [deg]", "n": "shaft [rpm]", "u": "u [m/s]", "r": "r [deg/s]"}
    fig, axes = new_figure(len(keys), 1, size=(9.0, 2.2 * len(keys)))
    for run in result.runs:
        s = run.series
        for ax, key in zip(axes[:, 0], keys, strict=True):
            y = s[key]
            if key in ("psi_tilde", "phi", "delta", "r"):
                y = np.degrees(y)
            ax.plot(s["t"], y, label=run.name, lw=1.0)
            ax.set_ylabel(labels[key])
    axes[0, 0].legend(fontsize=7, ncol=3)
    axes[-1, 0].set_xlabel("t [s]")
    axes[0, 0].set_title(result.experiment)
    save_figure(fig, path)
