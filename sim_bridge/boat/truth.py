"""The ground-truth channel of the simulated boat: one sample now, or the recorded trace."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["TRUTH_FIELDS", "TruthRecorder", "TruthSample", "TruthTrace"]

TRUTH_FIELDS = ("t_s", "x_m", "y_m", "psi_rad", "u_mps", "v_mps", "r_radps",
                "rudder_port_rad", "rudder_stbd_rad", "prop_port_rpm", "prop_stbd_rpm",
                "carriage_mps")


@dataclass(frozen=True, slots=True)
class TruthSample:
    """The true state of the simulated boat at ``t_s`` (SI; propeller speeds in rpm)."""

    t_s: float
    x_m: float
    y_m: float
    psi_rad: float
    u_mps: float
    v_mps: float
    r_radps: float
    rudder_port_rad: float
    rudder_stbd_rad: float
    prop_port_rpm: float
    prop_stbd_rpm: float
    carriage_mps: float
    volts: tuple[float, float, float, float]
    currents_a: tuple[float, float, float, float]


@dataclass(frozen=True)
class TruthTrace:
    """Recorded truth, one numpy array per field of ``TRUTH_FIELDS`` (same length)."""

    t_s: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    psi_rad: np.ndarray
    u_mps: np.ndarray
    v_mps: np.ndarray
    r_radps: np.ndarray
    rudder_port_rad: np.ndarray
    rudder_stbd_rad: np.ndarray
    prop_port_rpm: np.ndarray
    prop_stbd_rpm: np.ndarray
    carriage_mps: np.ndarray


class TruthRecorder:
    """Fixed-rate recording into a growing preallocated array (doubling, amortised)."""

    def __init__(self, rate_hz: float, capacity: int = 4096) -> None:
        self.period_s = 1.0 / rate_hz
        self._data = np.empty((capacity, len(TRUTH_FIELDS)))
        self._n = 0
        self._next_t = 0.0

    def due(self, t_s: float) -> bool:
        return t_s >= self._next_t - 1e-9

    def record(self, *values: float) -> None:
        if self._n == len(self._data):
            self._data = np.concatenate([self._data, np.empty_like(self._data)])
        self._data[self._n] = values
        self._n += 1
        self._next_t = values[0] + self.period_s

    def trace(self) -> TruthTrace:
        d = self._data[: self._n].copy()
        return TruthTrace(*(d[:, k] for k in range(len(TRUTH_FIELDS))))
