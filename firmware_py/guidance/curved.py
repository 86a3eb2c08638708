"""Curved paths: a chain of lines and circular arcs with curvature, closest-point projection.

The origin of {SF} is the closest point on the chain (Sec. 1.1.3). The first call after
``reset()`` searches every segment; later calls search a small window around the current
segment and slide it forward while the best point lies at the window's front, so the cost is
O(1) per call and progress never jumps to a far-away part of a path that comes back near
itself. Before the start and after the end, an end segment that is a line extends as a line;
``finished`` is set once the progress reaches the end of an open path.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from firmware_py.guidance.base import PathErrors, wrap_pi
from firmware_py.guidance.segments import Arc, Line, Projection, Segment, check_points

__all__ = ["CurvedPath", "fillet_segments"]

MIN_SEGMENT_M = 1e-6
_GAP_M = 1e-6


def _start(seg: Segment) -> tuple[float, float]:
    return (seg.x0, seg.y0) if isinstance(seg, Line) else seg.point(seg.theta0)


def fillet_segments(points: Sequence[Sequence[float]], radius_m: float) -> list[Segment]:
    """Way-points joined by straight legs, each interior corner rounded by an arc of radius R."""
    pts = check_points("CurvedPath.from_waypoints", points, MIN_SEGMENT_M)
    if not (math.isfinite(radius_m) and radius_m > 0.0):
        raise ValueError(f"CurvedPath.from_waypoints: turn radius must be positive, "
                         f"got {radius_m!r}")
    legs = [Line(*pts[i], *pts[i + 1]) for i in range(len(pts) - 1)]
    cut = [0.0] * (len(pts))  # tangent distance cut from each way-point
    turns = [0.0] * (len(pts))
    for i in range(1, len(pts) - 1):
        turn = wrap_pi(legs[i].chi0 - legs[i - 1].chi0)
        if abs(turn) > math.pi - 1e-6:
            raise ValueError(f"CurvedPath.from_waypoints: the path reverses at point {i} = "
                             f"{pts[i]}; no arc can round a 180 deg turn")
        turns[i], cut[i] = turn, radius_m * math.tan(abs(turn) / 2.0)
    for i, leg in enumerate(legs):
        if cut[i] + cut[i + 1] > leg.length + 1e-9:
            raise ValueError(f"CurvedPath.from_waypoints: turn radius {radius_m} m is too large "
                             f"for leg {i} ({leg.length:.3f} m between points {i} and {i + 1})")
    out: list[Segment] = []
    for i, leg in enumerate(legs):
        c, s = math.cos(leg.chi0), math.sin(leg.chi0)
        a0, a1 = cut[i], leg.length - cut[i + 1]
        if a1 - a0 > MIN_SEGMENT_M:
            out.append(Line(leg.x0 + a0 * c, leg.y0 + a0 * s, leg.x0 + a1 * c, leg.y0 + a1 * s))
        turn = turns[i + 1] if i + 1 < len(legs) else 0.0
        if abs(turn) > 1e-9:
            sign = 1.0 if turn > 0 else -1.0
            tx, ty = leg.x0 + a1 * c, leg.y0 + a1 * s
            cx, cy = tx - sign * radius_m * s, ty + sign * radius_m * c  # centre to that side
            out.append(Arc(cx, cy, radius_m, leg.chi0 - sign * math.pi / 2, turn))
    return out


class CurvedPath:
    """A connected chain of ``Line`` and ``Arc`` segments (position-continuous)."""

    def __init__(self, segments: Sequence[Segment], *, closed: bool = False) -> None:
        segs = list(segments)
        if not segs:
            raise ValueError("CurvedPath: needs at least one segment")
        for i, seg in enumerate(segs):
            if not isinstance(seg, (Line, Arc)):
                raise ValueError(f"CurvedPath: segment {i} is {seg!r}, not a Line or an Arc")
            vals = [getattr(seg, f) for f in seg.__dataclass_fields__]
            if not all(math.isfinite(v) for v in vals):
                raise ValueError(f"CurvedPath: segment {i} = {seg} is not finite")
            if not seg.length > MIN_SEGMENT_M:
                raise ValueError(f"CurvedPath: segment {i} = {seg} has zero length")
        links = list(zip(segs, segs[1:] + (segs[:1] if closed else []), strict=False))
        for i, (a, b) in enumerate(links):
            (xa, ya), (xb, yb) = a.end(), _start(b)
            if math.hypot(xb - xa, yb - ya) > _GAP_M * max(1.0, a.length):
                raise ValueError(f"CurvedPath: segment {i} ends at ({xa:.6g}, {ya:.6g}) but "
                                 f"the next starts at ({xb:.6g}, {yb:.6g})")
        self.segments = segs
        self.closed = closed
        self._s0 = [0.0]
        for seg in segs:
            self._s0.append(self._s0[-1] + seg.length)
        self.length_m = self._s0[-1]
        self._k = -1

    @classmethod
    def from_waypoints(cls, points: Sequence[Sequence[float]], radius_m: float) -> CurvedPath:
        """Way-point legs with every corner rounded by a circular arc of ``radius_m``."""
        return cls(fillet_segments(points, radius_m))

    @classmethod
    def circle(cls, cx: float, cy: float, radius_m: float, *, clockwise: bool = True,
               theta0_rad: float = 0.0) -> CurvedPath:
        """A closed circle; ``theta0`` is the polar angle (from north) of the start point."""
        if not (math.isfinite(radius_m) and radius_m > 0.0):
            raise ValueError(f"CurvedPath.circle: radius must be positive, got {radius_m!r}")
        sweep = 2.0 * math.pi if clockwise else -2.0 * math.pi
        return cls([Arc(cx, cy, radius_m, theta0_rad, sweep)], closed=True)

    def reset(self) -> None:
        """Forget progress: the next call searches the whole path."""
        self._k = -1

    def _project(self, k: int, x: float, y: float) -> Projection:
        last = len(self.segments) - 1
        return self.segments[k].project(x, y, k == 0 and not self.closed,
                                        k == last and not self.closed)

    def closest_brute(self, x: float, y: float) -> tuple[int, Projection]:
        """The closest point over every segment (initial search, and a benchmark baseline)."""
        segs, last, op = self.segments, len(self.segments) - 1, not self.closed
        best = min(range(len(segs)),
                   key=lambda k: segs[k].d2(x, y, k == 0 and op, k == last and op))
        return best, self._project(best, x, y)

    def _closest_windowed(self, x: float, y: float) -> tuple[int, Projection]:
        segs, n, k = self.segments, len(self.segments), self._k
        closed, last = self.closed, len(self.segments) - 1
        for _ in range(n):
            best_k, best_d2, front = -1, math.inf, -1
            for o in (-1, 0, 1, 2):
                c = (k + o) % n if closed else k + o
                if not 0 <= c < n:
                    continue
                front = c
                d2 = segs[c].d2(x, y, c == 0 and not closed, c == last and not closed)
                if d2 < best_d2:
                    best_k, best_d2 = c, d2
            if best_k != front or (front == last and not closed) or best_k == k:
                break
            k = best_k  # the best point is at the window's front: slide forward
        return best_k, self._project(best_k, x, y)

    def errors(self, x_m: float, y_m: float, psi_rad: float) -> PathErrors:
        if self._k < 0:
            k, pr = self.closest_brute(x_m, y_m)
        else:
            k, pr = self._closest_windowed(x_m, y_m)
        self._k = k
        s = self._s0[k] + pr.s_local
        finished = not self.closed and s >= self.length_m
        return PathErrors(pr.e_m, wrap_pi(psi_rad - pr.psi_sf_rad), pr.kappa_1pm,
                          min(max(s, 0.0), self.length_m) if not self.closed else s,
                          pr.psi_sf_rad, pr.x_m, pr.y_m, finished)
