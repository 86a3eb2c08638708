"""Software in the loop: the onboard loop (firmware_py.main) against the simulated boat.

``run_sil`` opens the ``sim`` backend through the HAL registry, like the boat opens ``hw``,
runs the loop for the scenario's duration, and judges the run on the *truth* channel, which
the onboard code never sees. Metrics (SI; ``rudder_max_deg`` in degrees as named):

* ``t_con_s``: time from the first AUTO entry until the true |e| stays below the scenario's
  ``converge_m`` for the rest of that AUTO interval (``tools.metrics.convergence_time``);
  None if it never does;
* ``xte_rms_m``: RMS of the true cross-track error over all AUTO time, excluding the first
  ``t_con_s`` after the first entry (the approach); ``xte_final_m``: true e at the last AUTO
  sample; ``rudder_max_deg``: largest true rudder angle, either rudder, whole run.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from firmware_py.config import DEFAULT_ONBOARD_CONFIG, load_onboard_params
from firmware_py.main import Onboard, build_path, open_onboard
from firmware_py.rt import setup_realtime
from hal.params import replace_checked
from hal.types import Mode
from sim_bridge.boat.params import DEFAULT_SIM_CONFIG
from sim_bridge.boat.truth import TruthTrace
from tools.metrics import convergence_time
from tools.telemetry.scenarios import Scenario

__all__ = ["SilRun", "auto_intervals", "run_sil", "true_cross_track"]

CHUNK_TICKS = 1000


@dataclass
class SilRun:
    """Summary (the JSON of ``wavepilot sil``), truth trace, and the closed system."""

    summary: dict[str, Any]
    truth: TruthTrace
    e_true: np.ndarray
    onboard: Onboard


def true_cross_track(scenario: Scenario, truth: TruthTrace) -> np.ndarray:
    """e of the true pose against a fresh copy of the path (way-point progress replayed)."""
    path = build_path(scenario.mission)
    return np.array([path.errors(x, y, p).e_m
                     for x, y, p in zip(truth.x_m, truth.y_m, truth.psi_rad, strict=True)])


def auto_intervals(transitions: list[Any], t_end: float) -> list[tuple[float, float]]:
    """[(t_enter, t_leave)] of every AUTO interval."""
    out, start = [], None
    for tr in transitions:
        if tr.to_mode == "AUTO":
            start = tr.t_s
        elif tr.from_mode == "AUTO" and start is not None:
            out.append((start, tr.t_s))
            start = None
    if start is not None:
        out.append((start, t_end))
    return out


def _metrics(scenario: Scenario, truth: TruthTrace, e: np.ndarray,
             intervals: list[tuple[float, float]]) -> dict[str, Any]:
    t = truth.t_s
    rudder = np.maximum(np.abs(truth.rudder_port_rad), np.abs(truth.rudder_stbd_rad))
    out: dict[str, Any] = {"xte_rms_m": None, "xte_final_m": None, "t_con_s": None,
                           "rudder_max_deg": math.degrees(float(rudder.max()))}
    if not intervals:
        return out
    in_auto = np.zeros(len(t), bool)
    for a, b in intervals:
        in_auto |= (t >= a) & (t < b)
    if not in_auto.any():
        return out
    a0, b0 = intervals[0]
    first = (t >= a0) & (t < b0)
    t_con_abs = convergence_time(t[first], e[first], scenario.converge_m) \
        if first.sum() > 1 else math.nan
    approach = first & (t < (b0 if math.isnan(t_con_abs) else t_con_abs))
    settled = in_auto & ~approach
    sel = settled if settled.any() else in_auto
    out["t_con_s"] = None if math.isnan(t_con_abs) else t_con_abs - a0
    out["xte_rms_m"] = float(np.sqrt(np.mean(e[sel] ** 2)))
    out["xte_final_m"] = float(e[np.flatnonzero(in_auto)[-1]])
    return out


def run_sil(scenario: Scenario, *, duration_s: float | None = None,
            log_path: str | Path | None = None, realtime: bool = False,
            onboard_config: str | Path = DEFAULT_ONBOARD_CONFIG,
            sim_config: str | Path = DEFAULT_SIM_CONFIG, rt_setup: bool = True,
            keep_open: bool = False, follower: str | None = None) -> SilRun:
    """Run ``scenario``; in real time the loop process takes the RT settings it may."""
    duration = scenario.duration_s if duration_s is None else duration_s
    if not duration > 0.0:
        raise ValueError(f"duration must be positive, got {duration!r}")
    params = load_onboard_params(onboard_config)
    if follower is not None:
        params = replace_checked(params, "command line", follower=follower)
    if realtime and not rt_setup:
        params = replace_checked(params, rt={**_rt_off(params)})
    onboard = open_onboard(onboard_config, params=params, mission=scenario.mission,
                           hal_options={"world": scenario.world, "config": sim_config},
                           log_path=log_path, realtime=realtime,
                           header_extra={"scenario": scenario.name})
    loop = onboard.loop
    try:
        warnings: list[str] = []
        if realtime and rt_setup:
            onboard.rt = setup_realtime(params.rt)
            warnings = list(onboard.rt.warnings)
        ticks = round(duration / loop.tick_s)
        if realtime:  # the sim world starts now, not when the HAL was opened
            onboard.hal.clock.restart()  # type: ignore[attr-defined]
        wall0 = time.perf_counter()
        while loop.k < ticks and not loop.stopped:  # boat time: missed ticks count too
            loop.run_ticks(min(CHUNK_TICKS, ticks - loop.k))
        wall = time.perf_counter() - wall0
        overflow = onboard.sink.overflow
    finally:
        if not keep_open:
            onboard.close()
    truth = onboard.hal.truth_trace()  # type: ignore[attr-defined]
    e = true_cross_track(scenario, truth)
    summary = _summary(scenario, duration, onboard, truth, e, wall, realtime, log_path)
    summary.update(warnings=warnings, log_overflow=overflow)
    return SilRun(summary, truth, e, onboard)


def _rt_off(params: Any) -> dict[str, Any]:
    from hal.params import to_mapping

    m = to_mapping(params.rt)
    m.update(sched_fifo=False, mlockall=False, gc_freeze=False)
    return m


def _summary(scenario: Scenario, duration: float, onboard: Onboard, truth: TruthTrace,
             e: np.ndarray, wall_s: float, realtime: bool,
             log_path: str | Path | None) -> dict[str, Any]:
    loop = onboard.loop
    transitions = loop.modes.transitions
    intervals = auto_intervals(transitions, float(truth.t_s[-1]) + 1e-9)
    return {
        "scenario": scenario.name, "duration_s": duration,
        **_metrics(scenario, truth, e, intervals),
        "modes": [{"t_s": tr.t_s, "from": tr.from_mode, "to": tr.to_mode,
                   "reason": tr.reason} for tr in transitions],
        "failsafes": [{"t_s": ev.t_s, "kind": ev.kind, "action": ev.action,
                       "detail": ev.detail} for ev in loop.events.failsafes],
        "refusals": [{"t_s": r.t_s, "reason": r.reason} for r in loop.modes.refusals],
        "ticks": loop.ticks, "overruns": loop.overruns, "missed_ticks": loop.missed_ticks,
        "log": None if log_path is None else str(log_path),
        "final_mode": Mode(loop.mode).name, "realtime": realtime,
        "tank_y_max_m": float(abs(truth.y_m).max()),  # MHL tank walls at +/-3.35 m
        "wall_s": wall_s, "speed_x_realtime": duration / wall_s if wall_s > 0 else None,
        "lateness_us": loop.hist.summary(),
        "follower_late": loop.runner.late,
        "tasks": [{"name": s.name, "runs": s.runs, "budget_us": s.budget_us,
                   "overruns": s.overruns, "exec_max_us": s.exec_max_us,
                   "exec_mean_us": s.exec_mean_us} for s in loop.tasks.stats()],
    }
