"""Reference first-order loads: a plain per-component loop, straight from the RAO grid.

No precomputed tables: for every component it interpolates the raw ShipX RAOs trilinearly in
(omega, beta, U) and sums (2.32). It is the independent check of ``WaveField.first_order`` in
the tests and the baseline the benchmark prints beside it. Slow by design; not for simulation.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence

from sim_bridge.waves.components import WaveComponents
from sim_bridge.waves.rao import ForceRaos

__all__ = ["naive_first_order"]


def _cell(grid: Sequence[float], value: float) -> tuple[int, float]:
    value = min(max(value, grid[0]), grid[-1])
    i = min(bisect.bisect_right(grid, value) - 1, len(grid) - 2)
    return i, (value - grid[i]) / (grid[i + 1] - grid[i])


def naive_first_order(components: WaveComponents, raos: ForceRaos, t: float,
                      x: Sequence[float]) -> tuple[float, float, float, float]:
    """(X, Y, K, N) [N, N m] of (2.32) by looping over components (speed clamped to the grid)."""
    omegas = [float(w) for w in raos.omega_radps]
    speeds = [float(u) for u in raos.speed_mps]
    iu, au = _cell(speeds, x[0])
    step, nb = raos.beta_step_rad, raos.n_beta
    loads = [0.0, 0.0, 0.0, 0.0]
    for i in range(components.count):
        omega, k = float(components.omega_radps[i]), float(components.k_radpm[i])
        theta = float(components.theta_rad[i])
        phase = (omega * t - k * (x[3] * math.cos(theta) + x[4] * math.sin(theta))
                 + float(components.eps_rad[i]))
        beta = (theta - x[5]) % (2.0 * math.pi)  # (2.30)
        ib = min(int(beta / step), nb - 1)
        ab = beta / step - ib
        iw, aw = _cell(omegas, omega)
        for dof in range(4):
            h = 0j
            for dw, ww in ((0, 1.0 - aw), (1, aw)):
                for db, wb in ((0, 1.0 - ab), (1, ab)):
                    for du, wu in ((0, 1.0 - au), (1, au)):
                        h += ww * wb * wu * complex(raos.H[dof, iw + dw, ib + db, iu + du])
            amp = float(components.amplitude_m[i]) * abs(h)
            loads[dof] += amp * math.cos(phase + math.atan2(h.imag, h.real))  # (2.32)
    return loads[0], loads[1], loads[2], loads[3]
