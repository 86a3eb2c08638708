"""``SimHal``: the simulated model boat behind the same HAL as the real one (DESIGN.md #1, #2).

It takes the same actuator commands as the motor drivers (terminal volts), runs the servo and
propeller motors at 1 ms (exact ZOH), the hull plant of ``sim_bridge.model_boat`` at
``hull_steps_per_motor`` ms (RK4, inputs held), and returns sensor frames at the hardware's
rates with noise, latency and dropouts. The plant is advanced lazily to ``clock.now()`` on
every call, so the same code serves both clocks: lock-step (simulated time, advanced by the
loop's ``sleep_until``; deterministic for a seed) and wall clock (real-time SIL).

Ground truth is a separate channel (``truth()``, ``truth_trace()``) that only tests and tools
read; the onboard code sees ``Hal`` and nothing else.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hal.base import Hal, HalClosedError
from hal.clock import Clock, MonotonicClock
from hal.types import ActuatorCmd, ActuatorLimits, Mode, SensorFrame
from sim_bridge.boat.motors import PropDrive, RudderServo
from sim_bridge.boat.params import DEFAULT_SIM_CONFIG, SimBoatParams, load_sim_params
from sim_bridge.boat.sensors import CarriageLink, FixSource, in_windows
from sim_bridge.boat.truth import TruthRecorder, TruthSample, TruthTrace
from sim_bridge.boat.world import NAN_SENTINEL_DEG, FaultParams, WorldScript
from sim_bridge.model_boat.params import DEFAULT_CONFIG as HULL_CONFIG
from sim_bridge.model_boat.params import ModelBoatParams, load_model_boat_params
from sim_bridge.model_boat.simulator import ModelBoatSimulator, initial_state

__all__ = ["LockstepClock", "SimHal", "TruthSample", "TruthTrace"]


class LockstepClock:
    """Simulated time: ``sleep_until`` jumps to the deadline at once."""

    realtime = False

    def __init__(self) -> None:
        self.t = 0.0

    def now(self) -> float:
        return self.t

    def sleep_until(self, t_s: float) -> float:
        if t_s > self.t:
            self.t = t_s
        return self.t


@dataclass(frozen=True, slots=True)
class _EncoderEvent:
    t_s: float
    index: int        # 0 port, 1 starboard
    fault: FaultParams
    start: bool       # True: inject, False: heal


class SimHal(Hal):
    """The ``sim`` backend."""

    name = "sim"

    @classmethod
    def open(cls, *, config: str | Path | SimBoatParams = DEFAULT_SIM_CONFIG,
             hull: str | Path | ModelBoatParams = HULL_CONFIG,
             world: WorldScript | None = None, realtime: bool = False,
             spin_s: float = 2e-4) -> SimHal:
        """Build from config files (or params); ``realtime`` picks the wall clock."""
        params = config if isinstance(config, SimBoatParams) else load_sim_params(config)
        hull_p = hull if isinstance(hull, ModelBoatParams) else load_model_boat_params(hull)
        clock: Clock = MonotonicClock(spin_s) if realtime else LockstepClock()
        return cls(params, hull_p, world or WorldScript(), clock)

    def __init__(self, params: SimBoatParams, hull: ModelBoatParams, world: WorldScript,
                 clock: Clock) -> None:
        tp = params.timing
        self.params, self.world, self._clock = params, world, clock
        self.limits = ActuatorLimits(tp.supply_v, -tp.supply_v, tp.supply_v)
        self.command_timeout_s = tp.command_timeout_s
        self._dt, self._hull_every, self._vmax = tp.motor_dt_s, tp.hull_steps_per_motor, \
            tp.supply_v
        rng = [random.Random(world.seed * 7919 + k) for k in range(4)]
        self._rudders = (RudderServo(params.rudder, self._dt),
                         RudderServo(params.rudder, self._dt))
        self._props = (PropDrive(params.prop, self._dt, rng[0]),
                       PropDrive(params.prop, self._dt, rng[1]))
        s = world.start
        self._hull = ModelBoatSimulator(
            hull, initial_state(s.u_mps, x_m=s.x_m, y_m=s.y_m, psi_rad=s.psi_rad),
            self._dt * self._hull_every)
        for prop in self._props:
            prop.set_rpm(s.prop_rpm)
        self._camera = FixSource(params.camera, rng[2], world.outages("camera_outage"))
        self._carriage = CarriageLink(params.carriage, rng[3], s.u_mps * math.cos(s.psi_rad),
                                      world.outages("rf_outage"))
        self._op_period = 1.0 / params.operator.rate_hz
        self._op_outages = world.outages("operator_outage")
        self._op_k = -1
        self._op_rx_t = -math.inf
        self._enc_events = sorted(self._encoder_events(world), key=lambda e: e.t_s)
        self._volts = [0.0, 0.0, 0.0, 0.0]
        self._last_cmd_t = 0.0
        self._steps = 0
        self._truth = TruthRecorder(params.timing.truth_rate_hz)
        self._frame = SensorFrame()
        self._closed = False
        self._record_truth(0.0)

    @staticmethod
    def _encoder_events(world: WorldScript) -> list[_EncoderEvent]:
        events = []
        for f in world.faults:
            if f.kind.startswith("encoder"):
                idx = 0 if f.channel == "port" else 1
                events.append(_EncoderEvent(f.t_s, idx, f, True))
                if math.isfinite(f.t_end_s):
                    events.append(_EncoderEvent(f.t_end_s, idx, f, False))
        return events

    @property
    def clock(self) -> Clock:
        return self._clock

    # -- the plant ----------------------------------------------------------------------
    def _advance(self, t_s: float) -> None:
        target = int(t_s / self._dt + 1e-6)
        while self._steps < target:
            self._step_once()

    def _step_once(self) -> None:
        dt, k = self._dt, self._steps
        t = k * dt
        volts = self._volts
        if t - self._last_cmd_t > self.command_timeout_s:  # driver watchdog
            volts[0] = volts[1] = volts[2] = volts[3] = 0.0
        rp, rs = self._rudders
        pp, ps = self._props
        rp.step(volts[0])
        rs.step(volts[1])
        pp.step(volts[2])
        ps.step(volts[3])
        hull = self._hull
        if k % self._hull_every == 0:
            hull.step(rp.angle_rad, rs.angle_rad, pp.rpm, ps.rpm)
        x = hull.x
        u, v, psi = x[0], x[1], x[5]
        self._carriage.follow(u * math.cos(psi) - v * math.sin(psi), dt)
        self._steps = k + 1
        t_new = (k + 1) * dt
        cam, car = self._camera, self._carriage
        if cam.due(t_new):
            cam.capture_pose(x[3], x[4], psi)
        cam.deliver(t_new)
        if car.due(t_new):
            car.capture_speed()
        car.deliver(t_new)
        while self._enc_events and self._enc_events[0].t_s <= t_new + 1e-12:
            self._apply_encoder_event(self._enc_events.pop(0))
        if self._truth.due(t_new):
            self._record_truth(t_new)

    def _apply_encoder_event(self, ev: _EncoderEvent) -> None:
        servo = self._rudders[ev.index]
        if not ev.start:
            servo.heal()
        elif ev.fault.kind == "encoder_freeze":
            servo.freeze()
        else:
            deg = math.degrees(ev.fault.value_rad)
            servo.force(math.nan if abs(deg) >= NAN_SENTINEL_DEG * 0.999 else ev.fault.value_rad)

    def _record_truth(self, t_s: float) -> None:
        x = self._hull.x
        rp, rs = self._rudders
        pp, ps = self._props
        self._truth.record(t_s, x[3], x[4], x[5], x[0], x[1], x[2], rp.angle_rad,
                           rs.angle_rad, pp.rpm, ps.rpm, self._carriage.speed_mps)

    # -- the HAL ------------------------------------------------------------------------
    def _check_open(self) -> None:
        if self._closed:
            raise HalClosedError("sim HAL is closed")

    def read_sensors(self) -> SensorFrame:
        self._check_open()
        t = self._clock.now()
        self._advance(t)
        f = self._frame
        f.t_s = t
        cam = self._camera
        if cam.seq:
            f.fix_x_m, f.fix_y_m, f.fix_psi_rad = cam.value
            f.fix_age_s = cam.age_s(t)
            f.fix_valid = True
            f.fix_seq = cam.seq
        car = self._carriage
        if car.seq:
            f.carriage_u_mps = car.value[0]
            f.carriage_age_s = car.age_s(t)
            f.carriage_valid = True
            f.carriage_seq = car.seq
        f.rf_link_ok = car.link_ok(t)
        rp, rs = self._rudders
        f.rudder_port_rad = a = rp.encoder_rad()
        f.rudder_port_valid = a == a
        f.rudder_stbd_rad = a = rs.encoder_rad()
        f.rudder_stbd_valid = a == a
        pp, ps = self._props
        f.prop_port_rpm = pp.tach_rpm()
        f.prop_stbd_rpm = ps.tach_rpm()
        f.prop_port_valid = f.prop_stbd_valid = True
        self._read_operator(f, t)
        return f

    def _read_operator(self, f: SensorFrame, t: float) -> None:
        k = int(t / self._op_period + 1e-9)
        if k != self._op_k:
            self._op_k = k
            t_frame = k * self._op_period
            if not in_windows(t_frame, self._op_outages):
                step = self.world.operator_at(t_frame)
                f.op_switch = int(Mode[step.switch])
                f.op_rudder, f.op_throttle = step.rudder, step.throttle
                f.op_valid = True
                self._op_rx_t = t_frame
        f.op_age_s = t - self._op_rx_t
        f.op_link_ok = not in_windows(t, self._op_outages)

    def write_actuators(self, cmd: ActuatorCmd) -> None:
        self._check_open()
        t = self._clock.now()
        self._advance(t)  # the old command acted until now (wall clock); no-op in lock-step
        vmax, volts = self._vmax, self._volts
        for i, v in enumerate((cmd.rudder_port_v, cmd.rudder_stbd_v, cmd.prop_port_v,
                               cmd.prop_stbd_v)):
            volts[i] = 0.0 if v != v or v in (math.inf, -math.inf) else \
                (vmax if v > vmax else (-vmax if v < -vmax else v))
        self._last_cmd_t = t

    def close(self) -> None:
        self._closed = True

    # -- the truth channel (tests and tools only) ---------------------------------------
    def truth(self) -> TruthSample:
        """The true state now (allocates; not for the 1 kHz path)."""
        x = self._hull.x
        rp, rs = self._rudders
        pp, ps = self._props
        return TruthSample(self._steps * self._dt, x[3], x[4], x[5], x[0], x[1], x[2],
                           rp.angle_rad, rs.angle_rad, pp.rpm, ps.rpm,
                           self._carriage.speed_mps, tuple(self._volts),
                           (rp.motor.current_a, rs.motor.current_a, pp.motor.current_a,
                            ps.motor.current_a))

    def truth_trace(self) -> TruthTrace:
        """Everything recorded at ``truth_rate_hz`` so far, as numpy arrays."""
        return self._truth.trace()

    def applied_volts(self) -> np.ndarray:
        """What the drivers apply now (after clamping and their watchdog)."""
        return np.array(self._volts)
