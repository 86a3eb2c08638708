"""The Nomoto heading test-bed of Sec. 6.4.2: a continuous plant, a disturbance, any follower.

Plant (6.31)-(6.32) with a yaw-acceleration disturbance d(t) (rad/s^2) on r_dot, integrated
exactly by a fine ZOH (h = 0.01 s, d at the midpoint); the controller runs every T_s on the
sampled (r, psi - psi_d). The seed gives no disturbance magnitudes; ours are declared
parameters (``Disturbance``, ``DisturbanceCase``) with values in config/dcmpc_disturbances.toml,
chosen in docs/mpc.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.linalg import expm

from firmware_py.control.base import FollowerInput, PathFollower
from firmware_py.control.mpc.dcmpc import DcMpcParams
from hal.params import from_mapping, param, read_toml

__all__ = ["DISTURBANCE_CONFIG", "Disturbance", "DisturbanceCase", "NomotoRun",
           "heading_metrics", "load_disturbance_cases", "simulate_nomoto"]

DISTURBANCE_CONFIG = Path(__file__).resolve().parents[2] / "config" / "dcmpc_disturbances.toml"


@dataclass(frozen=True, slots=True)
class Disturbance:
    """d(t) = bias + amplitude sin(omega t), rad/s^2 on r_dot."""

    bias_radps2: float = param(0.0, "rad/s^2", (-0.1, 0.1), "constant part of d(t)")
    amplitude_radps2: float = param(0.0, "rad/s^2", (0.0, 0.1), "amplitude of the sinusoid")
    omega_radps: float = param(0.0, "rad/s", (0.0, 10.0), "frequency of the sinusoid")

    def __call__(self, t: float) -> float:
        return self.bias_radps2 + self.amplitude_radps2 * math.sin(self.omega_radps * t)


@dataclass(frozen=True, slots=True)
class DisturbanceCase:
    """One disturbance of the Table 6.1 study: d(t), the bound E of (6.10), the run length."""

    disturbance: Disturbance = field(default_factory=Disturbance)
    e_bound_radps: float = param(0.0, "rad/s", (0.0, 0.1), "E = max(C eps) in (6.10)")
    duration_s: float = param(300.0, "s", (1.0, 1e5), "simulated time")


def load_disturbance_cases(path: str | Path = DISTURBANCE_CONFIG) -> dict[str, DisturbanceCase]:
    """Every table of the file is one case (``const``, ``sin``), strictly checked."""
    data = read_toml(path)
    return {name: from_mapping(DisturbanceCase, table, str(path), name + ".")
            for name, table in data.items()}


@dataclass(frozen=True)
class NomotoRun:
    t: np.ndarray        # controller samples
    r: np.ndarray
    psi_err: np.ndarray  # psi - psi_d
    delta: np.ndarray


def simulate_nomoto(controller: PathFollower, params: DcMpcParams, disturbance: Disturbance,
                    *, psi_d_rad: float, duration_s: float, h_s: float = 0.01) -> NomotoRun:
    """Heading change from psi = 0 to ``psi_d`` on the Nomoto plant with ``disturbance``."""
    every = round(params.ts_s / h_s)
    Ac = np.array([[params.a_1ps, 0.0], [1.0, 0.0]])
    aug = np.zeros((4, 4))
    aug[:2, :2], aug[:2, 2] = Ac, (params.b_1ps2, 0.0)
    aug[:2, 3] = (1.0, 0.0)
    phi = expm(aug * h_s)
    Ah, Bh, Gh = phi[:2, :2], phi[:2, 2], phi[:2, 3]
    controller.reset()
    x = np.array([0.0, -psi_d_rad])  # (r, psi - psi_d)
    rows, delta, t = [], 0.0, 0.0
    for k in range(round(duration_s / h_s) + 1):
        t = k * h_s
        if k % every == 0:
            out = controller.step(FollowerInput(t_s=t, e_m=0.0, psi_tilde_rad=float(x[1]),
                                                u_mps=1.0, r_radps=float(x[0])))
            delta = out.delta_c_rad
            rows.append((t, x[0], x[1], delta))
        x = Ah @ x + Bh * delta + Gh * disturbance(t + 0.5 * h_s)
    arr = np.array(rows)
    return NomotoRun(arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3])


def heading_metrics(run: NomotoRun, r_max_radps: float, tail_s: float = 50.0
                    ) -> dict[str, float]:
    """Table 6.1's indices: steady error (mean over the last ``tail_s``), integral of
    |psi - psi_d| (rectangle rule at T_s, deg s), and the largest yaw-rate excess."""
    ts = float(run.t[1] - run.t[0])
    tail = run.t >= run.t[-1] - tail_s
    err_deg = np.degrees(run.psi_err)
    return {
        "steady_error_deg": float(abs(np.mean(err_deg[tail]))),
        "int_abs_err_deg_s": float(np.sum(np.abs(err_deg)) * ts),
        "yaw_rate_violation_max_radps": float(max(0.0, np.max(np.abs(run.r)) - r_max_radps)),
        "oscillation_deg": float(0.5 * (np.max(err_deg[tail]) - np.min(err_deg[tail]))),
        "rudder_max_deg": float(np.degrees(np.max(np.abs(run.delta)))),
    }
