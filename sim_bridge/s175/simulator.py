"""Thin stateful simulator around the pure S175 model: fixed-step RK4 (default) or solve_ivp.

External loads come from an optional ``loads(t, x) -> (X, Y, K, N)`` callable (a wave field,
Section 2.3); calm water is the same code with ``loads=None``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from sim_bridge.rk4 import Rk4Plant
from sim_bridge.s175.model import N_STATES, ModelDomainError, make_core
from sim_bridge.s175.params import S175Params

__all__ = ["ExternalLoads", "S175Simulator", "Trajectory", "initial_state"]

ExternalLoads = Callable[[float, Sequence[float]], Sequence[float]]


def initial_state(u_mps: float, n_rpm: float, *, psi_rad: float = 0.0, x_m: float = 0.0,
                  y_m: float = 0.0, delta_rad: float = 0.0) -> list[float]:
    """A straight-running initial state ``[u v r x y psi p phi delta n]``."""
    return [u_mps, 0.0, 0.0, x_m, y_m, psi_rad, 0.0, 0.0, delta_rad, n_rpm]


@dataclass(frozen=True, slots=True)
class Trajectory:
    """A recorded run: ``t`` (K,), ``x`` (K, 10), ``u`` (K, 2) commands held over each step."""

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray


class S175Simulator(Rk4Plant):
    """Advance the S175 state by ``dt`` per ``step``; ``t`` and ``x`` are its only state."""

    def __init__(self, params: S175Params, x0: Sequence[float], dt: float = 0.1, *,
                 loads: ExternalLoads | None = None, t0: float = 0.0,
                 method: Literal["rk4", "solve_ivp"] = "rk4") -> None:
        if method not in ("rk4", "solve_ivp"):
            raise ValueError(f"S175 simulator: method must be 'rk4' or 'solve_ivp', got {method!r}")
        super().__init__(make_core(params), x0, dt, loads, t0, name="S175", n_states=N_STATES,
                         n_loads=4, domain_error=ModelDomainError)
        self.params, self.method = params, method

    def step(self, delta_c: float, n_c: float) -> list[float]:
        """One step with the commands held (zero-order hold); returns the new state."""
        if self.method == "solve_ivp":
            return self._step_ivp(delta_c, n_c)
        return self._rk4((delta_c, n_c))

    def _step_ivp(self, delta_c: float, n_c: float) -> list[float]:
        from scipy.integrate import solve_ivp

        core = self._core

        def rhs(t: float, y: np.ndarray) -> list[float]:
            return list(core(*y, delta_c, n_c, *self._tau(t, y)))

        sol = solve_ivp(rhs, (self.t, self.t + self.dt), self.x, method="RK45",
                        rtol=1e-8, atol=1e-10)
        if not sol.success:
            raise ModelDomainError(f"S175: solve_ivp failed at t={self.t}: {sol.message}")
        self.x = [float(v) for v in sol.y[:, -1]]
        self.t += self.dt
        return self.x

    def run(self, duration_s: float,
            command: Callable[[float, Sequence[float]], tuple[float, float]]) -> Trajectory:
        """Run for ``duration_s`` with ``command(t, x) -> (delta_c, n_c)`` sampled each step."""
        steps = round(duration_s / self.dt)
        t = np.empty(steps + 1)
        xs = np.empty((steps + 1, N_STATES))
        us = np.zeros((steps + 1, 2))
        t[0], xs[0] = self.t, self.x
        for k in range(steps):
            dc, nc = command(self.t, self.x)
            us[k] = dc, nc
            self.step(dc, nc)
            t[k + 1], xs[k + 1] = self.t, self.x
        us[-1] = us[-2] if steps else us[-1]
        return Trajectory(t, xs, us)
