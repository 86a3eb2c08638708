"""Path-following metrics shared by all experiments (Sections 3.4, 4.3.3, eq. 4.21)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["convergence_time", "path_metrics", "rudder_reversals"]


def convergence_time(t: np.ndarray, e: np.ndarray, threshold_m: float) -> float:
    """Time after which |e| stays below ``threshold_m`` (t_con); NaN if it ends above it.

    Non-finite samples of e (NaN, inf) count as above the threshold: a run that ends in NaN
    has not converged.
    """
    e = np.asarray(e, float)
    above = np.flatnonzero(~(np.abs(e) < threshold_m))  # NaN compares False: counts as above
    if above.size == 0:
        return float(t[0])
    last = above[-1]
    if last == len(t) - 1:
        return math.nan
    return float(t[last + 1])


def rudder_reversals(t: np.ndarray, delta: np.ndarray, deadband_radps: float) -> int:
    """How often the rudder rate changes sign, ignoring rates below ``deadband_radps``.

    Counts back-and-forth rudder motion (oscillation) without the creeping of a settling
    rudder: a smooth approach with one counter-rudder gives 2.
    """
    t, delta = np.asarray(t, float), np.asarray(delta, float)
    if len(t) < 3:
        return 0
    rate = np.diff(delta) / np.diff(t)
    moving = np.sign(rate[np.abs(rate) > deadband_radps])
    return int(np.count_nonzero(np.diff(moving) != 0))


def path_metrics(t: np.ndarray, e: np.ndarray, delta: np.ndarray,
                 phi: np.ndarray | None = None, *, threshold_m: float = 10.0
                 ) -> dict[str, float | bool | None]:
    """The issue's metric names, SI in, degrees out where the name says so.

    t_con_s: time after which |e| < threshold (None if never); e_overshoot_m: largest
    excursion of e past the path, opposite to the initial offset; rudder statistics from the
    actual rudder angle; roll max and RMS over the whole run (4.21).
    """
    t, e, delta = (np.asarray(a, float) for a in (t, e, delta))
    t_con = convergence_time(t, e, threshold_m)
    side = math.copysign(1.0, e[0]) if e[0] != 0 else 1.0
    rate = np.diff(delta) / np.diff(t) if len(t) > 1 else np.zeros(1)
    out: dict[str, float | bool | None] = {
        "t_con_s": None if math.isnan(t_con) else t_con,
        "e_overshoot_m": float(max(0.0, np.max(-side * e))),
        "rudder_max_deg": math.degrees(float(np.max(np.abs(delta)))),
        "rudder_rms_deg": math.degrees(float(np.sqrt(np.mean(delta**2)))),
        "rudder_rate_rms_degps": math.degrees(float(np.sqrt(np.mean(rate**2)))),
        "roll_max_deg": None,
        "roll_rms_deg": None,
        "e_final_m": float(e[-1]),
        "converged": not math.isnan(t_con),
    }
    if phi is not None:
        phi = np.asarray(phi, float)
        out["roll_max_deg"] = math.degrees(float(np.max(np.abs(phi))))
        # (4.21): sqrt(1/T int phi^2 dt), trapezoidal
        span = float(t[-1] - t[0]) or 1.0
        out["roll_rms_deg"] = math.degrees(math.sqrt(float(np.trapezoid(phi**2, t)) / span))
    return out
