"""S175 model speed: per-call cost of f and a 600 s RK4 run, beside solve_ivp on the same f."""

from __future__ import annotations

import math

from scipy.integrate import solve_ivp

from sim_bridge.s175.model import f, make_core
from sim_bridge.s175.params import S175Params
from sim_bridge.s175.simulator import S175Simulator, initial_state
from tools.bench.core import Result, best_of, per_call_us

__all__ = ["run"]

N7 = 66.8523


def run() -> list[Result]:
    params = S175Params()
    x0 = initial_state(7.0, N7)
    core = make_core(params)
    dc = math.radians(20.0)
    args = (*x0, dc, N7, 0.0, 0.0, 0.0, 0.0)
    core_us = per_call_us(lambda: core(*args), 20000)
    f_us = per_call_us(lambda: f(0.0, x0, (dc, N7), params), 20000)

    def rk4_run() -> None:
        sim = S175Simulator(params, x0, 0.1)
        for _ in range(6000):
            sim.step(dc, N7)

    def ivp_free() -> None:  # one adaptive solve: only possible with a constant command
        sol = solve_ivp(lambda t, y: f(t, y, (dc, N7), params), (0.0, 600.0), x0,
                        method="RK45", rtol=1e-6, atol=1e-8)
        assert sol.success

    def ivp_sampled() -> None:  # what a sampled controller needs: restart every 0.1 s
        y = list(x0)
        for k in range(6000):
            sol = solve_ivp(lambda t, z: f(t, z, (dc, N7), params), (0.1 * k, 0.1 * k + 0.1),
                            y, method="RK45", rtol=1e-6, atol=1e-8)
            y = sol.y[:, -1]

    t_rk4 = best_of(rk4_run, 3)
    t_free = best_of(ivp_free, 3)
    t_sampled = best_of(ivp_sampled, 1)
    return [
        Result("f per call (scalar core)", core_us, f_us, "us", "f() numpy wrapper"),
        Result("600 s S175 run, RK4 h=0.1 s", t_rk4, t_sampled, "s",
               "solve_ivp restarted each 0.1 s", "< 0.6 s (1000x real time)", t_rk4 < 0.6),
        Result("600 s run, constant rudder", t_rk4, t_free, "s",
               "solve_ivp adaptive, one call"),
        Result("600 s run, real-time factor", 600.0 / t_rk4, 600.0 / t_sampled, "x",
               "solve_ivp sampled", ">= 1000x", 600.0 / t_rk4 >= 1000, higher_is_better=True),
    ]
