"""The onboard real-time loop: read -> compute -> sanitise -> write, as a task table.

Tasks (``OnboardLoop.tasks``; period in ticks of ``loop.tick_s`` = 1 ms):

    sense      1 kHz   read the HAL, sanitise inputs, update the pose estimate on new fixes
    modes      1 kHz   failsafe monitor, mode manager, events for every edge
    follower   its own path errors; path follower (inline, or posted to its process)
    inner      1 kHz   follower result, setpoint shaping, 4 PI loops, output sanitiser, write
    telemetry  1 kHz   one sample record into the ring
    log        100 ms  lock-step only: drain the ring into the log file

Nothing on the 1 kHz path allocates Python objects: state lives in slotted objects and floats,
the sample is packed straight into a preallocated ring. Events (mode changes, failsafes) are
rare and may allocate.
"""

from __future__ import annotations

import math
from time import perf_counter

from firmware_py.config import OnboardParams
from firmware_py.control.base import FollowerInput
from firmware_py.control.pi import PiLoop
from firmware_py.estimator import PoseEstimator
from firmware_py.events import EventLog
from firmware_py.failsafes import (
    CONTROLLER,
    ENC_PORT,
    ENC_STBD,
    NONFINITE,
    TACH_PORT,
    TACH_STBD,
    FailsafeMonitor,
)
from firmware_py.follower_runner import FollowerRunner, InlineRunner
from firmware_py.guidance.base import Path
from firmware_py.modes import ModeManager
from firmware_py.setpoints import OutputSanitiser, SetpointShaper
from firmware_py.tasks import LatenessHistogram, Task, TaskTable
from firmware_py.telemetry.record import KIND_SAMPLE, SAMPLE
from firmware_py.telemetry.sink import TelemetrySink
from hal.base import Hal
from hal.types import ActuatorCmd, Mode, SensorFrame

__all__ = ["OnboardLoop"]

_MANUAL, _AUTO, _HOLD = int(Mode.MANUAL), int(Mode.AUTO), int(Mode.HOLD)
_NAN = math.nan
_INF = math.inf


class OnboardLoop:
    """Composes HAL, path, follower runner and telemetry; ``run_ticks(n)`` runs ``n`` ticks."""

    def __init__(self, hal: Hal, params: OnboardParams, path: Path | None,
                 runner: FollowerRunner, sink: TelemetrySink, auto_prop_rpm: float) -> None:
        p, tick = params, params.loop.tick_s
        self.hal, self.p, self.path, self.runner, self.sink = hal, p, path, runner, sink
        self.clock, self.tick_s, self.auto_prop_rpm = hal.clock, tick, auto_prop_rpm
        self.monitor = FailsafeMonitor(p.failsafe)
        self._reported_active = self.monitor.active
        self.modes = ModeManager()
        self.est = PoseEstimator(p.estimator)
        self.shaper = SetpointShaper(p.setpoint, tick)
        self.sanitiser = OutputSanitiser(p.output, tick)
        r, q = p.rudder, p.prop
        self.pi = (PiLoop(r.kp_v_per_rad, r.ki_v_per_rad_s, tick, -r.v_max, r.v_max,
                          r.integral_limit_v),
                   PiLoop(r.kp_v_per_rad, r.ki_v_per_rad_s, tick, -r.v_max, r.v_max,
                          r.integral_limit_v),
                   PiLoop(q.kp_v_per_rpm, q.ki_v_per_rpm_s, tick, q.v_min, q.v_max,
                          q.integral_limit_v),
                   PiLoop(q.kp_v_per_rpm, q.ki_v_per_rpm_s, tick, q.v_min, q.v_max,
                          q.integral_limit_v))
        self.cmd = ActuatorCmd()
        self.hist = LatenessHistogram()
        self.events = EventLog(sink)
        self._init_state()
        ratio = runner.period_s / tick
        every = round(ratio)
        if every < 1 or abs(ratio - every) > 1e-6:
            raise ValueError(f"follower period {runner.period_s} s must be a whole multiple "
                             f"of the tick {tick} s")
        timeout = p.failsafe.follower_timeout_s
        if timeout <= 2.0 * runner.period_s:  # one late result must not trip the failsafe
            raise ValueError(f"onboard.failsafe.follower_timeout_s = {timeout} s must exceed "
                             f"twice the period of follower '{runner.name}' "
                             f"({runner.period_s} s)")
        inline = isinstance(runner, InlineRunner)
        tasks = [Task("sense", self._sense, 1, 0, 150e-6),
                 Task("modes", self._modes, 1, 0, 60e-6),
                 Task("follower", self._follower, every, 0, 600e-6 if inline else 200e-6),
                 Task("inner", self._inner, 1, 0, 120e-6),
                 Task("telemetry", self._telemetry, 1, 0, 60e-6)]
        if sink.writer is None:
            n = p.loop.log_flush_ticks
            tasks.append(Task("log", sink.flush, n, n - 1, 5e-3))
        self.tasks = TaskTable(tasks)

    def _init_state(self) -> None:
        self.frame = SensorFrame()
        self.k = self.ticks = self.overruns = self.missed_ticks = self.bad_inputs = 0
        self.steps = 1
        self.mode, self.switch = _MANUAL, _MANUAL
        self.lateness = self.exec_s = 0.0
        self._t0 = _NAN
        self._stop = False
        self._fix_seq = self._car_seq = 0
        self._fix_t = self._car_t = -_INF
        self.fix_age = self.car_age = _INF
        self.car_u = _NAN
        self.rud_p = self.rud_s = self.tach_p = self.tach_s = 0.0
        self.raw_rud_p = self.raw_rud_s = self.raw_tach_p = self.raw_tach_s = _NAN
        self.op_rudder = self.op_throttle = 0.0
        self.u = self.v = self.r = _NAN
        self.e = self.psi_tilde = self.s = _NAN
        self.path_finished = False
        self.follower_delta = self.follower_n = _NAN
        self._follower_t = 0.0
        self.disabled = 0

    # -- scheduling ---------------------------------------------------------------------
    def start(self, lead_s: float = 0.0) -> None:
        """Fix the tick grid: tick k is due at ``t0 + k tick``."""
        self._t0 = self.clock.now() + lead_s
        self.k = 0

    def stop(self) -> None:
        """Ask ``run_ticks`` to return after the current tick (signal handlers)."""
        self._stop = True

    @property
    def stopped(self) -> bool:
        return self._stop

    def run_ticks(self, n: int) -> int:
        """Run ``n`` ticks (fewer after ``stop()``); returns the ticks run."""
        if self._t0 != self._t0:
            self.start(0.002 if self.clock.realtime else 0.0)
        clock, tick, table, hist = self.clock, self.tick_s, self.tasks, self.hist
        t0, done = self._t0, 0
        for _ in range(n):
            if self._stop:
                break
            k = self.k
            deadline = t0 + k * tick
            wake = clock.sleep_until(deadline)
            late = wake - deadline
            steps = 1
            if late >= tick:  # the loop stalled: skip to the current tick, count the gap
                skipped = int(late / tick)
                self.missed_ticks += skipped
                k += skipped
                steps += skipped
            self.lateness, self.steps, self.k = late, steps, k
            hist.add(late)
            c0 = perf_counter()
            table.run_tick(k)
            self.exec_s = perf_counter() - c0  # CPU time of the tick, in lock-step too
            end = clock.now()
            if end > t0 + (k + 1) * tick:
                self.overruns += 1
            self.k = k + 1
            self.ticks += 1
            done += 1
        return done

    # -- tasks ------------------------------------------------------------------------------
    def _sense(self) -> None:
        f = self.hal.read_sensors()
        self.frame = f
        t = f.t_s
        if f.fix_seq != self._fix_seq:
            self._fix_seq = f.fix_seq
            x, y, psi, age = f.fix_x_m, f.fix_y_m, f.fix_psi_rad, f.fix_age_s
            if f.fix_valid and x - x == 0.0 and y - y == 0.0 and psi - psi == 0.0 \
                    and 0.0 <= age < 10.0:
                self._fix_t = t - age
                self.est.update(self._fix_t, x, y, psi)
            else:
                self.bad_inputs += 1
        self.fix_age = t - self._fix_t
        if f.carriage_seq != self._car_seq:
            self._car_seq = f.carriage_seq
            u, age = f.carriage_u_mps, f.carriage_age_s
            if f.carriage_valid and u - u == 0.0 and abs(u) < 5.0 and 0.0 <= age < 10.0:
                self.car_u, self._car_t = u, t - age
            else:
                self.bad_inputs += 1
        self.car_age = t - self._car_t
        # a reading the driver flags invalid counts as a bad one (NaN) towards the fault
        lim = self.p.failsafe.encoder_range_rad
        self.raw_rud_p = a = f.rudder_port_rad if f.rudder_port_valid else _NAN
        if a == a and -lim <= a <= lim:
            self.rud_p = a
        self.raw_rud_s = a = f.rudder_stbd_rad if f.rudder_stbd_valid else _NAN
        if a == a and -lim <= a <= lim:
            self.rud_s = a
        nmax = self.p.failsafe.tach_max_rpm
        self.raw_tach_p = a = f.prop_port_rpm if f.prop_port_valid else _NAN
        if a == a and -nmax <= a <= nmax:
            self.tach_p = a
        self.raw_tach_s = a = f.prop_stbd_rpm if f.prop_stbd_valid else _NAN
        if a == a and -nmax <= a <= nmax:
            self.tach_s = a
        self._operator(f)

    def _operator(self, f: SensorFrame) -> None:
        sw = f.op_switch
        self.switch = sw if sw in (_MANUAL, _AUTO, _HOLD) else _HOLD
        db = self.p.manual.deadband
        a = f.op_rudder
        a = 0.0 if a != a else (1.0 if a > 1.0 else (-1.0 if a < -1.0 else a))
        self.op_rudder = 0.0 if -db < a < db else a
        a = f.op_throttle
        a = 0.0 if a != a else (1.0 if a > 1.0 else (0.0 if a < 0.0 else a))
        self.op_throttle = 0.0 if a < db else a

    def _modes(self) -> None:
        f, mon = self.frame, self.monitor
        t = f.t_s
        # diff against what the events have seen, not mon.active: trips raised later in the
        # previous tick (controller, non-finite output) and re-arm clears are edges too
        prev_active, prev_mode = self._reported_active, self.mode
        active = mon.update(t, self.fix_age, self.car_age, f.rf_link_ok, f.op_age_s,
                            f.op_link_ok and f.op_valid, self.raw_rud_p, self.raw_rud_s,
                            self.cmd.rudder_port_v, self.cmd.rudder_stbd_v, self.raw_tach_p,
                            self.raw_tach_s, self.lateness, self.missed_ticks)
        path_ok = self.path is not None and not self.path_finished
        mode = self.modes.update(t, self.switch, active, path_ok, self.path_finished)
        if self.modes.rearmed:
            mon.rearm()
            active = mon.active
        self.mode = mode
        if mode != prev_mode and mode == _AUTO:
            self.runner.reset()
            self.follower_delta = self.follower_n = _NAN
            self._follower_t = t
        if active != prev_active or mode != prev_mode or self.events.pending(self.modes):
            self.events.record(self, t, prev_active, active, prev_mode)
        self._reported_active = active
        self.disabled = ((1 if active & ENC_PORT else 0) | (2 if active & ENC_STBD else 0)
                         | (4 if active & TACH_PORT else 0) | (8 if active & TACH_STBD else 0))

    def _follower(self) -> None:
        est, path = self.est, self.path
        t = self.frame.t_s
        if not est.initialised or path is None:
            return
        est.predict(t)
        pe = path.errors(est.x_now, est.y_now, est.psi_now)
        self.e, self.psi_tilde, self.s = pe.e_m, pe.psi_tilde_rad, pe.s_m
        self.path_finished = pe.finished
        fresh = self.car_age <= self.p.failsafe.rf_stale_s
        self.u = self.car_u if fresh else est.u_now
        self.v, self.r = est.v_now, est.r_now
        if self.mode != _AUTO:
            return
        dis = self.disabled
        n_ok = (0 if dis & 1 else 1) + (0 if dis & 2 else 1)
        delta = ((0.0 if dis & 1 else self.rud_p) + (0.0 if dis & 2 else self.rud_s)) / n_ok \
            if n_ok else 0.0
        self.runner.submit(FollowerInput(t, pe.e_m, pe.psi_tilde_rad, self.u, self.r, self.v,
                                         0.0, 0.0, pe.kappa_1pm, delta,
                                         0.5 * (self.tach_p + self.tach_s)))

    def _follower_result(self, t: float) -> None:
        runner = self.runner
        out = runner.poll()
        if out is not None:
            d = out.delta_c_rad
            if d == d and -10.0 < d < 10.0:
                self.follower_delta, self._follower_t = d, t
                n = out.n_c_rpm
                if n is not None and n == n:
                    self.follower_n = n
            else:
                self.monitor.trip(CONTROLLER, f"follower returned delta_c = {d!r}")
        if runner.error is not None:
            self.monitor.trip(CONTROLLER, f"follower {runner.name}: {runner.error}")
            runner.error = None
        if self.mode == _AUTO and t - self._follower_t > self.p.failsafe.follower_timeout_s:
            self.monitor.trip(CONTROLLER, f"no follower result for "
                                          f"{t - self._follower_t:.3f} s")

    def _inner(self) -> None:
        t, mode, sh = self.frame.t_s, self.mode, self.shaper
        self._follower_result(t)
        if mode == _AUTO:
            d = self.follower_delta
            rt = d if d == d else sh.rudder_sp
            n = self.follower_n
            pt = n if n == n else self.auto_prop_rpm
        elif mode == _MANUAL:
            m = self.p.manual
            rt, pt = self.op_rudder * m.rudder_max_rad, self.op_throttle * m.prop_max_rpm
        else:
            rt = pt = 0.0
        steps = self.steps
        sh.shape(rt, pt, steps)
        dt = self.tick_s * steps if steps > 1 else 0.0
        pi, dis, cmd = self.pi, self.disabled, self.cmd
        cmd.t_s = t
        cmd.rudder_port_v = self._channel(pi[0], dis & 1, sh.rudder_sp, self.rud_p, dt)
        cmd.rudder_stbd_v = self._channel(pi[1], dis & 2, sh.rudder_sp, self.rud_s, dt)
        cmd.prop_port_v = self._channel(pi[2], dis & 4, sh.prop_sp, self.tach_p, dt)
        cmd.prop_stbd_v = self._channel(pi[3], dis & 8, sh.prop_sp, self.tach_s, dt)
        if self.sanitiser.apply(cmd, dis, steps):
            self.monitor.trip(NONFINITE, "non-finite motor command replaced by 0 V")
        self.hal.write_actuators(cmd)

    @staticmethod
    def _channel(pi: PiLoop, off: int, sp: float, meas: float, dt: float) -> float:
        if off:
            pi.reset()
            return 0.0
        return pi.step(sp, meas, dt)

    def _telemetry(self) -> None:
        ring = self.sink.ring
        off = ring.next_payload_offset()
        if off < 0:
            return
        f, est, c, sh, sa = self.frame, self.est, self.cmd, self.shaper, self.sanitiser
        SAMPLE.pack_into(
            ring.buf, off, f.t_s, self.mode, self.switch, self.monitor.active,
            f.fix_x_m, f.fix_y_m, f.fix_psi_rad, self.fix_age, self.car_u, self.car_age,
            est.x_now, est.y_now, est.psi_now, self.u, self.v, self.r,
            self.e, self.psi_tilde, self.s, self.follower_delta, sh.rudder_sp, sh.prop_sp,
            self.rud_p, self.rud_s, self.tach_p, self.tach_s, self.op_rudder, self.op_throttle,
            c.rudder_port_v, c.rudder_stbd_v, c.prop_port_v, c.prop_stbd_v,
            self.lateness, self.exec_s, self.overruns, self.missed_ticks,
            sh.clamped + sh.nonfinite + sa.clamped + sa.nonfinite, self.runner.late,
            self.runner.level, self.runner.exec_s)
        ring.commit(off, KIND_SAMPLE, self.k)
