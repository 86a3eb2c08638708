"""Pose and velocity from the camera fixes: alpha-beta filters, prediction over the latency.

The camera system delivers (x, y, psi) at about 25 Hz, about 40 ms old. Each new fix updates
three alpha-beta filters (x, y, psi; heading innovations wrapped) at the fix's capture time
``t - age``; between fixes and over the latency the estimate is propagated at constant
velocity. Body-frame speeds follow from the tank-frame velocity:
``u = xdot cos psi + ydot sin psi``, ``v = -xdot sin psi + ydot cos psi``, ``r = psi_dot``.
Allocation-free (floats only).
"""

from __future__ import annotations

import math

from firmware_py.config import EstimatorParams

__all__ = ["PoseEstimator"]

_TWO_PI = 2.0 * math.pi


def _wrap(a: float) -> float:
    a = math.fmod(a + math.pi, _TWO_PI)
    if a <= 0.0:
        a += _TWO_PI
    return a - math.pi


class PoseEstimator:
    """State at ``t_fix``: x, y, psi and their rates; ``predict(t)`` fills the ``*_now``."""

    __slots__ = (
        "ab",
        "bp",
        "ha",
        "hb",
        "initialised",
        "predict_latency",
        "psi",
        "psi_dot",
        "psi_now",
        "t_fix",
        "u_now",
        "v_now",
        "x",
        "x_now",
        "xdot",
        "y",
        "y_now",
        "ydot",
    )

    def __init__(self, p: EstimatorParams) -> None:
        self.ab, self.bp = p.position_alpha, p.position_beta
        self.ha, self.hb = p.heading_alpha, p.heading_beta
        self.predict_latency = p.predict_latency
        self.reset()

    def reset(self) -> None:
        self.initialised = False
        self.t_fix = -math.inf
        self.x = self.y = self.psi = 0.0
        self.xdot = self.ydot = self.psi_dot = 0.0
        self.x_now = self.y_now = self.psi_now = math.nan
        self.u_now = self.v_now = math.nan

    def update(self, t_meas: float, x: float, y: float, psi: float) -> None:
        """A new fix taken at ``t_meas``."""
        if not self.initialised:
            self.x, self.y, self.psi = x, y, psi
            self.xdot = self.ydot = self.psi_dot = 0.0
            self.t_fix, self.initialised = t_meas, True
            return
        dt = t_meas - self.t_fix
        if not dt > 1e-6:  # out of order or duplicate: ignore
            return
        if dt > 1.0:  # after a long outage: restart the velocities
            self.x, self.y, self.psi, self.t_fix = x, y, psi, t_meas
            self.xdot = self.ydot = self.psi_dot = 0.0
            return
        a, b = self.ab, self.bp / dt
        px, py = self.x + self.xdot * dt, self.y + self.ydot * dt
        rx, ry = x - px, y - py
        self.x, self.xdot = px + a * rx, self.xdot + b * rx
        self.y, self.ydot = py + a * ry, self.ydot + b * ry
        ppsi = self.psi + self.psi_dot * dt
        rpsi = _wrap(psi - ppsi)
        self.psi = _wrap(ppsi + self.ha * rpsi)
        self.psi_dot += self.hb / dt * rpsi
        self.t_fix = t_meas

    def predict(self, t: float) -> None:
        """Propagate to ``t`` (or just use the last fix when prediction is off)."""
        if not self.initialised:
            return
        dt = t - self.t_fix if self.predict_latency else 0.0
        self.x_now = self.x + self.xdot * dt
        self.y_now = self.y + self.ydot * dt
        psi = _wrap(self.psi + self.psi_dot * dt)
        self.psi_now = psi
        c, s = math.cos(psi), math.sin(psi)
        self.u_now = self.xdot * c + self.ydot * s
        self.v_now = -self.xdot * s + self.ydot * c

    @property
    def r_now(self) -> float:
        return self.psi_dot if self.initialised else math.nan
