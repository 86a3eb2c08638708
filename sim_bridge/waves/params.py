"""Wave-field parameters: sea state, how RAO loads reach the model, second-order drift.

Values live in ``config/waves.toml`` (tables ``[waves.sea]``, ``[waves.loads]``,
``[waves.drift]``); every key is declared here with units, range and description.
"""

from __future__ import annotations

import dataclasses
import math
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from hal.params import load_toml, param

__all__ = ["DEFAULT_CONFIG", "DriftParams", "SeaStateParams", "Spreading", "WaveLoadParams",
           "WaveParams", "load_wave_params"]

DEFAULT_CONFIG = Path(__file__).resolve().parents[2] / "config" / "waves.toml"

Spreading = Literal["long-crested", "cos-n", "cos-2s"]


@dataclass(frozen=True, slots=True)
class SeaStateParams:
    """JONSWAP sea state, directional spreading and its single-summation discretisation."""

    hs_m: float = param(3.25, "m", (0.01, 20.0), "significant wave height Hs = 4 sqrt(m0)")
    tp_s: float = param(9.53, "s", (2.0, 60.0), "spectral peak period Tp")
    gamma: float = param(3.3, "-", (1.0, 10.0), "JONSWAP peak enhancement factor")
    heading_rad: float = param(math.pi / 2, "rad", (-2 * math.pi, 2 * math.pi),
                               "mean wave propagation direction theta_wave in the earth frame "
                               "(towards; from x/north towards y/east), beta = theta - psi "
                               "(2.30)", edge="deg")
    spreading: Literal["long-crested", "cos-n", "cos-2s"] = param("long-crested", "-", None,
                                 "directional spreading: long-crested, cos-n or cos-2s")
    spreading_n: float = param(2.0, "-", (1.0, 50.0), "exponent n of D ~ cos^n(theta)")
    spreading_s: float = param(10.0, "-", (1.0, 100.0), "exponent s of D ~ cos^2s(theta/2)")
    components: int = param(200, "-", (1, 2000), "number of wave components N")
    seed: int = param(1, "-", (0, 2**32 - 1), "random seed of frequencies, directions, phases")
    band_low_factor: float = param(0.5, "-", (0.1, 1.0),
                                   "lowest component frequency / peak frequency")
    band_high_factor: float = param(3.5, "-", (1.0, 40.0),
                                    "highest component frequency / peak frequency")

    def __post_init__(self) -> None:  # direct construction gets the checks a file gets
        if self.spreading not in typing.get_args(Spreading):
            raise ValueError(f"waves: spreading = {self.spreading!r} is unknown "
                             f"(known: {', '.join(typing.get_args(Spreading))})")
        if isinstance(self.components, bool) or not isinstance(self.components, int) \
                or self.components < 1:
            raise ValueError(f"waves: components = {self.components!r}: need an integer >= 1")
        if not self.hs_m > 0.0:
            raise ValueError(f"waves: hs_m = {self.hs_m!r}: need Hs > 0")
        if not self.band_high_factor > self.band_low_factor:
            raise ValueError("waves: band_high_factor must exceed band_low_factor")

    @property
    def omega_p_radps(self) -> float:
        return 2.0 * math.pi / self.tp_s


@dataclass(frozen=True, slots=True)
class WaveLoadParams:
    """How the ShipX first-order loads (2.32) are applied to the manoeuvring model."""

    first_order: bool = param(True, "-", None, "apply first-order loads f1 f2 f4 f6 (2.32)")
    roll_arm_m: float = param(1.54, "m", (-5.0, 5.0),
                              "model CG above the ShipX CG: K = K_ShipX - arm * Y")
    yaw_arm_m: float = param(-2.547, "m", (-20.0, 20.0),
                             "ShipX CG ahead of the model origin: N = N_ShipX + arm * Y")
    speed_outside_grid: Literal["clamp", "error"] = param(
        "clamp", "-", None, "surge speed outside the RAO grid [0, 10.289] m/s: clamp or error")
    ramp_s: float = param(60.0, "s", (0.0, 600.0),
                          "half-cosine ramp of all wave loads from t = 0 (0: no ramp)")


@dataclass(frozen=True, slots=True)
class DriftParams:
    """Second-order mean drift (2.33)-(2.39); the choices the seed leaves open."""

    enabled: bool = param(True, "-", None, "apply the mean drift loads f1_bar f2_bar f6_bar")
    surge_scale_n: float = param(-1000.0, "N", (-1e5, 1e5),
                                 "N per unit of polynomial (2.33); (2.33) is an added "
                                 "resistance in kN, so X = -1000 f1")
    surge_hs_ref_m: float = param(3.25, "m", (0.01, 20.0),
                                  "Hs of Table 2.2; (2.33) is scaled by (Hs/Hs_ref)^2")
    c_f2: float = param(0.2535, "-", (0.0, 10.0), "speed correction C_f2 (2.38)")
    c_f6: float = param(0.5211, "-", (0.0, 10.0), "speed correction C_f6 (2.39)")
    mean_amplitude: Literal["rms", "rayleigh-mean", "significant"] = param(
        "rms", "-", None,
        "zeta in (2.34)-(2.35): rms Hs/(2 sqrt 2) (E[A^2] = 2 m0), rayleigh-mean "
        "sqrt(pi/2) Hs/4, significant Hs/2")
    mean_wavelength: Literal["peak", "mean-period", "zero-crossing"] = param(
        "peak", "-", None,
        "lambda in (2.36)-(2.37) from Tp (peak), T1 (mean-period) or Tz (zero-crossing)")
    wavelength_ratio_max: float = param(
        2.0, "-", (0.1, 20.0),
        "lambda/L is clamped to this in the cubic regressions (2.36)-(2.37), which blow up "
        "beyond the range they were fitted on (lambda/L = 2: Tp = 14.9 s for the S175)")


@dataclass(frozen=True, slots=True)
class WaveParams:
    """All wave-field parameters; ``[waves]`` in ``config/waves.toml``."""

    sea: SeaStateParams = dataclasses.field(default_factory=SeaStateParams)
    loads: WaveLoadParams = dataclasses.field(default_factory=WaveLoadParams)
    drift: DriftParams = dataclasses.field(default_factory=DriftParams)


def load_wave_params(path: str | Path = DEFAULT_CONFIG) -> WaveParams:
    """Read ``[waves]`` from a TOML file, strictly (errors name file, key and value)."""
    return load_toml(WaveParams, path, "waves")
