"""The free roll response in waves with the rudder held at zero (Figure 5.4).

The S175 starts straight at ``speed_mps`` with heading psi0 = 0 in waves travelling towards
theta_wave = beta (so the relative wave heading starts at beta, (2.30)). The rudder command is
0 and the shaft is held at the rpm that makes ``speed_mps`` an equilibrium, including the mean
drift surge force when the drift is on (the seed: speed "maintained at 10 m/s"; 10 m/s needs
95.50 rpm in calm water). Loads ramp in over ``WaveLoadParams.ramp_s``.

By default only the first-order loads act (``include_drift=False``): this is the wave-induced
roll used for constraint tightening. With the mean drift on, nothing counters the drift yaw
moment and the unsteered ship turns out of the beam sea (about 90 deg in 1000 s in sea state
5); the result reports the heading excursion either way.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from sim_bridge.s175.params import S175Params
from sim_bridge.s175.simulator import S175Simulator, initial_state
from sim_bridge.s175.trim import straight_trim_rpm
from sim_bridge.waves.field import WaveField
from sim_bridge.waves.params import WaveParams

__all__ = ["FreeRollResult", "free_roll", "shaft_rpm_for_speed"]


@dataclass(frozen=True, slots=True)
class FreeRollResult:
    """Time histories (SI) and the roll statistics of one free-roll run."""

    t_s: np.ndarray
    phi_rad: np.ndarray
    psi_rad: np.ndarray
    u_mps: np.ndarray
    n_rpm: float
    roll_max_rad: float  # max |phi|
    roll_std_rad: float
    roll_mean_rad: float
    heading_change_rad: float  # max |psi - psi0|
    beta0_rad: float


def shaft_rpm_for_speed(s175: S175Params, u_mps: float, surge_load_n: float = 0.0) -> float:
    """Shaft speed [rpm] <= n_max at which straight running at u is an equilibrium with load X.

    Raises ModelDomainError (a ValueError) when no shaft speed up to n_max holds u.
    """
    return straight_trim_rpm(s175, u_mps, surge_load_n)


def free_roll(wave: WaveParams | None = None, *, speed_mps: float = 10.0,
              beta_rad: float = math.pi / 2, duration_s: float = 1000.0, dt_s: float = 0.1,
              include_drift: bool = False, s175: S175Params | None = None) -> FreeRollResult:
    """Figure 5.4: roll history with rudder 0 in ``wave`` (default: sea state 5, long-crested).

    ``wave.sea.heading_rad`` is replaced by ``beta_rad`` (ship heading 0); everything else
    (Hs, Tp, spreading, components, seed, load and drift options) is taken from ``wave``;
    ``include_drift`` switches the mean drift on or off.
    """
    if not (duration_s > 0.0 and 0.0 < dt_s <= duration_s):
        raise ValueError(f"waves: need 0 < dt <= duration, got dt={dt_s}, duration={duration_s}")
    wave = wave or WaveParams()
    s175 = s175 or S175Params()
    sea = dataclasses.replace(wave.sea, heading_rad=beta_rad)
    drift = dataclasses.replace(wave.drift, enabled=include_drift)
    field = WaveField(dataclasses.replace(wave, sea=sea, drift=drift))
    drift_x = field.drift_model.loads(speed_mps, beta_rad)[0]
    n_rpm = shaft_rpm_for_speed(s175, speed_mps, drift_x)
    sim = S175Simulator(s175, initial_state(speed_mps, n_rpm), dt_s, loads=field)
    traj = sim.run(duration_s, lambda t, x: (0.0, n_rpm))
    phi, psi = traj.x[:, 7], traj.x[:, 5]
    return FreeRollResult(
        t_s=traj.t, phi_rad=phi, psi_rad=psi, u_mps=traj.x[:, 0], n_rpm=n_rpm,
        roll_max_rad=float(np.max(np.abs(phi))), roll_std_rad=float(np.std(phi)),
        roll_mean_rad=float(np.mean(phi)), heading_change_rad=float(np.max(np.abs(psi))),
        beta0_rad=beta_rad)
