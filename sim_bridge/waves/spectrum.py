"""JONSWAP spectrum (DNV form) normalised over its band, and directional spreading.

S(omega) = A_gamma 5/16 Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega_p/omega)^4)
           gamma^exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2)),
sigma = 0.07 below omega_p, 0.09 above (DNV-RP-C205 3.5.5). Instead of the approximate
A_gamma = 1 - 0.287 ln(gamma) the spectrum is scaled numerically so that 4 sqrt(m0) = Hs over
the band actually used for the components.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim_bridge.waves.params import SeaStateParams

__all__ = ["JonswapSpectrum", "direction_offsets", "jonswap_shape", "make_spectrum",
           "spreading_density"]

_QUAD_POINTS = 4001  # trapezoid points for band integrals (error < 1e-6 relative)
_MIN_CAPTURED = 0.9  # the band must hold this fraction of the unbounded spectrum's energy


def jonswap_shape(omega: np.ndarray, tp_s: float, gamma: float) -> np.ndarray:
    """Un-normalised JONSWAP shape (Hs = 1, A_gamma = 1) at wave frequencies ``omega``."""
    w = np.asarray(omega, dtype=float)
    wp = 2.0 * math.pi / tp_s
    sigma = np.where(w <= wp, 0.07, 0.09)
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        pm = 5.0 / 16.0 * wp**4 / w**5 * np.exp(-1.25 * (wp / w) ** 4)
        peak = gamma ** np.exp(-0.5 * ((w - wp) / (sigma * wp)) ** 2)
    return np.where(w > 0.0, pm * peak, 0.0)


def _trapezoid(y: np.ndarray, x: np.ndarray) -> float:
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))


@dataclass(frozen=True, slots=True)
class JonswapSpectrum:
    """S(omega) [m^2 s/rad] on ``[omega_lo, omega_hi]``, zero outside; m0 = Hs^2/16 there."""

    hs_m: float
    tp_s: float
    gamma: float
    omega_lo: float
    omega_hi: float
    scale: float  # multiplies jonswap_shape so that the band's m0 is Hs^2/16
    captured_fraction: float  # band energy / energy of the unbounded spectrum (before scaling)

    def __call__(self, omega: np.ndarray) -> np.ndarray:
        w = np.asarray(omega, dtype=float)
        inside = (w >= self.omega_lo) & (w <= self.omega_hi)
        return np.where(inside, self.scale * jonswap_shape(w, self.tp_s, self.gamma), 0.0)

    def moment(self, order: int) -> float:
        """Spectral moment m_n = int w^n S(w) dw over the band."""
        w = np.linspace(self.omega_lo, self.omega_hi, _QUAD_POINTS)
        return _trapezoid(w**order * self(w), w)

    def mean_period_s(self) -> float:
        """T1 = 2 pi m0 / m1."""
        return 2.0 * math.pi * self.moment(0) / self.moment(1)

    def zero_crossing_period_s(self) -> float:
        """Tz = 2 pi sqrt(m0 / m2)."""
        return 2.0 * math.pi * math.sqrt(self.moment(0) / self.moment(2))


def make_spectrum(sea: SeaStateParams, rao_band: tuple[float, float]) -> JonswapSpectrum:
    """The sea state's spectrum on ``[f_lo, f_hi] omega_p`` clipped to the RAO frequencies."""
    wp = sea.omega_p_radps
    lo_rao, hi_rao = rao_band
    if not lo_rao * (1 - 1e-6) <= wp <= hi_rao * (1 + 1e-6):  # grid printed to 7 digits
        raise ValueError(f"waves: tp_s = {sea.tp_s:g} s puts the peak frequency "
                         f"{wp:.4g} rad/s outside the RAO band [{lo_rao:.4g}, {hi_rao:.4g}] "
                         f"rad/s (Tp in [{2 * math.pi / hi_rao:.3g}, "
                         f"{2 * math.pi / lo_rao:.3g}] s)")
    lo = min(max(lo_rao, sea.band_low_factor * wp), wp)
    hi = max(min(hi_rao, sea.band_high_factor * wp), wp)
    w = np.linspace(lo, hi, _QUAD_POINTS)
    band_m0 = _trapezoid(jonswap_shape(w, sea.tp_s, sea.gamma), w)
    w_all = np.geomspace(0.2 * wp, 50.0 * wp, 4 * _QUAD_POINTS)
    full_m0 = _trapezoid(jonswap_shape(w_all, sea.tp_s, sea.gamma), w_all)
    captured = band_m0 / full_m0
    if captured < _MIN_CAPTURED:
        raise ValueError(f"waves: the band [{lo:.4g}, {hi:.4g}] rad/s holds only "
                         f"{100 * captured:.1f}% of the spectrum's energy (tp_s = "
                         f"{sea.tp_s:g} s, band factors {sea.band_low_factor:g}, "
                         f"{sea.band_high_factor:g}; the RAOs cover [{lo_rao:.4g}, "
                         f"{hi_rao:.4g}] rad/s); widen the band or move Tp")
    scale = sea.hs_m**2 / 16.0 / band_m0
    return JonswapSpectrum(sea.hs_m, sea.tp_s, sea.gamma, lo, hi, scale, captured)


def _spreading_support(sea: SeaStateParams) -> float:
    return 0.5 * math.pi if sea.spreading == "cos-n" else math.pi


def spreading_density(sea: SeaStateParams, dtheta: np.ndarray) -> np.ndarray:
    """Directional density D(theta - theta_mean), integrating to 1 (not for long-crested)."""
    d = np.asarray(dtheta, dtype=float)
    if sea.spreading == "cos-n":  # D ~ cos^n(d), |d| <= pi/2
        raw = np.where(np.abs(d) <= 0.5 * math.pi, np.abs(np.cos(d)) ** sea.spreading_n, 0.0)
        norm = math.gamma(sea.spreading_n / 2 + 1) / (
            math.sqrt(math.pi) * math.gamma(sea.spreading_n / 2 + 0.5))
    elif sea.spreading == "cos-2s":  # D ~ cos^2s(d/2), |d| <= pi
        raw = np.where(np.abs(d) <= math.pi, np.abs(np.cos(0.5 * d)) ** (2 * sea.spreading_s),
                       0.0)
        s = sea.spreading_s
        norm = math.exp(math.lgamma(s + 1) - math.lgamma(s + 0.5)) / (2 * math.sqrt(math.pi))
    else:
        raise ValueError(f"waves: spreading = {sea.spreading!r} has no density "
                         "(known: long-crested, cos-n, cos-2s)")
    return norm * raw


def direction_offsets(sea: SeaStateParams, quantiles: np.ndarray) -> np.ndarray:
    """Directions relative to the mean at the given quantiles of D (inverse CDF) [rad]."""
    q = np.asarray(quantiles, dtype=float)
    if sea.spreading == "long-crested":
        return np.zeros_like(q)
    half = _spreading_support(sea)
    grid = np.linspace(-half, half, _QUAD_POINTS)
    dens = spreading_density(sea, grid)
    cdf = np.concatenate(([0.0], np.cumsum(0.5 * (dens[1:] + dens[:-1]) * np.diff(grid))))
    cdf /= cdf[-1]
    keep = np.concatenate(([True], np.diff(cdf) > 0.0))  # strictly increasing for interp
    return np.interp(q, cdf[keep], grid[keep])
