"""S175 actuator limits and model-validity bounds (values in ``config/s175.toml``)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from hal.params import check_ranges, load_toml, param

__all__ = ["DEFAULT_CONFIG", "S175Params", "load_s175_params"]

DEFAULT_CONFIG = Path(__file__).resolve().parents[2] / "config" / "s175.toml"


@dataclass(frozen=True, slots=True)
class S175Params:
    """Actuator dynamics (2.17)-(2.18), their limits, and where the model stops being valid."""

    delta_max_rad: float = param(math.radians(35.0), "rad", (0.0, math.radians(45.0)),
                                 "rudder saturation |delta| <= delta_max", edge="deg")
    delta_rate_max_radps: float = param(math.radians(5.0), "rad/s",
                                        (math.radians(0.1), math.radians(30.0)),
                                        "steering-gear rate limit |delta_dot|", edge="deg")
    t_delta_s: float = param(1.0, "s", (0.01, 20.0), "rudder time constant T_delta (2.17)")
    n_max_rpm: float = param(160.0, "rpm", (1.0, 400.0), "shaft speed limit 0 <= n <= n_max")
    t_n_coeff_s_rps: float = param(5.65, "s*rps", (0.1, 100.0),
                                   "shaft time constant T_n = coeff / n[rps] above the threshold")
    t_n_low_s: float = param(18.83, "s", (0.1, 200.0),
                             "shaft time constant below the threshold speed")
    n_threshold_rps: float = param(0.3, "rps", (0.01, 5.0),
                                   "shaft speed where T_n switches to its low-speed value")
    speed_min_mps: float = param(0.5, "m/s", (0.01, 5.0),
                                 "smallest total speed U the normalised model accepts")
    speed_max_mps: float = param(15.0, "m/s", (1.0, 50.0),
                                 "largest total speed U the model is trusted at")
    yaw_rate_nondim_max: float = param(1.5, "-", (0.1, 10.0),
                                       "largest non-dimensional yaw rate |r'| = |r| L / U the "
                                       "model is trusted at")
    phi_limit_rad: float = param(math.radians(45.0), "rad", (math.radians(5.0), math.radians(80.0)),
                                 "largest roll angle the model is trusted at", edge="deg")

    def __post_init__(self) -> None:
        check_ranges(self)  # direct construction skips the loader's range checks
        if self.speed_max_mps <= self.speed_min_mps:
            raise ValueError(f"S175Params: speed_max_mps = {self.speed_max_mps:g} m/s must "
                             f"exceed speed_min_mps = {self.speed_min_mps:g} m/s")


def load_s175_params(path: str | Path = DEFAULT_CONFIG) -> S175Params:
    """Read ``[s175]`` from a TOML file, strictly (errors name file, key and value)."""
    return load_toml(S175Params, path, "s175")
