"""Equilibria and linear models of the S175: (2.25)-(2.29) and the path-following form (4.1)-(4.3).

Linearisation is by central differences of the nonlinear model (2.19) in dimensional units:
states ``v`` [m/s], ``r``, ``p`` [rad/s], ``phi`` [rad]; inputs ``delta`` [rad] (the actual rudder
angle) and ``n`` [rpm] (the actual shaft speed); surge speed held at its equilibrium value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from sim_bridge.s175.model import ModelDomainError, make_core
from sim_bridge.s175.params import S175Params
from sim_bridge.s175.simulator import S175Simulator, initial_state
from sim_bridge.s175.trim import straight_speed_mps, straight_trim_rpm

__all__ = ["Equilibrium", "LinearModel", "find_equilibrium", "linearize", "trim_shaft_rpm"]

STATES4 = ("v", "r", "p", "phi")
STATES6 = ("e", "psi_tilde", "v", "r", "p", "phi")
INPUTS = ("delta", "n")


@dataclass(frozen=True, slots=True)
class Equilibrium:
    """A steady state of the S175 (straight run or steady turn), SI units, n in rpm."""

    u_mps: float
    v_mps: float
    r_radps: float
    phi_rad: float
    n_rpm: float
    delta_rad: float

    def as_dict(self) -> dict[str, float]:
        return {k: getattr(self, k) for k in self.__slots__}  # type: ignore[attr-defined]


@dataclass(frozen=True, slots=True)
class LinearModel:
    """(2.25)-(2.29) as ``A`` (4x4), ``B`` (4x2) and (4.1)-(4.3) as ``A6`` (6x6), ``B6`` (6x2)."""

    equilibrium: Equilibrium
    A: np.ndarray
    B: np.ndarray
    A6: np.ndarray
    B6: np.ndarray

    def as_dict(self) -> dict[str, object]:
        return {
            "equilibrium": self.equilibrium.as_dict(),
            "states": list(STATES4),
            "states6": list(STATES6),
            "inputs": list(INPUTS),
            "A": self.A.tolist(), "B": self.B.tolist(),
            "A6": self.A6.tolist(), "B6": self.B6.tolist(),
        }


def trim_shaft_rpm(params: S175Params, u_mps: float) -> float:
    """Shaft speed <= n_max that makes ``u`` steady straight ahead (66.8523 rpm at 7 m/s).

    Raises ModelDomainError when even ``n_max`` cannot hold ``u`` (names the most it can).
    """
    return straight_trim_rpm(params, u_mps, xtol=1e-13)


def _turn_residual(core, delta: float, n: float, z: np.ndarray) -> np.ndarray:
    u, v, r, phi = z
    d = core(u, v, r, 0.0, 0.0, 0.0, 0.0, phi, delta, n, delta, n, 0, 0, 0, 0)
    return np.array([d[0], d[1], d[2], d[6]])


def find_equilibrium(params: S175Params, *, delta_rad: float = 0.0, u_mps: float | None = None,
                     n_rpm: float | None = None) -> Equilibrium:
    """Straight run (``delta = 0``) or steady turn at rudder ``delta`` and shaft ``n``.

    Give ``n_rpm``, or ``u_mps`` to trim the shaft for a straight run at that speed (the turn
    then settles at the lower speed that shaft gives: the seed's M2/M3 at 66.85 rpm from 7 m/s).
    """
    if abs(delta_rad) > params.delta_max_rad + 1e-12:
        raise ModelDomainError(f"S175: rudder {math.degrees(delta_rad):.3g} deg exceeds "
                               f"delta_max {math.degrees(params.delta_max_rad):.3g} deg")
    if n_rpm is None:
        if u_mps is None:
            raise ValueError("give u_mps (to trim the shaft) or n_rpm")
        n_rpm = trim_shaft_rpm(params, u_mps)
    if delta_rad == 0.0:
        u_eq = straight_speed_mps(params, n_rpm, xtol=1e-13)
        return Equilibrium(u_eq, 0.0, 0.0, 0.0, n_rpm, 0.0)
    # steady turn: settle by simulation, then polish the fixed point
    sim = S175Simulator(params, initial_state(n_rpm / 9.5503, n_rpm, delta_rad=delta_rad), 0.5)
    for _ in range(6000):
        sim.step(delta_rad, n_rpm)
    x = sim.x
    core = make_core(params)
    scale = np.array([1.0, 1.0, 1e-2, 1e-1])
    sol = least_squares(lambda s: _turn_residual(core, delta_rad, n_rpm, s * scale) * 1e3,
                        np.array([x[0], x[1], x[2], x[7]]) / scale, xtol=1e-15, ftol=1e-15,
                        gtol=1e-15)
    u, v, r, phi = sol.x * scale
    res = np.abs(_turn_residual(core, delta_rad, n_rpm, sol.x * scale)).max()
    if res > 1e-10:
        raise ModelDomainError(f"S175: no steady turn found at delta={delta_rad} rad "
                               f"(residual {res:.3g})")
    return Equilibrium(float(u), float(v), float(r), float(phi), float(n_rpm), float(delta_rad))


def linearize(params: S175Params, eq: Equilibrium, *, sway_in_e: bool = True) -> LinearModel:
    """Jacobians at ``eq``: (2.25)-(2.29) and the 6-state path-following model (4.1)-(4.3).

    ``sway_in_e`` keeps ``v`` in the linearised cross-track rate ``e_dot = u psi_tilde + v``
    (the linearisation of (1.2)); the printed (4.3) drops it (``sway_in_e=False``).
    """
    core = make_core(params)
    z0 = np.array([eq.v_mps, eq.r_radps, 0.0, eq.phi_rad, eq.delta_rad, eq.n_rpm])

    def rates(z: np.ndarray) -> np.ndarray:
        v, r, p, phi, delta, n = z
        d = core(eq.u_mps, v, r, 0.0, 0.0, 0.0, p, phi, delta, n, delta, n, 0, 0, 0, 0)
        return np.array([d[1], d[2], d[6], d[7]])  # v_dot, r_dot, p_dot, phi_dot

    jac = np.zeros((4, 6))
    for j in range(6):
        h = 1e-6 * max(1.0, abs(z0[j]))
        dz = np.zeros(6)
        dz[j] = h
        jac[:, j] = (rates(z0 + dz) - rates(z0 - dz)) / (2.0 * h)
    # rows in the seed's order v, r, p, phi (2.25), (2.26), (2.28), (2.29)
    A, B = jac[:, :4].copy(), jac[:, 4:].copy()
    A[3] = (0.0, 0.0, 1.0, 0.0)
    B[3] = (0.0, 0.0)
    A6 = np.zeros((6, 6))
    A6[0, 1] = eq.u_mps          # e_dot = u psi_tilde (+ v)
    A6[0, 2] = 1.0 if sway_in_e else 0.0
    A6[1, 3] = 1.0               # psi_tilde_dot = r (1.3)
    A6[2:, 2:] = A
    B6 = np.zeros((6, 2))
    B6[2:] = B
    return LinearModel(eq, A, B, A6, B6)
