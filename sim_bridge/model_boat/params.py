"""Model-boat particulars and empirical assumptions (values in ``config/model_boat.toml``).

Table 2.3 gives only L, B, draft, mass and I_z; everything else is an assumption stated here
(units, range, meaning) and in the config file (the value and why).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from hal.params import check_ranges, load_toml, param

__all__ = ["DEFAULT_CONFIG", "HullParams", "ModelBoatParams", "PropellerParams", "RudderParams",
           "load_model_boat_params"]

DEFAULT_CONFIG = Path(__file__).resolve().parents[2] / "config" / "model_boat.toml"


@dataclass(frozen=True, slots=True)
class HullParams:
    """Main particulars (Table 2.3), water, and the hull-force assumptions."""

    length_m: float = param(1.60, "m", (0.2, 10.0), "length L (Table 2.3)")
    beam_m: float = param(0.38, "m", (0.02, 3.0), "beam B (Table 2.3)")
    draft_m: float = param(0.17, "m", (0.01, 2.0), "draft T (Table 2.3, 'H')")
    mass_kg: float = param(38.0, "kg", (0.1, 1e4), "mass m (Table 2.3)")
    inertia_z_kgm2: float = param(2.7, "kg m^2", (1e-3, 1e4), "yaw inertia I_z (Table 2.3)")
    water_density_kgpm3: float = param(1000.0, "kg/m^3", (990.0, 1030.0), "water density rho")
    kinematic_viscosity_m2ps: float = param(1.14e-6, "m^2/s", (5e-7, 2e-6),
                                            "kinematic viscosity nu (for Reynolds number)")
    surge_added_mass_ratio: float = param(0.05, "-", (0.0, 0.5),
                                          "surge added mass -X_udot / m")
    crossflow_drag_coefficient: float = param(0.8, "-", (0.0, 2.0),
                                              "2-D cross-flow drag coefficient C_D of the hull "
                                              "sections (quadratic sway/yaw damping)")
    form_factor: float = param(0.2, "-", (0.0, 1.0),
                               "ITTC-1957 form factor k: C_T = (1+k) C_F + C_R")
    residual_resistance_coefficient: float = param(0.0005, "-", (0.0, 0.01),
                                                   "residual (wave) resistance coefficient C_R")

    def __post_init__(self) -> None:
        check_ranges(self)  # direct construction skips the loader's range checks


@dataclass(frozen=True, slots=True)
class PropellerParams:
    """Two propellers, one each side, opposite rotating; thrust from a linear K_T curve."""

    diameter_m: float = param(0.07, "m", (0.005, 1.0), "propeller diameter D")
    lateral_offset_m: float = param(0.095, "m", (0.0, 1.0),
                                    "shaft lines at y = +/- offset (starboard/port); each "
                                    "rudder sits on its propeller's shaft line")
    kt0: float = param(0.40, "-", (0.0, 1.0), "K_T(J) = kt0 + kt1 J, value at J = 0")
    kt1: float = param(-0.36, "-", (-2.0, 0.0), "K_T(J) = kt0 + kt1 J, slope")
    wake_fraction: float = param(0.15, "-", (0.0, 0.6), "Taylor wake fraction w_P")
    thrust_deduction: float = param(0.10, "-", (0.0, 0.5), "thrust deduction t")
    n_max_rpm: float = param(6000.0, "rpm", (10.0, 60000.0),
                             "largest propeller speed the plant accepts (|n| <= n_max)")

    def __post_init__(self) -> None:
        check_ranges(self)  # direct construction skips the loader's range checks


@dataclass(frozen=True, slots=True)
class RudderParams:
    """Two rudders, one behind each propeller; MMG-type rudder force (Yasukawa et al. 2015)."""

    span_m: float = param(0.10, "m", (0.005, 1.0), "rudder span h_R")
    chord_m: float = param(0.07, "m", (0.005, 1.0), "rudder chord (area = span x chord)")
    x_m: float = param(-0.76, "m", (-5.0, 0.0), "rudder stock position x_R (aft is negative)")
    flow_straightening: float = param(0.5, "-", (0.0, 1.0),
                                      "flow-straightening factor gamma_R on lateral inflow")
    lever_ratio: float = param(-0.9, "-", (-2.0, 0.0),
                               "effective lever l'_R = l_R / L of yaw rate in lateral inflow")
    wake_ratio: float = param(1.0, "-", (0.5, 1.5), "epsilon = (1 - w_R) / (1 - w_P)")
    slipstream_kappa: float = param(0.5, "-", (0.0, 1.0),
                                    "kappa: share of the far slipstream speed-up at the rudder")
    hull_force_ratio: float = param(0.2, "-", (0.0, 1.0),
                                    "a_H: extra hull side force induced by the rudder")
    hull_force_x_ratio: float = param(-0.45, "-", (-1.0, 0.0),
                                      "x'_H = x_H / L: where the induced hull force acts")
    drag_factor: float = param(0.3, "-", (0.0, 1.0),
                               "t_R in X_R = -(1 - t_R) F_N sin(delta)")
    delta_domain_rad: float = param(math.radians(90.0), "rad",
                                    (math.radians(10.0), math.radians(90.0)),
                                    "largest rudder angle the plant accepts (the mechanical "
                                    "stops at +/-30 deg belong to the servo model)", edge="deg")

    def __post_init__(self) -> None:
        check_ranges(self)  # direct construction skips the loader's range checks

    @property
    def area_m2(self) -> float:
        return self.span_m * self.chord_m

    @property
    def aspect_ratio(self) -> float:
        return self.span_m / self.chord_m


@dataclass(frozen=True, slots=True)
class ModelBoatParams:
    """Everything the model-boat hull plant needs."""

    hull: HullParams = HullParams()
    propeller: PropellerParams = PropellerParams()
    rudder: RudderParams = RudderParams()

    def __post_init__(self) -> None:
        half = self.hull.length_m / 2.0
        if abs(self.rudder.x_m) > half:
            raise ValueError(f"rudder x_m = {self.rudder.x_m} lies outside the hull "
                             f"(|x| <= L/2 = {half})")
        if self.propeller.diameter_m > self.hull.draft_m * 1.5:
            raise ValueError(f"propeller diameter {self.propeller.diameter_m} m is implausible "
                             f"for draft {self.hull.draft_m} m")
        if self.propeller.kt0 <= 0.0:
            raise ValueError("propeller kt0 must be positive (thrust at J = 0)")


def load_model_boat_params(path: str | Path = DEFAULT_CONFIG) -> ModelBoatParams:
    """Read ``[model_boat]`` from a TOML file, strictly (errors name file, key and value)."""
    return load_toml(ModelBoatParams, path, "model_boat")
