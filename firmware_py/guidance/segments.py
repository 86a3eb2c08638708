"""Path primitives: straight segments and circular arcs, and their closest-point projection.

Frames as in ``guidance.base``: NED, x north, y east, angles clockwise from north. A segment
knows its start point, start tangent ``chi0``, length and curvature ``kappa`` (> 0: turning to
starboard, i.e. clockwise seen from above). ``project(x, y)`` returns the closest point on the
segment (clamped to its ends, unless the segment is told to extend past them) as a
``Projection``; ``e`` > 0 to starboard of the tangent there.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from firmware_py.guidance.base import wrap_pi

__all__ = ["Arc", "Line", "Projection", "Segment", "check_points"]

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True, slots=True)
class Projection:
    """Closest point of a pose's position on one segment."""

    d2: float          # squared distance to the closest point [m^2]
    s_local: float     # arc length from the segment start [m]
    e_m: float         # signed cross-track error, > 0 to starboard
    psi_sf_rad: float  # tangent direction at the closest point
    x_m: float
    y_m: float
    kappa_1pm: float


@dataclass(frozen=True, slots=True)
class Line:
    """Straight segment from (x0, y0) to (x1, y1); direction and length are cached."""

    x0: float
    y0: float
    x1: float
    y1: float
    length: float = field(init=False)
    chi0: float = field(init=False)
    _c: float = field(init=False, repr=False)
    _s: float = field(init=False, repr=False)

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "length", math.hypot(self.x1 - self.x0, self.y1 - self.y0))
        set_(self, "chi0", math.atan2(self.y1 - self.y0, self.x1 - self.x0))
        set_(self, "_c", math.cos(self.chi0))
        set_(self, "_s", math.sin(self.chi0))

    @property
    def chi1(self) -> float:
        return self.chi0

    @property
    def kappa(self) -> float:
        return 0.0

    def end(self) -> tuple[float, float]:
        return self.x1, self.y1

    def d2(self, x: float, y: float, extend_before: bool = False,
           extend_after: bool = False) -> float:
        """Squared distance to the closest point (cheap: for the closest-segment search)."""
        c, s = self._c, self._s
        dx, dy = x - self.x0, y - self.y0
        along = c * dx + s * dy
        if along < 0.0 and not extend_before:
            return dx * dx + dy * dy
        if along > self.length and not extend_after:
            ex, ey = x - self.x1, y - self.y1
            return ex * ex + ey * ey
        cross = -s * dx + c * dy
        return cross * cross

    def project(self, x: float, y: float, extend_before: bool = False,
                extend_after: bool = False) -> Projection:
        length, c, s = self.length, self._c, self._s
        dx, dy = x - self.x0, y - self.y0
        along, cross = c * dx + s * dy, -s * dx + c * dy
        if (along < 0.0 and not extend_before) or (along > length and not extend_after):
            along = 0.0 if along < 0.0 else length
            px, py = self.x0 + along * c, self.y0 + along * s
            d2 = (x - px) ** 2 + (y - py) ** 2
            return Projection(d2, along, math.copysign(math.sqrt(d2), cross), self.chi0,
                              px, py, 0.0)
        return Projection(cross * cross, along, cross, self.chi0, self.x0 + along * c,
                          self.y0 + along * s, 0.0)


@dataclass(frozen=True, slots=True)
class Arc:
    """Circular arc about (cx, cy) of radius R from polar angle theta0 through ``sweep``.

    Polar angles are measured like headings (from north, clockwise). ``sweep`` > 0 runs
    clockwise (a starboard turn, kappa = +1/R), ``sweep`` < 0 anticlockwise (kappa = -1/R).
    """

    cx: float
    cy: float
    radius: float
    theta0: float
    sweep: float

    @property
    def length(self) -> float:
        return self.radius * abs(self.sweep)

    @property
    def kappa(self) -> float:
        return math.copysign(1.0 / self.radius, self.sweep)

    @property
    def chi0(self) -> float:
        return wrap_pi(self.theta0 + math.copysign(math.pi / 2, self.sweep))

    @property
    def chi1(self) -> float:
        return wrap_pi(self.theta0 + self.sweep + math.copysign(math.pi / 2, self.sweep))

    def point(self, theta: float) -> tuple[float, float]:
        return self.cx + self.radius * math.cos(theta), self.cy + self.radius * math.sin(theta)

    def end(self) -> tuple[float, float]:
        return self.point(self.theta0 + self.sweep)

    def d2(self, x: float, y: float, extend_before: bool = False,
           extend_after: bool = False) -> float:
        """Squared distance to the closest point (cheap: for the closest-segment search)."""
        dx, dy = x - self.cx, y - self.cy
        sign = 1.0 if self.sweep > 0.0 else -1.0
        tau = math.fmod(sign * (math.atan2(dy, dx) - self.theta0), TWO_PI)
        if tau < 0.0:
            tau += TWO_PI
        span = abs(self.sweep)
        if tau <= span:
            gap = math.sqrt(dx * dx + dy * dy) - self.radius
            return gap * gap
        end = self.theta0 + sign * (span if (tau - span) < (TWO_PI - tau) else 0.0)
        ex = x - self.cx - self.radius * math.cos(end)
        ey = y - self.cy - self.radius * math.sin(end)
        return ex * ex + ey * ey

    def project(self, x: float, y: float, extend_before: bool = False,
                extend_after: bool = False) -> Projection:
        """Arcs never extend; points past the ends project onto the nearer end."""
        del extend_before, extend_after
        sign = 1.0 if self.sweep > 0.0 else -1.0
        dx, dy = x - self.cx, y - self.cy
        rho = math.hypot(dx, dy)
        phi = math.atan2(dy, dx)
        tau = math.fmod(sign * (phi - self.theta0), TWO_PI)
        if tau < 0.0:
            tau += TWO_PI
        span = abs(self.sweep)
        if tau > span:  # outside the arc: the nearer end
            tau = span if (tau - span) < (TWO_PI - tau) else 0.0
            theta = self.theta0 + sign * tau
            px, py = self.point(theta)
            d2 = (x - px) ** 2 + (y - py) ** 2
            e = math.copysign(math.sqrt(d2), sign * (self.radius - rho))
        else:
            theta = self.theta0 + sign * tau
            px, py = self.point(theta)
            e = sign * (self.radius - rho)  # inside a starboard turn is starboard
            d2 = e * e
        chi = wrap_pi(theta + sign * math.pi / 2)
        return Projection(d2, self.radius * tau, e, chi, px, py, sign / self.radius)


Segment = Line | Arc


def check_points(who: str, points: Sequence[Sequence[float]], min_segment_m: float
                 ) -> list[tuple[float, float]]:
    """Validate way-points: at least two, finite (x, y) pairs, no zero-length segment."""
    try:
        pts = [(float(p[0]), float(p[1])) for p in points]
        bad_shape = next((i for i, p in enumerate(points) if len(p) != 2), None)
    except (TypeError, ValueError, IndexError) as exc:
        raise ValueError(f"{who}: way-points must be (x, y) pairs of numbers: {exc}") from None
    if bad_shape is not None:
        raise ValueError(f"{who}: point {bad_shape} = {points[bad_shape]!r} is not an (x, y) "
                         f"pair")
    if len(pts) < 2:
        raise ValueError(f"{who}: a path needs at least two way-points, got {len(pts)}")
    for i, (x, y) in enumerate(pts):
        if not (math.isfinite(x) and math.isfinite(y)):
            raise ValueError(f"{who}: point {i} = ({x}, {y}) is not finite")
    for i in range(len(pts) - 1):
        (xa, ya), (xb, yb) = pts[i], pts[i + 1]
        if math.hypot(xb - xa, yb - ya) < min_segment_m:
            raise ValueError(f"{who}: points {i} and {i + 1} = ({xa}, {ya}) repeat or give a "
                             f"segment shorter than {min_segment_m} m")
    return pts
