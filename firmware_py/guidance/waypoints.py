"""Way-point paths: piecewise straight legs with a circle-of-acceptance switching rule.

The active leg k runs from way-point k to k+1; errors are measured to the *line* through the
leg (so e and psi_tilde are continuous while a leg is active and kappa = 0, Sec. 1.1.3). The
path switches to the next leg when the vessel comes within the acceptance radius of the leg's
end way-point (Fossen 2011, Sec. 10.3.2) or, if it misses that circle, when it passes the
normal to the leg through that way-point. Switching changes psi_SF by the turn angle (a step
in psi_tilde), as on any way-point autopilot. ``finished`` is set past the last way-point.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from firmware_py.guidance.base import PathErrors, wrap_pi
from firmware_py.guidance.segments import Line, check_points

__all__ = ["WaypointPath"]

MIN_LEG_M = 1e-6


class WaypointPath:
    """Way-points ``[(x, y), ...]`` [m, NED]; ``acceptance_radius_m`` (e.g. 2 ship lengths)."""

    def __init__(self, points: Sequence[Sequence[float]], acceptance_radius_m: float) -> None:
        pts = check_points("WaypointPath", points, MIN_LEG_M)
        if not (math.isfinite(acceptance_radius_m) and acceptance_radius_m >= 0.0):
            raise ValueError(f"WaypointPath: acceptance radius must be >= 0 and finite, got "
                             f"{acceptance_radius_m!r}")
        self.points = pts
        self.acceptance_radius_m = float(acceptance_radius_m)
        self.legs = [Line(*pts[i], *pts[i + 1]) for i in range(len(pts) - 1)]
        self._s0 = [0.0]
        for leg in self.legs:
            self._s0.append(self._s0[-1] + leg.length)
        self.length_m = self._s0[-1]
        self._k = 0

    @property
    def active_leg(self) -> int:
        return self._k

    def reset(self) -> None:
        """Back to the first leg."""
        self._k = 0

    def _switch_due(self, k: int, x: float, y: float) -> bool:
        leg = self.legs[k]
        near = math.hypot(leg.x1 - x, leg.y1 - y) <= self.acceptance_radius_m
        passed = leg.project(x, y, True, True).s_local >= leg.length
        return near or passed

    def errors(self, x_m: float, y_m: float, psi_rad: float) -> PathErrors:
        last = len(self.legs) - 1
        while self._k < last and self._switch_due(self._k, x_m, y_m):
            self._k += 1
        k = self._k
        pr = self.legs[k].project(x_m, y_m, True, True)
        s = self._s0[k] + pr.s_local
        finished = k == last and pr.s_local >= self.legs[k].length
        return PathErrors(pr.e_m, wrap_pi(psi_rad - pr.psi_sf_rad), 0.0,
                          min(max(s, 0.0), self.length_m), pr.psi_sf_rad, pr.x_m, pr.y_m,
                          finished)
