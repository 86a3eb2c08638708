"""Standard manoeuvres on the S175: turning circle and zigzag (Figure 2.1 and ITTC practice).

Definitions (ITTC): advance = distance along the approach course when the heading has changed
by 90 deg; transfer = distance normal to it at 90 deg; tactical diameter = normal distance at
180 deg. Steady values are means over the last ``steady_window_s`` of the run; ``steady``
says whether they are: the yaw rate over that window varies (max - min) by less than
``STEADY_R_VARIATION`` (2 %) of its mean and the heading has turned more than 360 deg.
Otherwise the steady_* values are transients (run longer).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim_bridge.s175.model import ModelDomainError
from sim_bridge.s175.params import S175Params
from sim_bridge.s175.simulator import S175Simulator, Trajectory, initial_state

__all__ = ["STEADY_R_VARIATION", "TurnResult", "ZigzagResult", "turning_circle", "zigzag"]

STEADY_R_VARIATION = 0.02  # (max - min) / |mean| of r over the steady window


@dataclass(frozen=True, slots=True)
class TurnResult:
    advance_m: float
    transfer_m: float
    tactical_diameter_m: float
    steady_u_mps: float
    steady_v_mps: float
    steady_r_radps: float
    steady_phi_deg: float
    max_phi_deg: float
    steady_diameter_m: float
    steady: bool  # the steady_* values are steady (see the module docstring)
    trajectory: Trajectory

    def metrics(self) -> dict[str, float | bool]:
        return {k: getattr(self, k) for k in self.__slots__ if k != "trajectory"}  # type: ignore[attr-defined]


@dataclass(frozen=True, slots=True)
class ZigzagResult:
    overshoot_deg: list[float]
    switch_times_s: list[float]
    trajectory: Trajectory

    def metrics(self) -> dict[str, list[float]]:
        return {"overshoot_deg": self.overshoot_deg, "switch_times_s": self.switch_times_s}


def _crossing(t: np.ndarray, turned: np.ndarray, values: np.ndarray, level: float) -> float:
    """``values`` interpolated where ``turned`` first reaches ``level`` (NaN if it never does)."""
    idx = np.flatnonzero(turned >= level)
    if idx.size == 0 or idx[0] == 0:
        return math.nan
    k = idx[0]
    w = (level - turned[k - 1]) / (turned[k] - turned[k - 1])
    return float(values[k - 1] + w * (values[k] - values[k - 1]))


def _check_rudder(params: S175Params, rudder_rad: float) -> None:
    if not abs(rudder_rad) <= params.delta_max_rad + 1e-12:
        raise ModelDomainError(f"S175: rudder {math.degrees(rudder_rad):.4g} deg exceeds "
                               f"delta_max {math.degrees(params.delta_max_rad):.4g} deg (the "
                               "steering gear would saturate it)")


def _is_steady(r_tail: np.ndarray, turned_rad: float) -> bool:
    mean = float(np.mean(r_tail))
    spread = float(np.max(r_tail) - np.min(r_tail))
    return bool(mean != 0.0 and spread < STEADY_R_VARIATION * abs(mean)
                and turned_rad > 2.0 * math.pi)


def turning_circle(params: S175Params, *, u0_mps: float, n_rpm: float, rudder_rad: float,
                   duration_s: float = 600.0, dt: float = 0.1,
                   steady_window_s: float = 100.0) -> TurnResult:
    """Rudder to ``rudder_rad`` at t = 0 from a straight run at ``u0``, shaft held at ``n``."""
    _check_rudder(params, rudder_rad)
    sim = S175Simulator(params, initial_state(u0_mps, n_rpm), dt)
    traj = sim.run(duration_s, lambda t, x: (rudder_rad, n_rpm))
    x = traj.x
    sign = 1.0 if rudder_rad >= 0 else -1.0
    turned = sign * (x[:, 5] - x[0, 5])
    advance = _crossing(traj.t, turned, x[:, 3], math.pi / 2)
    transfer = sign * _crossing(traj.t, turned, x[:, 4], math.pi / 2)
    tactical = sign * _crossing(traj.t, turned, x[:, 4], math.pi)
    tail = traj.t >= traj.t[-1] - steady_window_s
    u_s, v_s, r_s = (float(x[tail, i].mean()) for i in (0, 1, 2))
    phi = x[:, 7]
    k_max = int(np.argmax(np.abs(phi)))
    return TurnResult(
        advance_m=advance, transfer_m=transfer, tactical_diameter_m=tactical,
        steady_u_mps=u_s, steady_v_mps=v_s, steady_r_radps=r_s,
        steady_phi_deg=math.degrees(float(phi[tail].mean())),
        max_phi_deg=math.degrees(float(phi[k_max])),
        steady_diameter_m=2.0 * math.hypot(u_s, v_s) / abs(r_s) if r_s else math.inf,
        steady=_is_steady(x[tail, 2], float(turned[-1])),
        trajectory=traj,
    )


def zigzag(params: S175Params, *, u0_mps: float, n_rpm: float, rudder_rad: float,
           heading_rad: float, duration_s: float = 600.0, dt: float = 0.1) -> ZigzagResult:
    """Z-manoeuvre: rudder +/-``rudder_rad``, switched when the heading passes +/-``heading_rad``.

    Overshoot i = how far the heading goes beyond the check heading after switch i.
    """
    _check_rudder(params, rudder_rad)
    sim = S175Simulator(params, initial_state(u0_mps, n_rpm), dt)
    side = 1.0
    switches: list[float] = []

    def command(t: float, x: list[float]) -> tuple[float, float]:
        nonlocal side
        psi = x[5]
        if (side > 0 and psi >= heading_rad) or (side < 0 and psi <= -heading_rad):
            side = -side
            switches.append(t)
        return side * rudder_rad, n_rpm

    traj = sim.run(duration_s, command)
    psi = traj.x[:, 5]
    overshoots: list[float] = []
    for i, ts in enumerate(switches):
        end = switches[i + 1] if i + 1 < len(switches) else None
        seg = (traj.t >= ts) & ((traj.t < end) if end is not None else True)
        if end is None:  # the last swing counts only once it has turned back
            r_seg = traj.x[seg, 2]
            prior = -1.0 if i % 2 == 0 else 1.0  # rudder after switch i
            if not np.any(np.sign(r_seg) == prior):
                break
        check = heading_rad if i % 2 == 0 else -heading_rad
        extreme = psi[seg].max() if i % 2 == 0 else psi[seg].min()
        overshoots.append(math.degrees(abs(extreme - check)))
    return ZigzagResult(overshoots, switches, traj)
