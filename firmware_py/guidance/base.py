"""The path interface: a path projects a pose onto itself and returns Serret-Frenet errors.

Conventions as in ``firmware_py.control.base``: ``e`` > 0 to starboard of the path,
``psi_tilde = psi - psi_SF`` wrapped to (-pi, pi], ``kappa`` > 0 for a path turning to
starboard. ``s_m`` is the progress along the path from its start.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

__all__ = ["Path", "PathErrors", "wrap_pi"]


def wrap_pi(angle: float) -> float:
    """Wrap to (-pi, pi]."""
    a = math.fmod(angle + math.pi, 2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi


@dataclass(frozen=True, slots=True)
class PathErrors:
    """Where a pose is relative to a path (SI units)."""

    e_m: float              # cross-track error, > 0 to starboard
    psi_tilde_rad: float    # heading error psi - psi_SF in (-pi, pi]
    kappa_1pm: float        # path curvature at the closest point
    s_m: float              # progress along the path
    psi_sf_rad: float       # path tangent direction at the closest point
    x_sf_m: float           # closest point (origin of {SF})
    y_sf_m: float
    finished: bool = False  # past the end of the path


@runtime_checkable
class Path(Protocol):
    """A geometric path; implementations may keep progress state (way-point switching)."""

    length_m: float

    def errors(self, x_m: float, y_m: float, psi_rad: float) -> PathErrors: ...

    def reset(self) -> None: ...
