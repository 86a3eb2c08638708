"""ShipX force RAOs of the S175, moved to the manoeuvring model, and per-component tables.

Data: ``data/s175_shipx_rao.npz`` (MSS toolbox, MIT; see ``data/SOURCE.md``): complex
``force_rao[dof, omega, beta, U]`` in N/m, N m/m per unit wave amplitude, Fossen body axes,
moments about the ShipX CG, beta = theta_wave - psi on 0:10:350 deg, wave frequency omega
(not encounter), U on 0..10.289 m/s.

Approximation (documented in docs/waves.md): the RAOs belong to the ITTC seakeeping loading
(T 9.5 m, GM 0.996 m), not to the Son & Nomoto manoeuvring loading (T 8.5 m, GM 0.3 m). They
are used as they are, with the moments moved to the manoeuvring model's reference point:
K = K_ShipX - roll_arm Y (the model CG is ~1.54 m higher), N = N_ShipX + yaw_arm Y.
Interpolation is linear in the real and imaginary parts, in omega, beta (periodic) and U.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

__all__ = ["DOFS", "RAO_PATH", "ForceRaos", "component_table", "interp_omega", "load_force_raos",
           "speed_cell"]

RAO_PATH = Path(__file__).resolve().parent / "data" / "s175_shipx_rao.npz"
DOFS = ("surge", "sway", "roll", "yaw")  # f1, f2, f4, f6 of (2.32)
_DOF_INDEX = (0, 1, 3, 5)  # in the npz's 6-DoF axis


@dataclass(frozen=True, slots=True)
class ForceRaos:
    """H[dof, omega, beta, U] (dof = surge, sway, roll, yaw) with beta wrapped: 37 headings."""

    omega_radps: np.ndarray  # (36,)
    beta_step_rad: float  # 10 deg
    speed_mps: np.ndarray  # (5,)
    H: np.ndarray  # (4, 36, 37, 5) complex; heading 36 == heading 0

    @property
    def band(self) -> tuple[float, float]:
        return float(self.omega_radps[0]), float(self.omega_radps[-1])

    @property
    def n_beta(self) -> int:
        return self.H.shape[2] - 1


@lru_cache(maxsize=1)
def _read_npz(path: str) -> dict[str, np.ndarray]:
    with np.load(path) as data:
        return {k: data[k] for k in ("w_rad_s", "heading_deg", "speed_m_s", "force_rao")}


@lru_cache(maxsize=8)
def load_force_raos(roll_arm_m: float, yaw_arm_m: float,
                    path: str = str(RAO_PATH)) -> ForceRaos:
    """The S175 force RAOs with K and N moved to the manoeuvring model's reference point."""
    raw = _read_npz(path)
    heading = raw["heading_deg"]
    step = float(heading[1] - heading[0])
    if not np.allclose(np.diff(heading), step) or abs(heading[-1] + step - 360.0) > 1e-9:
        raise ValueError(f"{path}: headings must be uniform over [0, 360) deg")
    H = raw["force_rao"][list(_DOF_INDEX)].astype(complex)  # copy
    H[2] = H[2] - roll_arm_m * H[1]  # K about the model CG
    H[3] = H[3] + yaw_arm_m * H[1]  # N about the model origin
    H = np.concatenate([H, H[:, :, :1, :]], axis=2)  # periodic in beta
    return ForceRaos(raw["w_rad_s"].copy(), math.radians(step), raw["speed_m_s"].copy(), H)


def speed_cell(raos: ForceRaos, u_mps: float, policy: str = "clamp") -> tuple[int, float]:
    """Speed interval index and weight: U = (1 - a) U[i] + a U[i+1]; clamp or raise outside."""
    grid = raos.speed_mps
    if not (grid[0] <= u_mps <= grid[-1]):
        if policy == "error" or not math.isfinite(u_mps):
            raise ValueError(f"waves: surge speed u = {u_mps!r} m/s outside the RAO grid "
                             f"[{grid[0]:g}, {grid[-1]:.5g}] m/s")
        u_mps = min(max(u_mps, float(grid[0])), float(grid[-1]))
    i = min(int(np.searchsorted(grid, u_mps, side="right")) - 1, grid.size - 2)
    return i, (u_mps - float(grid[i])) / float(grid[i + 1] - grid[i])


def interp_omega(raos: ForceRaos, omega: np.ndarray) -> np.ndarray:
    """H at the components' frequencies: (N, 37, 5, 4) complex, linear in omega."""
    w = raos.omega_radps
    j = np.clip(np.searchsorted(w, omega, side="right") - 1, 0, w.size - 2)
    a = ((omega - w[j]) / (w[j + 1] - w[j]))[:, None, None, None]
    h = np.moveaxis(raos.H, 0, -1)  # (36 omega, 37 beta, 5 U, 4 dof)
    return (1.0 - a) * h[j] + a * h[j + 1]


def component_table(raos: ForceRaos, omega: np.ndarray, amplitude: np.ndarray,
                    iu: int) -> np.ndarray:
    """Real table for speed interval ``iu``: row ``i * 72 + ib`` holds what bilinear
    interpolation of A_i H_i needs between beta cells ib, ib + 1 (two turns, so that a row
    index ``theta_i / d_beta - psi / d_beta + 36`` needs no modulo).

    Columns (32) are [Re H, -Im H] x [beta_ib, beta_ib+1] x [U_iu, U_iu+1] x dof, so that
    Re(exp(i phase) H) = cos(phase) Re H - sin(phase) Im H is one dot product.
    """
    h = interp_omega(raos, omega)[:, :, iu:iu + 2, :] * amplitude[:, None, None, None]
    nb = raos.n_beta
    ib = np.arange(2 * nb) % nb  # (72,) beta cell, periodic
    pair = np.stack((h[:, ib], h[:, ib + 1]), axis=2)  # (N, 72, beta corner, U corner, dof)
    table = np.stack((pair.real, -pair.imag), axis=2)  # (N, 72, trig, beta, U, dof)
    return np.ascontiguousarray(table.reshape(omega.size * 2 * nb, 32))
