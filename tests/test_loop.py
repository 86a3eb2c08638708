"""The onboard loop's parts and its robustness: PI, shaping, sanitiser, task table, estimator,
bad data, failing followers, allocation-free ticks, the follower in its own process."""

import math
import random
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from firmware_py.config import load_onboard_params
from firmware_py.control.base import FollowerInput, FollowerOutput
from firmware_py.control.pi import PiLoop
from firmware_py.estimator import PoseEstimator
from firmware_py.failsafes import CONTROLLER, ENC_PORT, FIX_STALE
from firmware_py.main import open_onboard
from firmware_py.setpoints import OutputSanitiser, SetpointShaper
from firmware_py.tasks import LatenessHistogram, Task, TaskTable
from hal.types import ActuatorCmd
from sim_bridge.boat.world import OperatorStepParams, StartParams, WorldScript

P = load_onboard_params()
WORLD = WorldScript(1, StartParams(0.0, 1.0, 0.0, 1.0, 1047.0),
                    (OperatorStepParams(0.0, "MANUAL", 0.0, 0.698),
                     OperatorStepParams(2.0, "AUTO", 0.0, 0.698)))


def test_pi_anti_windup_and_integral_clamp():
    pi = PiLoop(10.0, 100.0, 0.001, -12.0, 12.0, 3.0)
    for _ in range(1000):  # large error: saturated, the integrator must not wind up
        assert pi.step(5.0, 0.0) == 12.0
    assert pi.integral == 0.0
    pi.reset()
    for _ in range(1000):  # small error below saturation: integral clamped at 3 V
        pi.step(0.1, 0.0)
    assert pi.integral == 3.0
    assert pi.step(-5.0, 0.0) == -12.0 and pi.integral == 3.0  # frozen while saturated
    pi.step(-0.1, 0.0)
    assert pi.integral == pytest.approx(2.99)  # linear again: integrates
    with pytest.raises(ValueError, match="PiLoop"):
        PiLoop(1.0, 1.0, 0.001, 1.0, -1.0, 1.0)


def test_setpoint_shaper_slews_clamps_and_holds_on_nan():
    sh = SetpointShaper(P.setpoint, 0.001)
    sh.shape(math.radians(20.0), 5000.0)
    assert sh.rudder_sp == pytest.approx(math.radians(0.06))  # 60 deg/s x 1 ms
    assert sh.prop_sp == pytest.approx(1.0)                    # 1000 rpm/s x 1 ms
    for _ in range(2000):
        sh.shape(math.radians(50.0), 5000.0)
    assert sh.rudder_sp == pytest.approx(math.radians(30.0)) and sh.prop_sp == 1600.0
    sh.shape(math.nan, math.inf)
    assert sh.rudder_sp == pytest.approx(math.radians(30.0)) and sh.nonfinite == 2


def test_output_sanitiser_is_the_last_word():
    san = OutputSanitiser(P.output, 0.001)
    cmd = ActuatorCmd(0.0, math.nan, 100.0, -5.0, 3.0)
    assert san.apply(cmd, 0) is True  # a non-finite value was replaced
    assert cmd.values() == (0.0, 5.0, 0.0, 3.0)  # NaN -> 0; slew 5 V/ms; props >= 0 V
    cmd = ActuatorCmd(0.0, 12.0, 12.0, 12.0, 12.0)
    san.apply(cmd, 1 | 8)
    assert cmd.rudder_port_v == 0.0 and cmd.prop_stbd_v == 0.0  # de-energised at once


def test_task_table_dispatch_and_stats():
    calls = []
    table = TaskTable([Task("a", lambda: calls.append("a"), 1, 0, 1e-3),
                       Task("b", lambda: calls.append("b"), 10, 3, 1e-3),
                       Task("slow", lambda: time.sleep(0.002), 50, 0, 1e-3)])
    for k in range(100):
        table.run_tick(k)
    assert calls.count("a") == 100 and calls.count("b") == 10
    stats = {s.name: s for s in table.stats()}
    assert stats["slow"].runs == 2 and stats["slow"].overruns == 2
    assert stats["slow"].exec_max_us >= 2000.0
    with pytest.raises(ValueError, match="offset < period"):
        Task("bad", lambda: None, 5, 5, 1e-3)


def test_lateness_histogram_percentiles():
    h = LatenessHistogram()
    for k in range(1000):
        h.add(k * 1e-6)  # 0..999 us
    assert h.percentile_us(50.0) == 500.0 and h.percentile_us(99.9) == 999.0
    h.add(1.0)  # beyond the range: last bin, max kept exactly
    assert h.summary()["max_us"] == 1e6 and h.percentile_us(100.0) == 20000.0


def test_estimator_tracks_speed_and_yaw_rate_through_latency():
    est = PoseEstimator(P.estimator)
    rng = random.Random(0)
    u, r = 1.0, 0.1
    for k in range(250):  # a 10 s turn at 25 Hz, 5 mm / 0.3 deg noise
        t = k * 0.04
        psi = r * t
        x, y = u / r * math.sin(psi), u / r * (1 - math.cos(psi))
        est.update(t, x + rng.gauss(0, 0.005), y + rng.gauss(0, 0.005),
                   psi + rng.gauss(0, math.radians(0.3)))
    us, rs, vs = [], [], []
    for k in range(250, 350):  # 4 s more; 40 ms latency compensated by the prediction
        t = k * 0.04
        psi = r * t
        x, y = u / r * math.sin(psi), u / r * (1 - math.cos(psi))
        est.update(t, x + rng.gauss(0, 0.005), y + rng.gauss(0, 0.005),
                   psi + rng.gauss(0, math.radians(0.3)))
        est.predict(t + 0.04)
        us.append(est.u_now)
        rs.append(est.r_now)
        vs.append(est.v_now)
        assert math.hypot(est.x_now - u / r * math.sin(r * (t + 0.04)),
                          est.y_now - u / r * (1 - math.cos(r * (t + 0.04)))) < 0.03
    # single estimates scatter by ~0.015 (1 sigma of an alpha-beta filter, alpha 0.5,
    # beta 0.1, at these noise levels); the 4 s means are within 0.01 of the truth; v has a
    # -0.023 m/s bias in this 10 m turn (the filter's velocity lags the centripetal
    # acceleration by ~1.3 deg), hence 0.03
    assert np.mean(us) == pytest.approx(1.0, abs=0.01)
    assert np.mean(rs) == pytest.approx(0.1, abs=0.01)
    assert np.mean(vs) == pytest.approx(0.0, abs=0.03)


class _BadHal:
    """Wraps a sim HAL and corrupts its frames: NaN fixes, garbage switch, dead encoder."""

    def __init__(self, hal):
        self._hal = hal
        self._seq = 0
        self.clock, self.limits, self.command_timeout_s = hal.clock, hal.limits, \
            hal.command_timeout_s

    def read_sensors(self):
        f = self._hal.read_sensors()
        if f.t_s > 3.0:
            self._seq += 1
            f.fix_x_m = math.nan
            f.fix_seq = 10**6 + self._seq  # a "new" fix every tick, all NaN
            f.op_switch = 7
            f.rudder_port_rad = math.inf
            f.carriage_u_mps = -1e300
        return f

    def write_actuators(self, cmd):
        assert all(math.isfinite(v) for v in cmd.values())
        assert all(abs(v) <= 12.0 for v in cmd.values())
        self._hal.write_actuators(cmd)

    def close(self):
        self._hal.close()


def test_loop_survives_garbage_inputs():
    from hal.registry import open_hal

    ob = open_onboard(hal=_BadHal(open_hal("sim", world=WORLD)))
    ob.loop.run_ticks(5000)
    mon = ob.loop.monitor
    assert ob.loop.ticks == 5000 and ob.loop.bad_inputs > 1000
    assert mon.active & ENC_PORT and mon.active & FIX_STALE
    assert ob.loop.mode == 2  # garbage switch -> HOLD
    ob.close()


class RaisingFollower:
    """A follower that fails after a while (module level: picklable for the worker)."""

    name, period_s = "raising", 0.05

    def __init__(self, fail_after=20, value=None):
        self.n, self.fail_after, self.value = 0, fail_after, value

    def reset(self):
        self.n = 0

    def step(self, inp):
        self.n += 1
        if self.n > self.fail_after:
            if self.value is not None:
                return FollowerOutput(self.value)
            raise ZeroDivisionError("boom")
        return FollowerOutput(0.0)

    def status(self):
        return None


@pytest.mark.parametrize("follower, detail", [(RaisingFollower(), "ZeroDivisionError: boom"),
                                              (RaisingFollower(value=math.nan), "nan")])
def test_controller_failure_holds_and_the_loop_goes_on(follower, detail):
    import firmware_py.main as fm

    ob = open_onboard(hal_options={"world": WORLD})
    from firmware_py.follower_runner import InlineRunner

    ob.loop.runner = ob.runner = InlineRunner(follower)
    ob.loop.run_ticks(5000)
    fail_t = 2.0 + 20 * 0.05
    trans = [(t.to_mode, round(t.t_s, 3)) for t in ob.loop.modes.transitions]
    assert trans[0] == ("AUTO", 2.0) and trans[1][0] == "HOLD"
    assert fail_t <= trans[1][1] <= fail_t + 0.06  # the next follower step after the failure
    assert detail in ob.loop.monitor.detail[CONTROLLER]
    # the trip is an event too (raised in the inner task, reported by the next modes task)
    events = [(e.kind, e.action) for e in ob.loop.events.failsafes if e.kind == "controller"]
    assert len(events) == 1 and "HOLD" in events[0][1]
    assert ob.loop.ticks == 5000
    ob.close()
    assert fm.FOLLOWERS  # the registry is still intact


def test_ticks_do_not_grow_the_heap_or_the_collector():
    import gc

    ob = open_onboard(hal_options={"world": WORLD})
    loop = ob.loop
    loop.run_ticks(4000)  # warm up: AUTO, fixes, events, one-time buffers done
    gc.collect()
    gc.disable()
    try:
        loop.run_ticks(1000)  # (after a collection ~30 objects are re-tracked once)
        tracked, blocks = gc.get_count()[0], sys.getallocatedblocks()
        loop.run_ticks(5000)
        # GC-tracked objects alive after 5000 ticks (incl. 100 follower steps): none new,
        # so the collector is never triggered by the loop (measured 0)
        assert gc.get_count()[0] - tracked <= 5
        assert sys.getallocatedblocks() - blocks < 50  # no heap growth (measured ~0)
    finally:
        gc.enable()
    tracemalloc.start()
    peaks = []
    for _ in range(200):
        ordinary = loop.k % 50 != 0  # not the follower's tick
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        loop.run_ticks(1)
        if ordinary:
            peaks.append(tracemalloc.get_traced_memory()[1] - base)
    tracemalloc.stop()
    # transient heap of an ordinary tick, loop + simulated boat: boxed ints/floats only,
    # freed within the tick (measured ~0.9 kB on CPython 3.11); a record per tick would add
    # to it. Neither these nor the follower tick's records are GC-tracked survivors.
    assert np.median(peaks) <= 1200
    ob.close()


class SlowFollower(RaisingFollower):
    """30 ms per step, period 50 ms: far beyond a 1 ms tick."""

    name = "slow"

    def __init__(self):
        super().__init__(fail_after=10**9)

    def step(self, inp):
        time.sleep(0.03)
        return super().step(inp)


def test_process_runner_matches_inline_in_lockstep_and_a_slow_follower_never_delays_ticks(
        tmp_path):
    from firmware_py.follower_runner import ProcessRunner

    runs = []
    for kind in ("inline", "process"):
        ob = open_onboard(hal_options={"world": WORLD})
        if kind == "process":
            ob.runner.close()
            ob.loop.runner = ob.runner = ProcessRunner(ob.runner.follower, lockstep=True)
        ob.loop.run_ticks(4000)
        runs.append(ob.hal.truth_trace().y_m)
        ob.close()
    np.testing.assert_array_equal(runs[0], runs[1])  # deterministic: identical trajectories
    from firmware_py.telemetry.logfile import read_log

    log = tmp_path / "slow.wplog"
    ob = open_onboard(hal_options={"world": WORLD}, realtime=True, log_path=log)
    ob.runner.close()
    ob.loop.runner = ob.runner = ProcessRunner(SlowFollower(), lockstep=False)
    ob.hal.clock.restart()
    ob.loop.run_ticks(3000)
    stats = {s.name: s for s in ob.loop.tasks.stats()}
    auto, results, ticks = ob.loop.mode, ob.runner._seen, ob.loop.ticks
    ob.close()
    s = read_log(log).samples
    follower_ticks = s["exec_s"][(s["mode"] == 1) & (np.arange(len(s)) % 50 == 0)]
    # the follower takes 30 ms a step; the ticks that hand it its input take a median well
    # under 1 ms (measured ~0.1 ms on this shared machine; a VM stall can hit any single
    # tick, hence the median), and the results keep coming (~20 in the 1 s of AUTO)
    assert ticks == 3000 and auto == 1
    assert stats["follower"].runs >= 20 and np.median(follower_ticks) < 1e-3
    assert results >= 15


def test_onboard_main_runs_until_sigterm_and_closes_its_log(tmp_path):
    import signal
    import subprocess

    from firmware_py.telemetry.logfile import read_log

    log = tmp_path / "boat.wplog"
    root = Path(__file__).resolve().parents[1]
    proc = subprocess.Popen([sys.executable, "-m", "firmware_py.main", "--log", str(log)],
                            cwd=root, stderr=subprocess.PIPE)
    time.sleep(2.5)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=10) == 0, proc.stderr.read().decode()
    contents = read_log(log)
    n = len(contents.samples)
    assert n >= 500 and contents.torn_tail_bytes == 0 and contents.corrupt_records == 0
    assert int(contents.sample_ticks[-1]) + 1 == n + int(contents.samples["missed_ticks"][-1])


def test_realtime_setup_warns_instead_of_failing(monkeypatch):
    import os

    import firmware_py.rt as rt

    def refuse(*args):
        raise PermissionError(1, "Operation not permitted")

    class NoLock:
        @staticmethod
        def mlockall(flags):
            return -1

    monkeypatch.setattr(os, "sched_setscheduler", refuse)
    monkeypatch.setattr(rt, "_libc", lambda: NoLock())
    monkeypatch.setattr(os, "sched_setaffinity", refuse)
    from dataclasses import replace

    report = rt.setup_realtime(replace(P.rt, cpu=1, gc_freeze=False))
    assert not report.sched_fifo and not report.mlockall and report.cpu == -1
    text = " | ".join(report.warnings)
    assert "SCHED_FIFO priority 80 not permitted" in text and "mlockall failed" in text
    assert "cannot pin to CPU 1" in text
    rt.undo_realtime(report)


def test_follower_timeout_must_exceed_two_follower_periods():
    from firmware_py.follower_runner import InlineRunner

    class Slow(RaisingFollower):
        period_s = 0.3  # > timeout / 2 = 0.25 s

    with pytest.raises(ValueError, match=r"follower_timeout_s = 0\.5 s must exceed twice"):
        ob = open_onboard(hal_options={"world": WORLD})
        try:
            from firmware_py.loop import OnboardLoop
            OnboardLoop(ob.hal, ob.loop.p, ob.loop.path, InlineRunner(Slow()), ob.sink, 1000.0)
        finally:
            ob.close()


def test_close_sets_every_motor_to_zero_volts():
    ob = open_onboard(hal_options={"world": WORLD})
    ob.loop.run_ticks(4000)  # AUTO from 2 s: propellers driven
    assert max(ob.loop.cmd.prop_port_v, ob.loop.cmd.prop_stbd_v) > 1.0
    ob.close()
    assert list(ob.hal._volts) == [0.0, 0.0, 0.0, 0.0]  # not only the drivers' watchdog


class DyingFollower(RaisingFollower):
    """Kills its worker process on the first step (module level: picklable)."""

    def step(self, inp):
        import os

        os._exit(3)


def test_a_dead_worker_is_reported_at_once_not_waited_for_every_tick():
    import time

    from firmware_py.follower_runner import ProcessRunner

    runner = ProcessRunner(DyingFollower(), lockstep=True, timeout_s=5.0)
    try:
        runner.submit(FollowerInput(0.0, 0.0, 0.0, 1.0, 0.0))
        t0 = time.monotonic()
        assert runner.poll() is None
        assert "exited with status 3" in runner.error
        assert time.monotonic() - t0 < 2.0  # not the 5 s lock-step timeout
        for _ in range(100):  # and later ticks do not wait either
            assert runner.poll() is None
        assert time.monotonic() - t0 < 2.0
    finally:
        runner.close()


def test_pi_limits_must_sit_inside_the_sanitiser():
    from hal.params import ConfigError, replace_checked, to_mapping

    with pytest.raises(ConfigError, match=r"rudder\.v_max \(12\.0 V\) lies outside"):
        replace_checked(P, output={**to_mapping(P.output), "rudder_v_max": 10.0})
