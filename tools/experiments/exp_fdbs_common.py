"""Shared pieces of the FDBS experiments: profiles, the S175 and linear runs, records, plots.

No experiment is registered here. Choices where the seed is silent (docs/fdbs.md):
the reference initial condition of Figures 3.1 and 3.3-3.5 is (e, psi_tilde) = (500 m,
-45 deg), the middle case of Figure 3.2; the S175 plant's steering gear and the follower's
limiter use the same limits; the "linear model" of Figure 3.1 is (2.23)-(2.24) with the
S175's own a11 .. b2 (Table 4.2 M1 sub-block), the kinematics (1.2)-(1.3) and the same
rudder actuator (2.17).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path

import numpy as np

from firmware_py.control.base import FollowerInput, PathFollower
from firmware_py.control.profiles import Profile, load_profile
from firmware_py.guidance.straight import StraightLine
from sim_bridge.s175.params import S175Params
from tools.closed_loop import ClosedLoopRun, MeasurementNoise, run_s175, s175_start_state
from tools.experiments.registry import ExperimentResult, RunRecord
from tools.metrics import path_metrics

__all__ = ["CONFIG", "N7", "REFERENCE_IC", "LinearRun", "plant_params", "plot_runs",
           "profile", "record", "run_linear", "run_s175_case", "s175_linear_2dof"]

CONFIG = Path(__file__).resolve().parents[2] / "config"
N7 = 66.8523  # trim shaft speed at 7 m/s (shared/data/s175_son_nomoto.md)
REFERENCE_IC = (500.0, math.radians(-45.0))  # (e0, psi_tilde0), the middle case of Fig. 3.2


@lru_cache(maxsize=8)
def profile(name: str) -> Profile:
    """``config/fdbs_<name>.toml``."""
    return load_profile(CONFIG / f"fdbs_{name}.toml")


def plant_params(prof: Profile) -> S175Params:
    """The S175 steering gear with the profile's rudder limits."""
    return replace(S175Params(), delta_max_rad=prof.rudder.delta_max_rad,
                   delta_rate_max_radps=prof.rudder.delta_rate_max_radps)


def record(name: str, params: dict, t: np.ndarray, e: np.ndarray, psi_tilde: np.ndarray,
           delta: np.ndarray, phi: np.ndarray | None, threshold_m: float = 10.0) -> RunRecord:
    """Metrics and plot series of one run (rudder metrics from the actual rudder angle)."""
    metrics = path_metrics(t, e, delta, phi, threshold_m=threshold_m)
    series = {"t": t, "e": e, "psi_tilde": psi_tilde, "delta": delta}
    if phi is not None:
        series["phi"] = phi
    return RunRecord(name, params, metrics, series)


def run_s175_case(ctrl: PathFollower, prof: Profile, e0_m: float, psi0_rad: float,
                  duration_s: float, *, u_mps: float = 7.0, n_rpm: float = N7,
                  delay_s: float = 0.0, noise: MeasurementNoise | None = None, seed: int = 0,
                  loads=None) -> ClosedLoopRun:
    """A straight-line run on the nonlinear S175 from (e0, psi_tilde0)."""
    x0 = s175_start_state(u_mps, n_rpm, e0_m, psi0_rad)
    return run_s175(ctrl, StraightLine(), x0, duration_s=duration_s, params=plant_params(prof),
                    n_rpm=n_rpm, delay_s=delay_s, noise=noise, seed=seed, loads=loads)


@lru_cache(maxsize=2)
def s175_linear_2dof(u_mps: float = 7.0) -> tuple[float, float, float, float, float, float]:
    """(a11, a12, a21, a22, b1, b2) of (2.23)-(2.24): the v, r block of Table 4.2 M1."""
    from tools.linearize import find_equilibrium, linearize

    lm = linearize(S175Params(), find_equilibrium(S175Params(), delta_rad=0.0, u_mps=u_mps))
    A, B = lm.A, lm.B
    return (float(A[0, 0]), float(A[0, 1]), float(A[1, 0]), float(A[1, 1]),
            float(B[0, 0]), float(B[1, 0]))


@dataclass(frozen=True)
class LinearRun:
    t: np.ndarray
    e: np.ndarray
    psi_tilde: np.ndarray
    delta: np.ndarray


def _linear_rhs(coef, u: float, params: S175Params) -> Callable[..., list[float]]:
    a11, a12, a21, a22, b1, b2 = coef
    dmax, rate, inv_td = params.delta_max_rad, params.delta_rate_max_radps, 1 / params.t_delta_s

    def rhs(z: list[float], delta_c: float) -> list[float]:
        _e, pt, v, r, d = z
        ddot = (min(max(delta_c, -dmax), dmax) - d) * inv_td          # (2.17)
        ddot = min(max(ddot, -rate), rate)
        return [u * math.sin(pt) + v * math.cos(pt), r,               # (1.2), (1.3)
                a11 * v + a12 * r + b1 * d, a21 * v + a22 * r + b2 * d, ddot]  # (2.23)-(2.24)

    return rhs


def run_linear(ctrl: PathFollower, prof: Profile, e0_m: float, psi0_rad: float,
               duration_s: float, *, u_mps: float = 7.0, dt_s: float = 0.1) -> LinearRun:
    """The same follower on the 2-DoF linear model (RK4, zero-order hold like run_s175)."""
    rhs = _linear_rhs(s175_linear_2dof(u_mps), u_mps, plant_params(prof))
    every = round(ctrl.period_s / dt_s)
    if every < 1 or abs(ctrl.period_s / dt_s - every) > 1e-9:
        raise ValueError(f"controller period {ctrl.period_s} s must be a multiple of {dt_s} s")
    ctrl.reset()
    steps = round(duration_s / dt_s)
    z = [e0_m, psi0_rad, 0.0, 0.0, 0.0]
    out = np.empty((steps + 1, 4))
    cmd = 0.0
    for k in range(steps + 1):
        if k % every == 0:
            cmd = ctrl.step(FollowerInput(k * dt_s, z[0], z[1], u_mps, z[3], z[2],
                                          delta_rad=z[4])).delta_c_rad
        out[k] = (k * dt_s, z[0], z[1], z[4])
        if k < steps:
            k1 = rhs(z, cmd)
            k2 = rhs([a + 0.5 * dt_s * b for a, b in zip(z, k1, strict=True)], cmd)
            k3 = rhs([a + 0.5 * dt_s * b for a, b in zip(z, k2, strict=True)], cmd)
            k4 = rhs([a + dt_s * b for a, b in zip(z, k3, strict=True)], cmd)
            z = [a + dt_s / 6 * (b + 2 * c + 2 * d + f)
                 for a, b, c, d, f in zip(z, k1, k2, k3, k4, strict=True)]
    return LinearRun(out[:, 0], out[:, 1], out[:, 2], out[:, 3])


def plot_runs(result: ExperimentResult, path: Path, *, title: str = "",
              e_unit: str = "m") -> None:
    """e, psi_tilde and rudder angle of every run against time."""
    from tools.cli.common import new_figure, save_figure

    has_phi = any("phi" in r.series for r in result.runs)
    fig, axes = new_figure(4 if has_phi else 3, 1, size=(9.0, 9.0 if has_phi else 7.5))
    for r in result.runs:
        s = r.series
        axes[0][0].plot(s["t"], s["e"], label=r.name)
        axes[1][0].plot(s["t"], np.degrees(s["psi_tilde"]))
        axes[2][0].plot(s["t"], np.degrees(s["delta"]))
        if has_phi and "phi" in s:
            axes[3][0].plot(s["t"], np.degrees(s["phi"]))
    labels = [f"e [{e_unit}]", "psi_tilde [deg]", "rudder [deg]", "roll [deg]"]
    for ax, lab in zip(axes[:, 0], labels, strict=False):
        ax.set_ylabel(lab)
        ax.grid(True, alpha=0.3)
    axes[-1][0].set_xlabel("t [s]")
    axes[0][0].legend(fontsize=7)
    axes[0][0].set_title(title or result.experiment)
    save_figure(fig, path)
