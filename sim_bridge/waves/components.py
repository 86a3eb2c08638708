"""Single-summation wave components: one frequency and one direction per component (2.31).

The band ``[omega_lo, omega_hi]`` is cut into N equal bins; component i takes a uniformly
random frequency inside bin i (no repetition period), the amplitude A_i = sqrt(2 S(omega_i)
d_omega), a direction drawn by stratified inverse-CDF sampling of the spreading function (the
N strata are shuffled over the frequencies) and a uniform random phase eps_i. Phases are
earth-fixed: eta(x, y, t) = sum A_i cos(omega_i t - k_i (x cos theta_i + y sin theta_i) + eps_i)
with deep-water dispersion k_i = omega_i^2 / g, so a moving ship meets the encounter frequency
omega_i - k_i U cos(beta_i) by itself.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim_bridge.waves.params import SeaStateParams
from sim_bridge.waves.spectrum import JonswapSpectrum, direction_offsets, make_spectrum

__all__ = ["G_MPS2", "WaveComponents", "make_components"]

G_MPS2 = 9.81  # the S175 model's g (Table 2.1 constants)


@dataclass(frozen=True, slots=True)
class WaveComponents:
    """Arrays of length N: frequency, wave number, direction, amplitude, phase."""

    omega_radps: np.ndarray
    k_radpm: np.ndarray
    theta_rad: np.ndarray  # earth-frame propagation direction (towards)
    amplitude_m: np.ndarray
    eps_rad: np.ndarray
    spectrum: JonswapSpectrum
    d_omega_radps: float

    @property
    def count(self) -> int:
        return int(self.omega_radps.size)

    def elevation(self, t_s: float, x_m: float, y_m: float) -> float:
        """Wave elevation (2.31) at the earth-fixed point (x, y) [m]."""
        return float(np.sum(self.amplitude_m * np.cos(self.phase(t_s, x_m, y_m))))

    def phase(self, t_s: float, x_m: float, y_m: float) -> np.ndarray:
        """omega_i t - k_i . x + eps_i at the earth-fixed point (x, y) [rad]."""
        kx = self.k_radpm * np.cos(self.theta_rad)
        ky = self.k_radpm * np.sin(self.theta_rad)
        return self.omega_radps * t_s - kx * x_m - ky * y_m + self.eps_rad


def make_components(sea: SeaStateParams, rao_band: tuple[float, float]) -> WaveComponents:
    """Draw the N components of ``sea`` (seeded: same parameters, same waves)."""
    spectrum = make_spectrum(sea, rao_band)
    n = sea.components
    rng = np.random.default_rng(sea.seed)
    in_bin = rng.random(n)
    strata = rng.permutation(n)
    in_stratum = rng.random(n)
    eps = rng.uniform(0.0, 2.0 * math.pi, n)
    d_omega = (spectrum.omega_hi - spectrum.omega_lo) / n
    omega = spectrum.omega_lo + (np.arange(n) + in_bin) * d_omega
    amplitude = np.sqrt(2.0 * spectrum(omega) * d_omega)
    theta = sea.heading_rad + direction_offsets(sea, (strata + in_stratum) / n)
    theta = np.mod(theta, 2.0 * math.pi)
    theta[theta >= 2.0 * math.pi] = 0.0  # np.mod can round up to 2 pi
    k = omega**2 / G_MPS2  # deep water
    return WaveComponents(omega, k, theta, amplitude, eps, spectrum, d_omega)
