"""Onboard loop speed and real-time behaviour (issue 5 benchmark).

(a) lock-step SIL with the 1 kHz inner loops, FDBS inline and the log written: seconds of
    boat time per wall second (target >= 20x), beside the simulated boat alone (the HAL
    stepped at 1 kHz with fixed commands, no loop) measured in the same run;
(b) ``WAVEPILOT_BENCH_RT_S`` (default 60) seconds of the loop in real-time mode (wall clock,
    SCHED_FIFO/mlockall/gc.freeze where permitted, follower in its own process, log writer
    process): wake-up lateness p50, p99, p99.9, max and deadline misses, each beside a minimal
    reference loop (the same sleep-then-spin clock, no work) run for as long in the same run.
    Lateness depends on the kernel and the load: on a shared desktop kernel these figures are
    noisy; on the boat (PREEMPT_RT, isolated core) re-measure.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

from firmware_py.config import load_onboard_params
from firmware_py.rt import setup_realtime, undo_realtime
from firmware_py.tasks import LatenessHistogram
from hal.clock import MonotonicClock
from hal.types import ActuatorCmd
from sim_bridge.boat.hal import SimHal
from tools.bench.core import Result
from tools.telemetry.scenarios import load_scenario
from tools.telemetry.sil import run_sil

__all__ = ["run"]

LOCKSTEP_S = 60.0


def _sim_only_speed(seconds: float) -> float:
    scenario = load_scenario("line")
    hal = SimHal.open(world=scenario.world)
    cmd = ActuatorCmd(0.0, 0.5, 0.5, 6.4, 6.4)
    n = round(seconds / 0.001)
    t0 = time.perf_counter()
    for k in range(1, n + 1):
        hal.clock.sleep_until(k * 0.001)
        hal.read_sensors()
        hal.write_actuators(cmd)
    return seconds / (time.perf_counter() - t0)


def _reference(seconds: float, spin_s: float, tick_s: float) -> tuple[LatenessHistogram, int]:
    """Sleep-and-spin only: the floor any 1 kHz Python loop sits on."""
    clock = MonotonicClock(spin_s)
    hist, misses = LatenessHistogram(), 0
    t0 = clock.now() + 0.002
    for k in range(round(seconds / tick_s)):
        deadline = t0 + k * tick_s
        late = clock.sleep_until(deadline) - deadline
        hist.add(late)
        if late >= tick_s:
            misses += 1
    return hist, misses


def _lockstep(folder: Path) -> list[Result]:
    scenario = load_scenario("line")
    res = run_sil(scenario, duration_s=LOCKSTEP_S, log_path=folder / "lockstep.wplog")
    speed = res.summary["speed_x_realtime"]
    sim = _sim_only_speed(10.0)
    return [Result("lock-step SIL, 1 kHz loop + FDBS + log", speed, sim, "x",
                   "sim boat alone", ">= 20x real time", speed >= 20.0, higher_is_better=True)]


def _realtime(folder: Path, seconds: float) -> list[Result]:
    params = load_onboard_params()
    report = setup_realtime(params.rt)
    try:
        ref, ref_miss = _reference(seconds, params.loop.spin_s, params.loop.tick_s)
    finally:
        undo_realtime(report)
    res = run_sil(load_scenario("line"), duration_s=seconds, realtime=True,
                  log_path=folder / "realtime.wplog")
    s = res.summary
    lat = s["lateness_us"]
    misses = s["overruns"] + s["missed_ticks"]
    fifo = "SCHED_FIFO" if report.sched_fifo else "normal priority"
    base = f"sleep-and-spin reference ({fifo})"
    out = [Result(f"real-time loop {seconds:g} s: lateness {q}", lat[k], ref.summary()[k], "us",
                  base) for q, k in (("p50", "p50_us"), ("p99", "p99_us"),
                                     ("p99.9", "p999_us"), ("max", "max_us"))]
    out.append(Result(f"real-time loop {seconds:g} s: deadline misses", float(misses),
                      float(ref_miss), "ticks", base))
    for w in report.warnings + tuple(s["warnings"]):
        print(f"   warning: {w}")
    print("   tasks: " + ", ".join(f"{t['name']} mean {t['exec_mean_us']:.1f} us max "
                                    f"{t['exec_max_us']:.0f} us" for t in s["tasks"]))
    return out


def run() -> list[Result]:
    seconds = float(os.environ.get("WAVEPILOT_BENCH_RT_S", "60"))
    with tempfile.TemporaryDirectory(prefix="wavepilot-bench-") as tmp:
        folder = Path(tmp)
        return _lockstep(folder) + _realtime(folder, seconds)
