"""Wave-field speed: one load evaluation (200 components) and a 1000 s S175 run in waves,
each beside the naive per-component Python loop (``sim_bridge.waves.naive``) in the same run."""

from __future__ import annotations

import math

from sim_bridge.s175.params import S175Params
from sim_bridge.s175.simulator import S175Simulator, initial_state
from sim_bridge.waves.field import sea_state_5
from sim_bridge.waves.free_roll import shaft_rpm_for_speed
from sim_bridge.waves.naive import naive_first_order
from tools.bench.core import Result, best_of, per_call_us

__all__ = ["run"]

NAIVE_RUN_S = 20.0  # the naive loads are ~150x slower: time a shorter run, compare rates


def _run_in_waves(loads, duration_s: float, n_rpm: float) -> None:
    sim = S175Simulator(S175Params(), initial_state(10.0, n_rpm), 0.1, loads=loads)
    for _ in range(round(duration_s / 0.1)):
        sim.step(0.0, n_rpm)


def run() -> list[Result]:
    field = sea_state_5(math.pi / 2, seed=1, components=200, spreading="cos-n")
    x = [10.0, 0.1, 0.001, 1500.0, -300.0, 0.4, 0.0, 0.02, 0.0, 95.5]
    comps, raos = field.components, field.raos
    fast_us = per_call_us(lambda: field(123.4, x), 20000)
    naive_us = per_call_us(lambda: naive_first_order(comps, raos, 123.4, x), 20, repeat=3)
    n_rpm = shaft_rpm_for_speed(S175Params(), 10.0, field.drift_model.loads(10.0, 0.5 * math.pi)[0])

    def naive_loads(t, s):  # the same first-order sum, looped, plus the same drift
        X, Y, K, N = naive_first_order(comps, raos, t, s)
        f1, f2, f6 = field.drift_model.loads(s[0], 0.5 * math.pi - s[5])
        return X + f1, Y + f2, K, N + f6

    t_fast = best_of(lambda: _run_in_waves(field, 1000.0, n_rpm), 3)
    t_naive = best_of(lambda: _run_in_waves(naive_loads, NAIVE_RUN_S, n_rpm), 1)
    t_calm = best_of(lambda: _run_in_waves(None, 1000.0, n_rpm), 3)
    rt_fast, rt_naive = 1000.0 / t_fast, NAIVE_RUN_S / t_naive
    return [
        Result("wave loads per call, N=200 (cos-n)", fast_us, naive_us, "us",
               "naive per-component loop", "<= 50 us", fast_us <= 50.0),
        Result("1000 s S175 run in waves, RK4 h=0.1 s", t_fast, t_naive * 1000.0 / NAIVE_RUN_S,
               "s", f"naive loads (from a {NAIVE_RUN_S:g} s run)", "<= 2 s", t_fast <= 2.0),
        Result("  real-time factor in waves", rt_fast, rt_naive, "x",
               "naive loads", ">= 500x", rt_fast >= 500.0, higher_is_better=True),
        Result("  same run in calm water", t_calm, t_fast, "s", "in waves"),
    ]
