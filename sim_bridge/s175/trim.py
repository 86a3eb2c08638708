"""Straight-run shaft trim of the S175: the shaft speed n <= n_max at which u is steady.

The search never goes above ``n_max_rpm``: beyond it the model saturates the shaft command
(2.18), so a trim there would not be an equilibrium of the commanded system.
"""

from __future__ import annotations

from scipy.optimize import brentq

from sim_bridge.s175.model import ModelDomainError, make_core
from sim_bridge.s175.params import S175Params

__all__ = ["max_straight_speed_mps", "straight_speed_mps", "straight_trim_rpm"]

_N_LOW_RPM = 1.0  # lowest shaft speed searched


def _u_dot(params: S175Params, u_mps: float, n_rpm: float, surge_load_n: float) -> float:
    core = make_core(params)
    return core(u_mps, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, n_rpm, 0.0, n_rpm,
                surge_load_n, 0.0, 0.0, 0.0)[0]


def straight_speed_mps(params: S175Params, n_rpm: float, surge_load_n: float = 0.0, *,
                       xtol: float = 1e-10) -> float:
    """Steady straight speed u at shaft speed ``n`` under surge load X [N].

    Searched over the model's speed range [speed_min_mps, speed_max_mps]; raises
    ModelDomainError if the speed lies outside it.
    """
    lo, hi = params.speed_min_mps, params.speed_max_mps
    f_lo, f_hi = (_u_dot(params, u, n_rpm, surge_load_n) for u in (lo, hi))
    if f_hi > 0.0:
        raise ModelDomainError(f"S175: at n = {n_rpm:g} rpm the ship runs faster than the "
                               f"model's speed_max_mps = {hi:g} m/s")
    if f_lo < 0.0:
        raise ModelDomainError(f"S175: at n = {n_rpm:g} rpm the ship cannot reach "
                               f"speed_min_mps = {lo:g} m/s against X = {surge_load_n:.4g} N")
    return float(brentq(lambda u: _u_dot(params, u, n_rpm, surge_load_n), lo, hi, xtol=xtol))


def max_straight_speed_mps(params: S175Params, surge_load_n: float = 0.0) -> float:
    """Steady straight speed at ``n = n_max`` under surge load X [N] (16.75 m/s in calm water
    with ``speed_max_mps`` raised; the default 15 m/s limit makes it a ModelDomainError)."""
    return straight_speed_mps(params, params.n_max_rpm, surge_load_n)


def straight_trim_rpm(params: S175Params, u_mps: float, surge_load_n: float = 0.0, *,
                      xtol: float = 1e-10) -> float:
    """Shaft speed in [1, n_max] rpm holding ``u`` straight ahead against surge load X [N].

    Raises ModelDomainError when no such shaft speed exists (e.g. "no shaft speed <= 160 rpm
    holds u = 17 m/s; the most is 16.75 m/s").
    """
    lo, hi = _N_LOW_RPM, params.n_max_rpm
    load = f" against a surge load of {surge_load_n:.4g} N" if surge_load_n else ""
    if _u_dot(params, u_mps, hi, surge_load_n) < 0.0:
        most = max_straight_speed_mps(params, surge_load_n)
        raise ModelDomainError(f"S175: no shaft speed <= {hi:g} rpm holds u = {u_mps:g} m/s"
                               f"{load}; the most is {most:.2f} m/s")
    if _u_dot(params, u_mps, lo, surge_load_n) > 0.0:
        raise ModelDomainError(f"S175: no shaft speed >= {lo:g} rpm holds u = {u_mps:g} m/s"
                               f"{load} (the ship runs faster with the shaft at {lo:g} rpm)")
    return float(brentq(lambda n: _u_dot(params, u_mps, n, surge_load_n), lo, hi,
                        xtol=xtol, rtol=1e-15))
