"""Closed-loop path following on the S175 test-bed: plant + path + any ``PathFollower``.

The plant is integrated at ``dt_s``; the follower runs every ``period_s`` (zero-order hold)
on errors computed from the true state, optionally with measurement noise on (e, psi_tilde, r)
(Fig. 3.4) and an execution delay (Fig. 3.3). Wave loads come in through ``loads``.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from firmware_py.control.base import FollowerInput, PathFollower
from firmware_py.guidance.base import Path
from sim_bridge.s175.params import S175Params
from sim_bridge.s175.simulator import ExternalLoads, S175Simulator

__all__ = ["ClosedLoopRun", "MeasurementNoise", "run_s175", "s175_start_state"]


@dataclass(frozen=True, slots=True)
class MeasurementNoise:
    """White noise standard deviations on the signals the follower uses."""

    e_m: float = 0.0
    psi_tilde_rad: float = 0.0
    r_radps: float = 0.0


@dataclass(frozen=True)
class ClosedLoopRun:
    """Histories at the plant step: t, state x (K, 10), errors e/psi_tilde, commands."""

    t: np.ndarray
    x: np.ndarray
    e: np.ndarray
    psi_tilde: np.ndarray
    delta_c: np.ndarray
    n_c: np.ndarray

    @property
    def delta(self) -> np.ndarray:
        return self.x[:, 8]

    @property
    def phi(self) -> np.ndarray:
        return self.x[:, 7]


def s175_start_state(u_mps: float, n_rpm: float, e0_m: float, psi_tilde0_rad: float,
                     path_chi_rad: float = 0.0) -> list[float]:
    """Straight running at ``u`` with offset ``e0`` from a line through the origin along chi."""
    c, s = math.cos(path_chi_rad), math.sin(path_chi_rad)
    return [u_mps, 0.0, 0.0, -s * e0_m, c * e0_m, path_chi_rad + psi_tilde0_rad, 0.0, 0.0,
            0.0, n_rpm]


def run_s175(controller: PathFollower, path: Path, x0: Sequence[float], *, duration_s: float,
             params: S175Params, n_rpm: float, dt_s: float = 0.1,
             loads: ExternalLoads | None = None, delay_s: float = 0.0,
             noise: MeasurementNoise | None = None, seed: int = 0) -> ClosedLoopRun:
    """Simulate ``duration_s`` of closed-loop path following; returns the histories."""
    ratio = controller.period_s / dt_s
    every = round(ratio)
    if every < 1 or abs(ratio - every) > 1e-9:
        raise ValueError(f"controller period {controller.period_s} s must be a multiple of the "
                         f"plant step {dt_s} s")
    lag = round(delay_s / dt_s)
    rng = np.random.default_rng(seed)
    sim = S175Simulator(params, x0, dt_s, loads=loads)
    controller.reset()
    path.reset()
    steps = round(duration_s / dt_s)
    t = np.empty(steps + 1)
    xs = np.empty((steps + 1, 10))
    es, pts, dcs, ncs = (np.empty(steps + 1) for _ in range(4))
    pending: deque[tuple[int, float, float]] = deque()  # (apply at step, delta_c, n_c)
    cmd = (0.0, n_rpm)
    for k in range(steps + 1):
        x = sim.x
        err = path.errors(x[3], x[4], x[5])
        t[k], xs[k], es[k], pts[k] = sim.t, x, err.e_m, err.psi_tilde_rad
        if k % every == 0:
            e, pt, r = err.e_m, err.psi_tilde_rad, x[2]
            if noise is not None:
                e += noise.e_m * rng.standard_normal()
                pt += noise.psi_tilde_rad * rng.standard_normal()
                r += noise.r_radps * rng.standard_normal()
            out = controller.step(FollowerInput(
                t_s=sim.t, e_m=e, psi_tilde_rad=pt, u_mps=x[0], r_radps=r, v_mps=x[1],
                p_radps=x[6], phi_rad=x[7], kappa_1pm=err.kappa_1pm, delta_rad=x[8],
                n_rpm=x[9]))
            pending.append((k + lag, out.delta_c_rad,
                            n_rpm if out.n_c_rpm is None else out.n_c_rpm))
        while pending and pending[0][0] <= k:
            cmd = pending.popleft()[1:]
        dcs[k], ncs[k] = cmd
        if k < steps:
            sim.step(*cmd)
    return ClosedLoopRun(t, xs, es, pts, dcs, ncs)
