"""Follower profiles: one TOML file per vessel/scenario (config/fdbs_*.toml) -> Params.

A profile holds the shared tables once and named gain sets:

    [follower]  period_s                      [design]  u_mps, a22_1ps, b2_1ps2
    [rudder]    delta_max_deg, delta_rate_max_degps
    [gains.NAME] c1_1pm, c2_1ps, c3_1ps, p2_m2s2   (one table per gain set)
    [lqr] q_e_1pm2, q_psi, q_r_s2, r_weight    [backstepping] k1_1pm, k2_1ps, k3_1ps
    [schedule] far, near, switch_e_m, hysteresis_m    [integral] enabled, gain_radpms, limit_ms

Only [follower], [design], [rudder] and [gains] are required. Every table is read strictly:
unknown tables or keys, missing keys, wrong types and out-of-range values raise
``ConfigError`` naming the file, the key and the value.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from firmware_py.control.backstepping import BackSteppingParams
from firmware_py.control.fdbs import FdbsParams, GainScheduleParams
from firmware_py.control.laws import BackSteppingGainParams, DesignModelParams, FdbsGainParams
from firmware_py.control.limiter import RudderLimitParams
from firmware_py.control.lqr import LqrParams
from firmware_py.control.rudder_follower import IntegralParams
from hal.params import ConfigError, from_mapping, param, read_toml

__all__ = ["FollowerTableParams", "LqrWeightsParams", "Profile", "ScheduleTableParams",
           "load_profile"]

_TABLES = ("follower", "design", "rudder", "gains", "lqr", "backstepping", "schedule",
           "integral")


@dataclass(frozen=True, slots=True)
class FollowerTableParams:
    """[follower]: what every follower of the profile shares."""

    period_s: float = param(0.1, "s", (1e-4, 60.0), "control period (zero-order hold)")


@dataclass(frozen=True, slots=True)
class LqrWeightsParams:
    """[lqr]: Q = diag(q_e, q_psi, q_r), R (Sec. 3.4)."""

    q_e_1pm2: float = param(0.018**2, "1/m^2", (0.0, 1e6), "Q weight on e")
    q_psi: float = param(3.5**2, "1/rad^2", (0.0, 1e6), "Q weight on psi_tilde")
    q_r_s2: float = param(0.0, "s^2/rad^2", (0.0, 1e6), "Q weight on r")
    r_weight: float = param(1.0, "1/rad^2", (1e-12, 1e6), "R weight on delta")


@dataclass(frozen=True, slots=True)
class ScheduleTableParams:
    """[schedule]: which gain sets Sec. 3.6's scheduling switches between, and where."""

    far: str = param("set1", "-", None, "gain set used while |e| > switch_e (gain set 1)")
    near: str = param("set2", "-", None, "gain set used otherwise (gain set 2)")
    switch_e_m: float = param(20.0, "m", (0.0, 1e5), "switching cross-track error")
    hysteresis_m: float = param(0.0, "m", (0.0, 1e4), "no-switch band (0: the seed's rule)")


@dataclass(frozen=True)
class Profile:
    """A parsed profile; build followers' Params from it."""

    source: str
    follower: FollowerTableParams
    design: DesignModelParams
    rudder: RudderLimitParams
    gains: dict[str, FdbsGainParams]
    lqr: LqrWeightsParams | None
    backstepping: BackSteppingGainParams | None
    schedule: ScheduleTableParams | None
    integral: IntegralParams

    def gain_set(self, name: str) -> FdbsGainParams:
        if name not in self.gains:
            raise ConfigError(self.source, f"gains.{name}", None,
                              f"no such gain set (have: {', '.join(sorted(self.gains))})")
        return self.gains[name]

    def fdbs(self, gains: str, *, linearised: bool = False, name: str | None = None
             ) -> FdbsParams:
        label = name or (f"{gains}-linearised" if linearised else gains)
        try:
            return FdbsParams(label, self.follower.period_s, linearised, self.gain_set(gains),
                              self.design, self.rudder, self.integral)
        except ValueError as exc:
            if isinstance(exc, ConfigError):
                raise
            raise ConfigError(self.source, f"gains.{gains}", None, str(exc)) from None

    def scheduled(self, name: str = "scheduled") -> GainScheduleParams:
        s = self.schedule
        if s is None:
            raise ConfigError(self.source, "schedule", None, "missing table")
        try:
            return GainScheduleParams(name, self.follower.period_s, s.switch_e_m,
                                      s.hysteresis_m, self.gain_set(s.far),
                                      self.gain_set(s.near), self.design, self.rudder,
                                      self.integral)
        except ValueError as exc:
            if isinstance(exc, ConfigError):
                raise
            raise ConfigError(self.source, "schedule", None, str(exc)) from None

    def lqr_params(self, name: str = "lqr") -> LqrParams:
        w = self.lqr
        if w is None:
            raise ConfigError(self.source, "lqr", None, "missing table")
        return LqrParams(name, self.follower.period_s, w.q_e_1pm2, w.q_psi, w.q_r_s2,
                         w.r_weight, self.design, self.rudder)

    def backstepping_params(self, name: str = "backstepping") -> BackSteppingParams:
        if self.backstepping is None:
            raise ConfigError(self.source, "backstepping", None, "missing table")
        return BackSteppingParams(name, self.follower.period_s, self.backstepping,
                                  self.design, self.rudder)


def _table(data: dict[str, Any], src: str, key: str, cls: type, required: bool) -> Any:
    if key not in data:
        if required:
            raise ConfigError(src, key, None, "missing table")
        return None
    return from_mapping(cls, data[key], src, key + ".")


def load_profile(path: str | Path) -> Profile:
    """Read a follower profile strictly."""
    src = str(path)
    data = read_toml(path)
    unknown = sorted(set(data) - set(_TABLES))
    if unknown:
        raise ConfigError(src, unknown[0], data[unknown[0]],
                          f"unknown table (known: {', '.join(_TABLES)})")
    gains_raw = data.get("gains")
    if not isinstance(gains_raw, dict) or not gains_raw:
        raise ConfigError(src, "gains", gains_raw, "needs at least one [gains.NAME] table")
    gains = {k: from_mapping(FdbsGainParams, v, src, f"gains.{k}.") for k, v in gains_raw.items()}
    integral = _table(data, src, "integral", IntegralParams, False) or IntegralParams()
    profile = Profile(src, _table(data, src, "follower", FollowerTableParams, True),
                      _table(data, src, "design", DesignModelParams, True),
                      _table(data, src, "rudder", RudderLimitParams, True), gains,
                      _table(data, src, "lqr", LqrWeightsParams, False),
                      _table(data, src, "backstepping", BackSteppingGainParams, False),
                      _table(data, src, "schedule", ScheduleTableParams, False), integral)
    for name in gains:  # every gain set must meet c2 > c1 u at the design speed
        profile.fdbs(name)
    if profile.schedule is not None:
        profile.scheduled()
    return profile
