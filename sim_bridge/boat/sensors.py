"""Asynchronous sensors at their hardware rates: camera fixes, carriage speed, operator frames.

Each source samples the truth at its own rate, adds noise, may lose the sample (random
dropouts, scripted outages) and delivers it after a latency. The boat only sees the latest
delivered sample, its sequence number and its age.
"""

from __future__ import annotations

import math
import random
from collections import deque
from collections.abc import Sequence

from sim_bridge.boat.params import CameraParams, CarriageParams

__all__ = ["CarriageLink", "DelayedSource", "FixSource", "in_windows", "wrap_pi"]


def wrap_pi(a: float) -> float:
    """Wrap to (-pi, pi]."""
    a = math.fmod(a + math.pi, 2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi


def in_windows(t: float, windows: Sequence[tuple[float, float]]) -> bool:
    """Is ``t`` inside one of the [t0, t1) windows? (a loop: no generator per call)"""
    for t0, t1 in windows:  # noqa: SIM110
        if t0 <= t < t1:
            return True
    return False


class DelayedSource:
    """Samples every ``1/rate`` s, delivers each sample ``latency + U(0, jitter)`` later."""

    def __init__(self, rate_hz: float, latency_s: float, jitter_s: float,
                 rng: random.Random, outages: Sequence[tuple[float, float]] = (),
                 dropout_probability: float = 0.0, phase_s: float = 0.0) -> None:
        self.period_s = 1.0 / rate_hz
        self.latency_s, self.jitter_s = latency_s, jitter_s
        self.rng, self.outages, self.p_drop = rng, tuple(outages), dropout_probability
        self._next_k = 0
        self._phase = phase_s
        self._pending: deque[tuple[float, tuple[float, ...]]] = deque()
        self.value: tuple[float, ...] = ()
        self.rx_t_s = -math.inf
        self.seq = 0

    def due(self, t_s: float) -> bool:
        """True when a sample is due at or before ``t_s`` (call ``capture`` then)."""
        return self._phase + self._next_k * self.period_s <= t_s + 1e-12

    def capture(self, values: tuple[float, ...]) -> None:
        t_cap = self._phase + self._next_k * self.period_s
        self._next_k += 1
        if in_windows(t_cap, self.outages):
            return
        if self.p_drop > 0.0 and self.rng.random() < self.p_drop:
            return
        jitter = self.rng.uniform(0.0, self.jitter_s) if self.jitter_s > 0.0 else 0.0
        self._pending.append((t_cap + self.latency_s + jitter, values))

    def deliver(self, t_s: float) -> None:
        pending = self._pending
        while pending and pending[0][0] <= t_s + 1e-12:
            self.rx_t_s, self.value = pending.popleft()
            self.seq += 1

    def age_s(self, t_s: float) -> float:
        """Age as the boat can know it: time since reception + nominal latency."""
        return t_s - self.rx_t_s + self.latency_s


class FixSource(DelayedSource):
    """The infra-red camera system: noisy pose (x, y, psi) of the boat in the tank frame."""

    def __init__(self, p: CameraParams, rng: random.Random,
                 outages: Sequence[tuple[float, float]] = ()) -> None:
        super().__init__(p.rate_hz, p.latency_s, p.jitter_s, rng, outages,
                         p.dropout_probability)
        self.sigma_pos, self.sigma_psi = p.position_noise_m, p.heading_noise_rad

    def capture_pose(self, x: float, y: float, psi: float) -> None:
        g = self.rng.gauss
        sp, sh = self.sigma_pos, self.sigma_psi
        self.capture((x + g(0.0, sp), y + g(0.0, sp), wrap_pi(psi + g(0.0, sh))))


class CarriageLink(DelayedSource):
    """The towing carriage follows the boat along the tank; its speed comes by RF modem."""

    def __init__(self, p: CarriageParams, rng: random.Random, u0_mps: float,
                 outages: Sequence[tuple[float, float]] = ()) -> None:
        super().__init__(p.rate_hz, p.latency_s, 0.0, rng, outages)
        self.tau_s, self.sigma = p.follow_time_constant_s, p.speed_noise_mps
        self.speed_mps = u0_mps

    def follow(self, boat_xdot_mps: float, dt_s: float) -> None:
        """First-order lag of the carriage speed behind the boat's speed along the tank."""
        self.speed_mps += dt_s / self.tau_s * (boat_xdot_mps - self.speed_mps)

    def capture_speed(self) -> None:
        self.capture((self.speed_mps + self.rng.gauss(0.0, self.sigma),))

    def link_ok(self, t_s: float) -> bool:
        return not in_windows(t_s, self.outages)
