"""Second-order mean drift loads (2.33)-(2.39), dimensional, S175 body frame.

- Surge (2.33): the 15-term polynomial in u [m/s] and beta [rad] with the Table 2.2
  coefficients (S175, sea state 5). It is a mean added resistance in kN (positive, largest
  near beam seas); the surge force is X = surge_scale_n * f1 = -1000 N * f1, scaled by
  (Hs / 3.25 m)^2 for other wave heights. u is clamped to the fit's range [0, 10.289] m/s
  (the RAO speed grid).
- Heading convention of (2.33): the polynomial is evaluated at beta_p = pi - |wrap(beta)|,
  i.e. beta_p = 0 is HEAD sea, while this project's beta (2.30, ShipX) has 0 = following.
  The seed does not say which convention its ref. [18] fitted; the evidence for head = 0:
  (a) at beta_p = 0 the resistance rises with speed (85, 151, 185, 187 kN at 0, 2.57, 5.14,
  7.72 m/s) as head-sea added resistance does, at beta_p = pi it falls (155 -> 89 kN);
  (b) the repo's ShipX drift coefficients (data/s175_shipx_rao.npz, 2 int S D dw, sea
  state 5) give head-sea added resistance 75, 89, 125, 142, 131 kN over the speed grid;
  (c) over the head sector (beta 120-180 deg) the polynomial correlates with ShipX at 0.68
  with beta_p = pi - |beta|, 0.43 with beta_p = |beta|. The magnitudes agree only roughly
  (+13 % at 0 m/s, +71 % at 2.57, +49 % at 5.14, +32 % at 7.72, +19 % at 10.29 m/s) and ShipX
  gives only 12-38 kN in beam seas where (2.33) gives 206-294 kN (ShipX's loading condition
  differs, see docs/waves.md). Port/starboard symmetric; beam seas are the same either way.
- Sway and yaw (2.34)-(2.39): f2 = C_f2 1/2 rho g L zeta^2 sin(beta) C_Y(lambda/L),
  f6 = C_f6 1/2 rho g L^2 zeta^2 sin(beta) C_N(lambda/L), as printed, with the seed's
  C_f2 = 0.2535, C_f6 = 0.5211 (sea state 5, 10 m/s) at every speed. zeta (mean amplitude)
  and lambda (mean wave length) are configurable choices, see ``DriftParams``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from sim_bridge.waves.params import DriftParams, SeaStateParams
from sim_bridge.waves.spectrum import make_spectrum

__all__ = ["TABLE_2_2", "DriftLoads", "DriftModel", "mean_drift_loads", "surge_polynomial"]

RHO, G, L = 1025.0, 9.81, 175.0  # Table 2.1
U_FIT_MAX = 10.28889  # highest speed of the data behind (2.33) (RAO grid, 20 kn)
_FULL_BAND = (0.01, 40.0)  # rad/s, for mean periods of the drift's wave length

# Table 2.2: C_ij multiplies u^i beta^j in (2.33)
TABLE_2_2 = {
    (0, 0): 84.988, (1, 0): 32.040, (0, 1): -487.122, (2, 0): -2.436, (1, 1): 40.734,
    (0, 2): 1076.446, (2, 1): -0.348, (1, 2): -135.610, (0, 3): -577.089, (2, 2): 5.582,
    (1, 3): 77.390, (0, 4): 91.061, (2, 3): -3.558, (1, 4): -12.646, (2, 4): 0.606,
}


@dataclass(frozen=True, slots=True)
class DriftLoads:
    """Mean drift in the body frame: surge force f1 [N], sway force f2 [N], yaw moment f6 [N m]."""

    f1_n: float
    f2_n: float
    f6_nm: float


def surge_polynomial(u_mps: float, beta_rad: float) -> float:
    """(2.33) as printed (Table 2.2 units, kN), at the fit's heading beta_p in [0, pi], 0 = head."""
    return sum(c * u_mps**i * beta_rad**j for (i, j), c in TABLE_2_2.items())


def _mean_amplitude(sea: SeaStateParams, drift: DriftParams) -> float:
    sigma = sea.hs_m / 4.0  # sqrt(m0)
    return {"rayleigh-mean": math.sqrt(math.pi / 2.0) * sigma,
            "rms": math.sqrt(2.0) * sigma,
            "significant": 2.0 * sigma}[drift.mean_amplitude]


def _mean_wavelength(sea: SeaStateParams, drift: DriftParams) -> float:
    if drift.mean_wavelength == "peak":
        period = sea.tp_s
    else:
        wide = dataclasses.replace(sea, band_low_factor=0.1, band_high_factor=40.0)
        full = make_spectrum(wide, _FULL_BAND)
        period = full.mean_period_s() if drift.mean_wavelength == "mean-period" \
            else full.zero_crossing_period_s()
    return G * period**2 / (2.0 * math.pi)


class DriftModel:
    """(2.33)-(2.39) for one sea state: ``loads(u, beta) -> (f1, f2, f6)`` in N, N m."""

    def __init__(self, sea: SeaStateParams, drift: DriftParams) -> None:
        self.zeta_m = _mean_amplitude(sea, drift)
        self.wavelength_m = _mean_wavelength(sea, drift)
        q = min(self.wavelength_m / L, drift.wavelength_ratio_max)  # cubic fits: stay in range
        self.c_y = 0.46 + 6.83 * q - 11.65 * q**2 + 8.44 * q**3  # (2.36)
        self.c_n = 0.11 + 0.68 * q - 0.79 * q**2 + 0.21 * q**3  # (2.37)
        base = 0.5 * RHO * G * L * self.zeta_m**2
        self._f2_gain = drift.c_f2 * base * self.c_y  # (2.34), (2.38) without sin(beta)
        self._f6_gain = drift.c_f6 * base * L * self.c_n  # (2.35), (2.39)
        self._surge_gain = drift.surge_scale_n * (sea.hs_m / drift.surge_hs_ref_m) ** 2
        self.enabled = drift.enabled
        # Horner coefficients in beta (highest power first) for u^0, u^1, u^2
        self._horner = tuple(tuple(TABLE_2_2[(i, j)] for j in range(4, -1, -1))
                             for i in range(3))

    def loads(self, u_mps: float, beta_rad: float) -> tuple[float, float, float]:
        if not self.enabled:
            return 0.0, 0.0, 0.0
        u = min(max(u_mps, 0.0), U_FIT_MAX)
        b = math.pi - abs(math.remainder(beta_rad, 2.0 * math.pi))  # beta_p: 0 = head sea
        poly = 0.0
        for coeffs in reversed(self._horner):  # (2.33) = p0(b) + u p1(b) + u^2 p2(b)
            acc = 0.0
            for c in coeffs:
                acc = acc * b + c
            poly = poly * u + acc
        f1 = self._surge_gain * poly
        s = math.sin(beta_rad)
        return f1, self._f2_gain * s, self._f6_gain * s


def mean_drift_loads(u_mps: float, beta_rad: float, sea: SeaStateParams | None = None,
                     drift: DriftParams | None = None) -> DriftLoads:
    """The mean drift loads (f1_bar, f2_bar, f6_bar) at surge speed u and wave heading beta."""
    model = DriftModel(sea or SeaStateParams(), drift or DriftParams())
    return DriftLoads(*model.loads(u_mps, beta_rad))
