"""Onboard parameters: loop timing, inner loops, setpoints, manual mapping, failsafes,
estimator, real-time setup, mission (values in ``config/onboard.toml``).

Inner-loop gains are declared in the units the seed's gains act on (Sec. 2.4: rudder
(Kp, Ki) = (3, 5), propeller (0.05, 1.0)): rudder-angle error in degrees and propeller-speed
error in rpm, output in volts at the motor terminals. The PI itself runs in SI (rad); the
conversion happens once, when the loop is built.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from hal.params import ConfigError, load_toml, param

__all__ = ["DEFAULT_ONBOARD_CONFIG", "EstimatorParams", "FailsafeParams", "LoopParams",
           "ManualParams", "MissionParams", "OnboardParams", "OutputParams", "PropLoopParams",
           "RtParams", "RudderLoopParams", "SetpointParams", "load_mission",
           "load_onboard_params"]

DEFAULT_ONBOARD_CONFIG = Path(__file__).resolve().parents[1] / "config" / "onboard.toml"
_DEG = math.radians(1.0)


@dataclass(frozen=True, slots=True)
class LoopParams:
    """The task table's clock and telemetry sizes."""

    tick_s: float = param(0.001, "s", (1e-4, 0.02), "inner-loop period (Sec. 2.4: 1 ms)")
    spin_s: float = param(2e-4, "s", (0.0, 0.005),
                          "busy-wait before each deadline (sleep-then-spin wake-up)")
    telemetry_slots: int = param(16384, "records", (256, 1 << 22),
                                 "telemetry ring size (16 s at 1 kHz before overflow)")
    log_flush_ticks: int = param(100, "ticks", (1, 100000),
                                 "lock-step: write the log every this many ticks")
    fsync_interval_s: float = param(0.5, "s", (0.0, 60.0),
                                    "fsync the log at most this often (0: every batch)")


@dataclass(frozen=True, slots=True)
class RudderLoopParams:
    """Rudder servo PI (Sec. 2.4 K_rudder), one per rudder."""

    kp_v_per_deg: float = param(3.0, "V/deg", (0.0, 100.0), "proportional gain (seed: 3)")
    ki_v_per_deg_s: float = param(5.0, "V/(deg s)", (0.0, 1000.0), "integral gain (seed: 5)")
    v_max: float = param(12.0, "V", (0.1, 48.0), "output limit +/- v_max")
    integral_limit_v: float = param(3.0, "V", (0.0, 48.0),
                                    "integrator clamp (limits stall current at a stop)")

    @property
    def kp_v_per_rad(self) -> float:
        return self.kp_v_per_deg / _DEG

    @property
    def ki_v_per_rad_s(self) -> float:
        return self.ki_v_per_deg_s / _DEG


@dataclass(frozen=True, slots=True)
class PropLoopParams:
    """Propeller speed PI (Sec. 2.4 K_prop), one per propeller."""

    kp_v_per_rpm: float = param(0.05, "V/rpm", (0.0, 10.0), "proportional gain (seed: 0.05)")
    ki_v_per_rpm_s: float = param(1.0, "V/(rpm s)", (0.0, 100.0), "integral gain (seed: 1.0)")
    v_min: float = param(0.0, "V", (-48.0, 0.0), "lowest output (0: no reverse)")
    v_max: float = param(12.0, "V", (0.1, 48.0), "highest output")
    integral_limit_v: float = param(12.0, "V", (0.0, 48.0), "integrator clamp")


@dataclass(frozen=True, slots=True)
class SetpointParams:
    """Limits on the setpoints the inner loops follow (all modes; bumpless transfer)."""

    rudder_limit_rad: float = param(30.0 * _DEG, "rad", (1.0 * _DEG, 45.0 * _DEG),
                                    "rudder setpoint limit (seed: +/-30 deg)", edge="deg")
    rudder_slew_radps: float = param(60.0 * _DEG, "rad/s", (1.0 * _DEG, 1000.0 * _DEG),
                                     "rudder setpoint rate limit", edge="deg")
    prop_max_rpm: float = param(1600.0, "rpm", (10.0, 6000.0), "propeller setpoint limit")
    prop_slew_rpmps: float = param(1000.0, "rpm/s", (1.0, 1e5), "propeller setpoint rate")


@dataclass(frozen=True, slots=True)
class OutputParams:
    """The output sanitiser: the last step before the HAL."""

    rudder_v_max: float = param(12.0, "V", (0.1, 48.0), "rudder motor command +/- limit")
    prop_v_min: float = param(0.0, "V", (-48.0, 0.0), "propeller motor command lower limit")
    prop_v_max: float = param(12.0, "V", (0.1, 48.0), "propeller motor command upper limit")
    slew_vps: float = param(5000.0, "V/s", (1.0, 1e6), "motor command rate limit")


@dataclass(frozen=True, slots=True)
class ManualParams:
    """How the operator's sticks map to setpoints in MANUAL."""

    rudder_max_rad: float = param(30.0 * _DEG, "rad", (1.0 * _DEG, 45.0 * _DEG),
                                  "rudder setpoint at full stick", edge="deg")
    prop_max_rpm: float = param(1500.0, "rpm", (10.0, 6000.0), "propeller setpoint at full")
    deadband: float = param(0.02, "-", (0.0, 0.5), "stick deadband around centre")


@dataclass(frozen=True, slots=True)
class FailsafeParams:
    """Thresholds of every failsafe (docs/onboard.md, "Failsafes")."""

    fix_stale_s: float = param(0.25, "s", (0.01, 10.0), "fix older than this: HOLD (AUTO)")
    fix_lost_s: float = param(3.0, "s", (0.05, 60.0),
                              "fix older than this: the operator must re-arm AUTO")
    fix_recover_s: float = param(1.0, "s", (0.0, 60.0),
                                 "fresh fixes for this long before AUTO resumes")
    rf_stale_s: float = param(0.5, "s", (0.01, 10.0), "carriage speed older: HOLD (AUTO)")
    rf_lost_s: float = param(3.0, "s", (0.05, 60.0), "carriage link down this long: re-arm")
    rf_recover_s: float = param(1.0, "s", (0.0, 60.0), "link back this long: AUTO resumes")
    operator_stale_s: float = param(0.5, "s", (0.01, 10.0),
                                    "no operator frame for this long: HOLD (any mode)")
    frozen_check_max_rad: float = param(29.0 * _DEG, "rad", (1.0 * _DEG, 60.0 * _DEG),
                                        "frozen-encoder check off beyond this angle (a "
                                        "rudder held at its stop does not move)", edge="deg")
    encoder_range_rad: float = param(33.0 * _DEG, "rad", (1.0 * _DEG, 90.0 * _DEG),
                                     "encoder reading beyond this is impossible: fault",
                                     edge="deg")
    encoder_bad_ticks: int = param(3, "ticks", (1, 1000),
                                   "consecutive bad readings (range/non-finite) for a fault")
    encoder_frozen_s: float = param(0.25, "s", (0.01, 10.0),
                                    "driven but no count change for this long: fault")
    encoder_frozen_v: float = param(2.0, "V", (0.1, 48.0), "'driven' means |V| >= this")
    tach_max_rpm: float = param(3000.0, "rpm", (10.0, 1e5), "tachometer beyond this: fault")
    watchdog_late_s: float = param(0.02, "s", (0.001, 1.0),
                                   "a tick this late (loop stalled): HOLD, re-arm")
    watchdog_missed_per_s: int = param(100, "ticks/s", (1, 100000),
                                       "more missed ticks than this in one second (the "
                                       "loop cannot keep up): HOLD, re-arm")
    follower_timeout_s: float = param(0.5, "s", (0.001, 10.0),
                                      "no follower result for this long: HOLD, re-arm")


@dataclass(frozen=True, slots=True)
class EstimatorParams:
    """Alpha-beta filters on the camera fixes; prediction over the fix latency."""

    position_alpha: float = param(0.5, "-", (0.01, 1.0), "position alpha")
    position_beta: float = param(0.1, "-", (0.0, 2.0), "position beta (velocity)")
    heading_alpha: float = param(0.5, "-", (0.01, 1.0), "heading alpha")
    heading_beta: float = param(0.1, "-", (0.0, 2.0), "heading beta (yaw rate)")
    predict_latency: bool = param(True, "-", None, "propagate the estimate over the fix age")


@dataclass(frozen=True, slots=True)
class RtParams:
    """Real-time process setup on the boat (warnings, never errors, where not permitted)."""

    sched_fifo: bool = param(True, "-", None, "request SCHED_FIFO for the loop process")
    priority: int = param(80, "-", (1, 99), "SCHED_FIFO priority")
    cpu: int = param(-1, "-", (-1, 1023), "pin the loop to this CPU (-1: no pinning)")
    mlockall: bool = param(True, "-", None, "lock all pages in RAM (no page faults)")
    gc_freeze: bool = param(True, "-", None, "gc.collect() + gc.freeze() after set-up")


@dataclass(frozen=True, slots=True)
class MissionParams:
    """The path and the AUTO propeller speed (the host will send these later)."""

    path: Literal["line", "waypoints"] = param("line", "-", None, "path kind")
    line_x0_m: float = param(0.0, "m", (-1e4, 1e4), "line: a point on the line (north)")
    line_y0_m: float = param(0.0, "m", (-1e4, 1e4), "line: a point on the line (east)")
    line_chi_rad: float = param(0.0, "rad", (-math.pi, math.pi), "line direction",
                                edge="deg")
    waypoints_m: tuple[tuple[float, float], ...] = param(
        ((0.0, 0.0), (80.0, 0.0)), "m", None, "way-points [[x, y], ...] (NED)")
    acceptance_radius_m: float = param(2.0, "m", (0.0, 100.0),
                                       "way-point switching circle of acceptance")
    auto_prop_rpm: float = param(1047.0, "rpm", (0.0, 6000.0),
                                 "propeller speed in AUTO (1.0 m/s trim, docs/model_boat.md)")


@dataclass(frozen=True, slots=True)
class OnboardParams:
    """Everything the onboard loop needs except the follower's own parameters."""

    hal_backend: str = param("sim", "-", None, "HAL backend name (hal.registry)")
    follower: str = param("fdbs", "-", None, "path follower name (firmware_py.main)")
    follower_runner: Literal["auto", "inline", "process"] = param(
        "auto", "-", None, "auto: inline in lock-step, own process in real time")
    loop: LoopParams = field(default_factory=LoopParams)
    rudder: RudderLoopParams = field(default_factory=RudderLoopParams)
    prop: PropLoopParams = field(default_factory=PropLoopParams)
    setpoint: SetpointParams = field(default_factory=SetpointParams)
    output: OutputParams = field(default_factory=OutputParams)
    manual: ManualParams = field(default_factory=ManualParams)
    failsafe: FailsafeParams = field(default_factory=FailsafeParams)
    estimator: EstimatorParams = field(default_factory=EstimatorParams)
    rt: RtParams = field(default_factory=RtParams)

    def __post_init__(self) -> None:
        f = self.failsafe
        if not f.fix_stale_s < f.fix_lost_s:
            raise ValueError(f"failsafe.fix_stale_s ({f.fix_stale_s}) must be below "
                             f"failsafe.fix_lost_s ({f.fix_lost_s})")
        if not f.rf_stale_s < f.rf_lost_s:
            raise ValueError(f"failsafe.rf_stale_s ({f.rf_stale_s}) must be below "
                             f"failsafe.rf_lost_s ({f.rf_lost_s})")
        if self.loop.spin_s >= self.loop.tick_s:
            raise ValueError(f"loop.spin_s ({self.loop.spin_s}) must be below loop.tick_s "
                             f"({self.loop.tick_s})")
        self._check_pi_within_sanitiser()

    def _check_pi_within_sanitiser(self) -> None:
        """The PI output limits must sit inside the sanitiser's: the sanitiser does not feed
        back to the PI, so a tighter sanitiser would let the integrators wind up."""
        o, r, q = self.output, self.rudder, self.prop
        for name, pi_v, out_v, ok in (
                ("rudder.v_max", r.v_max, o.rudder_v_max, r.v_max <= o.rudder_v_max),
                ("prop.v_max", q.v_max, o.prop_v_max, q.v_max <= o.prop_v_max),
                ("prop.v_min", q.v_min, o.prop_v_min, q.v_min >= o.prop_v_min)):
            if not ok:
                raise ValueError(f"{name} ({pi_v} V) lies outside the output sanitiser's "
                                 f"limit ({out_v} V): the PI would wind up against it")


def load_onboard_params(path: str | Path = DEFAULT_ONBOARD_CONFIG) -> OnboardParams:
    """``[onboard]`` of ``path``, strictly."""
    return load_toml(OnboardParams, path, "onboard")


def load_mission(path: str | Path = DEFAULT_ONBOARD_CONFIG) -> MissionParams:
    """``[mission]`` of ``path``, strictly; way-points need at least two points."""
    mission = load_toml(MissionParams, path, "mission")
    if mission.path == "waypoints" and len(mission.waypoints_m) < 2:
        raise ConfigError(str(path), "mission.waypoints_m", mission.waypoints_m,
                          "a way-point path needs at least two points")
    return mission
