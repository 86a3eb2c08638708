"""The wave field: the ``loads(t, x) -> (X, Y, K, N)`` callable of the S175 simulator.

Wiring (2.40)-(2.43): tau_ext = f_first_order (2.32) + f_drift (2.33)-(2.39), dimensional, in
the model's body frame; the model non-dimensionalises it (forces / 1/2 rho L^2 U^2, moments /
1/2 rho L^3 U^2). There is no second-order roll moment (2.42).

Per evaluation the first-order loads are (2.32)
    f_j = Re sum_i A_i H_j(omega_i, beta_i, u) exp(i (omega_i t - k_i . x + eps_i)),
beta_i = theta_i - psi, with H interpolated bilinearly in (beta, u) from per-component tables
built at construction (frequency interpolation done once): a gather and one dot product.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from sim_bridge.waves.components import WaveComponents, make_components
from sim_bridge.waves.drift import DriftLoads, DriftModel
from sim_bridge.waves.params import (
    DriftParams,
    SeaStateParams,
    Spreading,
    WaveLoadParams,
    WaveParams,
)
from sim_bridge.waves.rao import ForceRaos, component_table, load_force_raos, speed_cell

__all__ = ["WaveField", "sea_state_5"]

_TWO_PI = 2.0 * math.pi


class WaveField:
    """Irregular seas acting on the S175; call it as ``field(t, x)`` (x: the 10 model states)."""

    def __init__(self, params: WaveParams) -> None:
        lp = params.loads
        self.params = params
        self.raos: ForceRaos = load_force_raos(lp.roll_arm_m, lp.yaw_arm_m)
        self.components: WaveComponents = make_components(params.sea, self.raos.band)
        self.drift_model = DriftModel(params.sea, params.drift)
        c = self.components
        n, nb = c.count, self.raos.n_beta
        self._n, self._nb = n, nb
        self._tables: dict[int, np.ndarray] = {}  # per speed interval, built when first met
        # phase_i = [omega_i, -k_i cos(theta_i), -k_i sin(theta_i), eps_i] . [t, x, y, 1]
        self._k4 = np.column_stack((c.omega_radps, -c.k_radpm * np.cos(c.theta_rad),
                                    -c.k_radpm * np.sin(c.theta_rad), c.eps_rad))
        self._inv_step = 1.0 / self.raos.beta_step_rad
        self._beta_base = c.theta_rad * self._inv_step + nb  # + one turn: no modulo needed
        self._row_base = np.arange(n) * (2 * nb)
        self._cs = np.empty((n, 2))  # [cos, sin] of the phases
        self._w = np.empty((n, 2, 2))  # [cos, sin] x [beta_ib, beta_ib+1] weights
        self._grid = [float(v) for v in self.raos.speed_mps]
        self._cell = (0, self._grid[0], self._grid[1])  # last speed interval met
        self._theta_mean = params.sea.heading_rad
        self._policy = lp.speed_outside_grid
        self._first_order_on = lp.first_order
        self._ramp_s = lp.ramp_s

    @classmethod
    def from_params(cls, params: WaveParams) -> WaveField:
        return cls(params)

    def _ramp(self, t: float) -> float:
        if self._ramp_s <= 0.0 or t >= self._ramp_s:
            return 1.0
        return 0.0 if t <= 0.0 else 0.5 - 0.5 * math.cos(math.pi * t / self._ramp_s)

    def _table(self, iu: int) -> np.ndarray:
        table = self._tables.get(iu)
        if table is None:
            c = self.components
            table = component_table(self.raos, c.omega_radps, c.amplitude_m, iu)
            self._tables[iu] = table
        return table

    def _speed(self, u: float) -> tuple[int, float]:
        iu, lo, hi = self._cell
        if lo <= u <= hi:
            return iu, (u - lo) / (hi - lo)
        iu, a = speed_cell(self.raos, u, self._policy)
        self._cell = (iu, self._grid[iu], self._grid[iu + 1])
        return iu, a

    def first_order(self, t: float, x: Sequence[float]) -> tuple[float, float, float, float]:
        """First-order loads (2.32) at time t for the state x: (X, Y, K, N) [N, N m]."""
        if not self._first_order_on:
            return 0.0, 0.0, 0.0, 0.0
        if not math.isfinite(x[0] + x[3] + x[4] + x[5]):
            raise ValueError(f"waves: non-finite ship state u, x, y, psi = "
                             f"{x[0]}, {x[3]}, {x[4]}, {x[5]}")
        iu, a = self._speed(x[0])
        phase = self._k4 @ (t, x[3], x[4], 1.0)
        cs, w = self._cs, self._w
        np.cos(phase, out=cs[:, 0])
        np.sin(phase, out=cs[:, 1])
        # beta_i = theta_i - psi in grid steps, shifted into [0, 2 nb): cell i0 and weight f
        b = self._beta_base - (x[5] % _TWO_PI) * self._inv_step
        i0 = b.astype(np.intp)
        f = b - i0
        np.multiply(cs, f[:, None], out=w[:, :, 1])
        np.subtract(cs, w[:, :, 1], out=w[:, :, 0])
        g = self._table(iu)[self._row_base + i0]  # (N, 32)
        out = w.reshape(-1) @ g.reshape(4 * self._n, 8)  # [U_iu, U_iu+1] x dof
        s0 = self._ramp(t)
        s1 = s0 * a
        s0 -= s1
        return (s0 * float(out[0]) + s1 * float(out[4]), s0 * float(out[1]) + s1 * float(out[5]),
                s0 * float(out[2]) + s1 * float(out[6]), s0 * float(out[3]) + s1 * float(out[7]))

    def component_loads(self, x: Sequence[float]) -> np.ndarray:
        """A_i H_j(omega_i, beta_i, u) for the state x: (N, 4) complex [N, N m] per component."""
        iu, a = self._speed(x[0])
        b = self._beta_base - (x[5] % _TWO_PI) * self._inv_step
        i0 = b.astype(np.intp)
        f = (b - i0)[:, None]
        g = self._table(iu)[self._row_base + i0].reshape(self._n, 2, 2, 2, 4)
        h = g[:, 0] - 1j * g[:, 1]  # (N, beta, U, dof)
        h = (1.0 - f[:, :, None]) * h[:, 0] + f[:, :, None] * h[:, 1]  # (N, U, dof)
        return (1.0 - a) * h[:, 0] + a * h[:, 1]

    def encounter_frequencies(self, x: Sequence[float]) -> np.ndarray:
        """omega_e,i = omega_i - k_i u cos(beta_i) for surge speed u = x[0] [rad/s]."""
        c = self.components
        return c.omega_radps - c.k_radpm * x[0] * np.cos(c.theta_rad - x[5])

    def drift(self, x: Sequence[float], t: float | None = None) -> DriftLoads:
        """Mean drift loads for the state x (speed x[0], heading x[5]) [N, N, N m]."""
        s = 1.0 if t is None else self._ramp(t)
        f1, f2, f6 = self.drift_model.loads(x[0], self._theta_mean - x[5])
        return DriftLoads(s * f1, s * f2, s * f6)

    def __call__(self, t: float, x: Sequence[float]) -> tuple[float, float, float, float]:
        X, Y, K, N = self.first_order(t, x)
        f1, f2, f6 = self.drift_model.loads(x[0], self._theta_mean - x[5])
        s = self._ramp(t)
        return X + s * f1, Y + s * f2, K, N + s * f6

    def elevation(self, t: float, x_m: float, y_m: float) -> float:
        """Wave elevation (2.31) at the earth-fixed point (x, y) [m]."""
        return self.components.elevation(t, x_m, y_m)


def sea_state_5(theta_wave_rad: float = math.pi / 2, seed: int = 1, components: int = 200,
                spreading: Spreading = "long-crested", *, spreading_n: float = 2.0,
                spreading_s: float = 10.0, loads: WaveLoadParams | None = None,
                drift: DriftParams | None = None) -> WaveField:
    """The seed's sea state 5 (Hs 3.25 m, Tp 9.53 s, gamma 3.3), waves towards theta_wave."""
    sea = SeaStateParams(hs_m=3.25, tp_s=9.53, gamma=3.3, heading_rad=theta_wave_rad,
                         spreading=spreading, spreading_n=spreading_n,
                         spreading_s=spreading_s, components=components, seed=seed)
    return WaveField(WaveParams(sea, loads or WaveLoadParams(), drift or DriftParams()))
