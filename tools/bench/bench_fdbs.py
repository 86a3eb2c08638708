"""FDBS step cost including the closest-point search on a 100-way-point path (target 20 us).

The path is 100 way-points (a zigzag of 500 m legs) with every corner rounded by a 60 m arc
(197 segments). Poses walk along the path with a 15 m scatter, as a vessel would. The figure
is one guidance + FDBS step (errors -> FollowerInput -> step); the baseline does the same
with a brute-force closest-point search over all segments.
"""

from __future__ import annotations

import math

import numpy as np

from firmware_py.control.base import FollowerInput
from firmware_py.control.fdbs import FdbsFollower, FdbsParams
from firmware_py.guidance.base import wrap_pi
from firmware_py.guidance.curved import CurvedPath
from firmware_py.guidance.waypoints import WaypointPath
from tools.bench.core import Result, per_call_us

__all__ = ["poses_along", "run", "zigzag"]


def zigzag(n: int = 100, leg_m: float = 500.0) -> list[tuple[float, float]]:
    return [(i * leg_m, (i % 2) * 0.4 * leg_m) for i in range(n)]


def poses_along(path: CurvedPath, count: int, seed: int = 3) -> list[tuple[float, float, float]]:
    """Poses at even progress steps with a random offset and heading scatter."""
    rng = np.random.default_rng(seed)
    out = []
    for s in np.linspace(0.0, path.length_m, count):
        k = int(np.searchsorted(path._s0, s, side="right") - 1)
        k = min(k, len(path.segments) - 1)
        pr = path.segments[k]
        local = s - path._s0[k]
        if hasattr(pr, "_c"):
            x, y, chi = pr.x0 + local * pr._c, pr.y0 + local * pr._s, pr.chi0
        else:
            th = pr.theta0 + math.copysign(local / pr.radius, pr.sweep)
            x, y = pr.point(th)
            chi = th + math.copysign(math.pi / 2, pr.sweep)
        out.append((x + rng.normal(0, 15), y + rng.normal(0, 15),
                    wrap_pi(chi + rng.normal(0, 0.1))))
    return out


def _stepper(errors, ctrl: FdbsFollower, poses, reset=None):
    """One guidance + FDBS step per call, cycling through ``poses``.

    ``reset`` (the path's) is called whenever the poses restart at the path's start, so every
    timed pass measures the same walk along the path (without it, passes after the first
    start at the path's start with the search window still at its end: a stuck search).
    """
    it = [0]
    n = len(poses)

    def one() -> None:
        i = it[0]
        if i == 0 and reset is not None:
            reset()
        x, y, psi = poses[i]
        it[0] = (i + 1) % n
        err = errors(x, y, psi)
        ctrl.step(FollowerInput(0.0, err.e_m, err.psi_tilde_rad, 7.0, 0.001,
                                kappa_1pm=err.kappa_1pm))

    return one


def run() -> list[Result]:
    path = CurvedPath.from_waypoints(zigzag(), 60.0)
    poses = poses_along(path, 4000)
    ctrl = FdbsFollower(FdbsParams())
    windowed = per_call_us(_stepper(path.errors, ctrl, poses, path.reset), len(poses), repeat=5)

    def brute(x: float, y: float, psi: float):
        _, pr = path.closest_brute(x, y)
        return _Err(pr.e_m, wrap_pi(psi - pr.psi_sf_rad), pr.kappa_1pm)

    brute_us = per_call_us(_stepper(brute, ctrl, poses), 400, repeat=3)
    law_us = per_call_us(lambda: ctrl.step(FollowerInput(0.0, 10.0, 0.1, 7.0, 0.001)), 20000)
    wp = WaypointPath(zigzag(), 1000.0)
    wp_us = per_call_us(_stepper(wp.errors, ctrl, poses, wp.reset), len(poses), repeat=5)
    return [
        Result("FDBS step + closest point, 100 way-points", windowed, brute_us, "us",
               "brute force over 197 segments", "<= 20 us", windowed <= 20.0),
        Result("FDBS step alone", law_us, windowed, "us", "with the path search"),
        Result("FDBS step + way-point leg switching", wp_us, brute_us, "us",
               "brute force over 197 segments"),
    ]


class _Err:
    __slots__ = ("e_m", "kappa_1pm", "psi_tilde_rad")

    def __init__(self, e: float, pt: float, k: float) -> None:
        self.e_m, self.psi_tilde_rad, self.kappa_1pm = e, pt, k
