"""Thin stepper around the model-boat plant, trim, and the 2-DoF design model (2.23)-(2.24)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from scipy.optimize import brentq

from sim_bridge.model_boat.model import N_STATES, ModelBoatDomainError, make_core
from sim_bridge.model_boat.params import ModelBoatParams
from sim_bridge.rk4 import Rk4Plant

__all__ = ["DesignModel", "ExternalLoads3", "ModelBoatSimulator", "design_model",
           "initial_state", "trim_propeller_rpm"]

ExternalLoads3 = Callable[[float, Sequence[float]], Sequence[float]]  # (t, x) -> (X, Y, N)


def initial_state(u_mps: float, *, x_m: float = 0.0, y_m: float = 0.0, psi_rad: float = 0.0,
                  v_mps: float = 0.0, r_radps: float = 0.0) -> list[float]:
    """``[u v r x y psi]`` for a run starting at speed ``u``."""
    return [u_mps, v_mps, r_radps, x_m, y_m, psi_rad]


class ModelBoatSimulator(Rk4Plant):
    """Fixed-step RK4 of the hull plant; inputs are held over a step (zero-order hold).

    ``t`` and ``x`` (a list of 6 floats) are its only state. ``loads(t, x) -> (X, Y, N)`` adds
    external forces (a current, a push); it is evaluated at t, t + h/2 and t + h.
    """

    def __init__(self, params: ModelBoatParams, x0: Sequence[float], dt: float = 0.01, *,
                 loads: ExternalLoads3 | None = None, t0: float = 0.0) -> None:
        super().__init__(make_core(params), x0, dt, loads, t0, name="model boat",
                         n_states=N_STATES, n_loads=3, domain_error=ModelBoatDomainError)
        self.params = params

    def step(self, delta_port: float, delta_stbd: float, n_port: float, n_stbd: float
             ) -> list[float]:
        """Advance by ``dt`` with actual rudder angles [rad] and propeller speeds [rpm]."""
        return self._rk4((delta_port, delta_stbd, n_port, n_stbd))


def trim_propeller_rpm(params: ModelBoatParams, u_mps: float) -> float:
    """Equal propeller speed [rpm] that holds ``u`` straight ahead (u_dot = 0, rudders 0)."""
    if not 0.05 <= u_mps <= 3.0:
        raise ValueError(f"model boat trim: speed u = {u_mps!r} m/s outside [0.05, 3] m/s")
    core = make_core(params)

    def surge_accel(n: float) -> float:
        return core(u_mps, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, n, n)[0]

    hi = params.propeller.n_max_rpm
    if surge_accel(hi) < 0.0:
        raise ValueError(f"model boat trim: u = {u_mps} m/s needs more than n_max = {hi} rpm")
    return float(brentq(surge_accel, 0.0, hi, xtol=1e-9))


@dataclass(frozen=True, slots=True)
class DesignModel:
    """(2.23)-(2.24) at speed u: v_dot = a11 v + a12 r + b1 delta, r_dot = a21 v + a22 r + b2 delta.

    ``delta`` is the common angle of both rudders [rad]; both propellers at ``n_rpm``.
    """

    u_mps: float
    n_rpm: float
    a11: float
    a12: float
    a21: float
    a22: float
    b1: float
    b2: float

    def as_dict(self) -> dict[str, float]:
        return {k: getattr(self, k) for k in self.__slots__}  # type: ignore[attr-defined]


def design_model(params: ModelBoatParams, u_mps: float, *, step: float = 1e-5) -> DesignModel:
    """Linearise the plant by central differences at the straight run with trim propellers."""
    n = trim_propeller_rpm(params, u_mps)
    core = make_core(params)

    def sway_yaw(v: float, r: float, d: float) -> tuple[float, float]:
        out = core(u_mps, v, r, 0.0, 0.0, 0.0, d, d, n, n)
        return out[1], out[2]

    cols = []
    for dv, dr, dd in ((step, 0, 0), (0, step, 0), (0, 0, step)):
        plus, minus = sway_yaw(dv, dr, dd), sway_yaw(-dv, -dr, -dd)
        cols.append([(a - b) / (2.0 * step) for a, b in zip(plus, minus, strict=True)])
    (a11, a21), (a12, a22), (b1, b2) = cols
    return DesignModel(u_mps, n, a11, a12, a21, a22, b1, b2)
