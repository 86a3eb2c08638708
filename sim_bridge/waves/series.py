"""Wave loads along a prescribed straight run, and their statistics (Figure 2.4).

The ship runs at constant surge speed u on heading psi from the origin (x = u t cos psi,
y = u t sin psi, no sway, no roll); the loads are what ``WaveField`` gives the simulator
there. Statistics per load: mean, standard deviation, max |f|, and the mean encounter
frequency from the zero up-crossing rate of f - mean, omega_e = 2 pi n_up / duration.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim_bridge.waves.field import WaveField
from sim_bridge.waves.rao import DOFS

__all__ = ["LoadSeries", "LoadStats", "expected_statistics", "load_series", "load_statistics"]


@dataclass(frozen=True, slots=True)
class LoadSeries:
    """t (K,) [s], loads (K, 4) = (X, Y, K, N) [N, N m], elevation at the ship (K,) [m]."""

    t_s: np.ndarray
    loads: np.ndarray
    elevation_m: np.ndarray
    speed_mps: float
    psi_rad: float


@dataclass(frozen=True, slots=True)
class LoadStats:
    """Statistics of one load over a series (SI: N or N m, rad/s)."""

    mean: float
    std: float
    max: float  # max |f|
    encounter_freq_radps: float

    def as_dict(self) -> dict[str, float]:
        return {"std": self.std, "max": self.max, "mean": self.mean,
                "encounter_freq_radps": self.encounter_freq_radps}


def load_series(field: WaveField, speed_mps: float, psi_rad: float = 0.0,
                duration_s: float = 600.0, dt_s: float = 0.1,
                first_order_only: bool = False) -> LoadSeries:
    """Sample the field's loads every ``dt_s`` on a straight run (see module doc)."""
    if not (duration_s > 0.0 and 0.0 < dt_s <= duration_s):
        raise ValueError(f"waves: need 0 < dt <= duration, got dt={dt_s}, duration={duration_s}")
    if not (speed_mps > 0.0 and math.isfinite(psi_rad)):
        raise ValueError(f"waves: need speed > 0 and a finite heading, got speed={speed_mps}, "
                         f"psi={psi_rad}")
    t = np.arange(round(duration_s / dt_s) + 1) * dt_s
    cx, cy = math.cos(psi_rad), math.sin(psi_rad)
    loads = np.empty((t.size, 4))
    eta = np.empty(t.size)
    evaluate = field.first_order if first_order_only else field
    for k, tk in enumerate(t):
        xe, ye = speed_mps * tk * cx, speed_mps * tk * cy
        state = (speed_mps, 0.0, 0.0, xe, ye, psi_rad, 0.0, 0.0, 0.0, 0.0)
        loads[k] = evaluate(float(tk), state)
        eta[k] = field.elevation(float(tk), xe, ye)
    return LoadSeries(t, loads, eta, speed_mps, psi_rad)


def _upcrossing_freq(t: np.ndarray, f: np.ndarray) -> float:
    g = f - np.mean(f)
    ups = np.count_nonzero((g[:-1] < 0.0) & (g[1:] >= 0.0))
    return 2.0 * math.pi * ups / float(t[-1] - t[0])


def load_statistics(series: LoadSeries, skip_s: float = 0.0) -> dict[str, LoadStats]:
    """Per load ("surge", "sway", "roll", "yaw"), the statistics after ``skip_s`` seconds."""
    keep = series.t_s >= skip_s
    if np.count_nonzero(keep) < 3:
        raise ValueError(f"waves: skip_s = {skip_s} leaves fewer than 3 samples")
    t = series.t_s[keep]
    out = {}
    for j, name in enumerate(DOFS):
        f = series.loads[keep, j]
        out[name] = LoadStats(float(np.mean(f)), float(np.std(f)), float(np.max(np.abs(f))),
                              _upcrossing_freq(t, f))
    return out


def expected_statistics(field: WaveField, speed_mps: float,
                        psi_rad: float = 0.0) -> dict[str, LoadStats]:
    """Ensemble statistics of the first-order loads of ``field`` at (u, psi), from the
    components (no time series): std_j = sqrt(sum_i |A_i H_ij|^2 / 2), encounter frequency
    the energy-weighted mean of |omega_e,i|, max the Rayleigh expected maximum of 600 s,
    sigma sqrt(2 ln(600 s omega_e / 2 pi)) (needs more than one encounter), mean 0."""
    state = (speed_mps, 0.0, 0.0, 0.0, 0.0, psi_rad, 0.0, 0.0, 0.0, 0.0)
    energy = np.abs(field.component_loads(state)) ** 2 / 2.0  # (N, 4)
    omega_e = np.abs(field.encounter_frequencies(state))
    out = {}
    for j, name in enumerate(DOFS):
        var = float(np.sum(energy[:, j]))
        we = float(np.sum(omega_e * energy[:, j]) / var) if var > 0.0 else 0.0
        cycles = max(600.0 * we / (2.0 * math.pi), math.e)
        std = math.sqrt(var)
        out[name] = LoadStats(0.0, std, std * math.sqrt(2.0 * math.log(cycles)), we)
    return out
