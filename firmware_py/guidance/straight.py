"""An infinite straight line through a point with a direction (the seed's Chapter 3-5 path)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from firmware_py.guidance.base import PathErrors, wrap_pi

__all__ = ["StraightLine"]


@dataclass(frozen=True, slots=True)
class StraightLine:
    """The line through ``(x0, y0)`` with direction ``chi`` (rad from north); kappa = 0."""

    x0_m: float = 0.0
    y0_m: float = 0.0
    chi_rad: float = 0.0
    length_m: float = math.inf

    def __post_init__(self) -> None:
        if not all(math.isfinite(v) for v in (self.x0_m, self.y0_m, self.chi_rad)):
            raise ValueError(f"StraightLine: point and direction must be finite, got {self}")

    def errors(self, x_m: float, y_m: float, psi_rad: float) -> PathErrors:
        c, s = math.cos(self.chi_rad), math.sin(self.chi_rad)
        dx, dy = x_m - self.x0_m, y_m - self.y0_m
        along = c * dx + s * dy
        e = -s * dx + c * dy  # starboard of the direction is positive
        return PathErrors(e, wrap_pi(psi_rad - self.chi_rad), 0.0, along, self.chi_rad,
                          self.x0_m + along * c, self.y0_m + along * s)

    def reset(self) -> None:
        """A line has no progress state."""
